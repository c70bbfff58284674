"""The model data: the parameter table (parameters.py), the helicopter files shipped here
(``*.toml``) and their loader (config.py), the paper's and Padfield's reference values.
Imports nothing of heli_fmu outside this folder."""
