"""When a pilot input is reached, and the trim offsets that steps add up to: the one law
of the native simulator (inputs.py), the FMU runs of the harness and the FMU worker.

A change at time T is taken as reached at t >= T - REACHED_TOLERANCE (s), so that a
communication point computed in floating point still sees it. Imports nothing: the FMU
worker, which must not import heli_fmu (the FMU's bundled copy has to be the one that
runs), loads this file by its path; the ControlInputs FMU bundles it.
"""

REACHED_TOLERANCE = 1e-9     # s


def reached(t, time):
    """True where t (s, a float or a numpy array) has reached time (s)."""
    return t >= time - REACHED_TOLERANCE


def step_offsets(steps, t, controls, left=False):
    """The offsets from trim per control (a tuple in the order of ``controls``) at t: the
    sum of the sizes of the steps (control, size, time) reached at t. With left, the
    limit just before t (a step at t not yet applied). t may be a numpy array; then each
    offset is an array too."""
    offsets = dict.fromkeys(controls, 0.0)
    for control, size, time in steps:
        on = (t > time + REACHED_TOLERANCE) if left else reached(t, time)
        offsets[control] = offsets[control] + float(size) * on
    return tuple(offsets[c] for c in controls)
