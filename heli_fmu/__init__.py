"""heli-fmu: a rotorcraft flight dynamic model with individual flapping blades, four inflow
models, trim, linearisation and non-linear response, exported as an FMI 2.0 FMU."""

__version__ = "0.1.0"
