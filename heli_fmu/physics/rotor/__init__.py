"""Main and tail rotor: blade-element aerodynamics, flapping, multi-blade coordinates."""
