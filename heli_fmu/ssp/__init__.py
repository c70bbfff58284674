"""SSP 1.0 system integration: the paper's cases as systems of two FMUs.

* ``cases``               the one list of paper cases
* ``control_inputs_fmu``  the pythonfmu script of ControlInputs.fmu (pilot inputs)
* ``build``               ControlInputs.fmu, ssp/ sources, dist/<case>.ssp archives
* ``runner``              ``heli-fmu ssp-run``: libcosim run (two-pass trim), CSV

Importing this package imports nothing heavy.
"""
