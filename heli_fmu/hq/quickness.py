"""Attitude quickness from pulse inputs (ADS-33E-PRF para. 3.3.2.2, moderate-amplitude
pitch and roll attitude changes; paragraph number as the standard is commonly cited).

Quickness is the ratio of the peak angular rate to the peak attitude change of a rapid
attitude change, q_pk / Delta theta_pk (1/s), for attitude changes of several sizes.
Here both are measured from the values at the start t0 of the input: the peak rate is
the largest |rate - rate(t0)|; the peak attitude change is the attitude change at the
first attitude extremum after the rate peak, where the rate change first returns through
zero (an attitude-command response returning, a rate response stopping). If it does not
within the record, the bare airframe is still drifting (its slow modes) and the
attitude change at the end of the record is used, flagged ``settled=False``: the
quickness then depends on the record length.
The inputs are rectangular pulses in one control added to trim, flown open loop through
the non-linear model (a pilot's input; no stabilising loop).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from ..physics import conventions as C
from ..solvers.inputs import Step

QUICKNESS_AXES = {"roll": ("theta_1c", "p", "phi"), "pitch": ("theta_1s", "q", "theta")}


@dataclass
class Quickness:
    """quickness (1/s), peak_rate (rad/s), peak_attitude_change (rad), and the input:
    pulse size (rad, signed) and width (s)."""

    quickness: float
    peak_rate: float
    peak_attitude_change: float
    settled: bool = True
    size: float = float("nan")
    width: float = float("nan")

    def as_dict(self) -> dict:
        return asdict(self)


def attitude_quickness(t, rate, attitude, start_time: float = 0.0) -> Quickness:
    """Quickness of one attitude change recorded from start_time on.

    Args:
        t (s), rate (rad/s), attitude (rad): the record, attitude change from start_time.
    """
    t = np.asarray(t, dtype=float)
    sel = t >= start_time - 1e-12
    if np.count_nonzero(sel) < 3:
        raise ValueError("the record needs at least 3 samples after the start time")
    r = np.asarray(rate, dtype=float)[sel]
    a = np.asarray(attitude, dtype=float)[sel]
    dr = r - r[0]
    k = int(np.argmax(np.abs(dr)))
    peak_rate = float(abs(dr[k]))
    if peak_rate == 0:
        raise ValueError("the rate does not change: no quickness")
    back = np.nonzero(np.sign(dr[k:]) != np.sign(dr[k]))[0]
    settled = len(back) > 0
    i = k + int(back[0]) if settled else len(dr) - 1
    peak_att = float(abs(a[i] - a[0]))
    if peak_att == 0:
        raise ValueError("the attitude does not change: no quickness")
    return Quickness(peak_rate / peak_att, peak_rate, peak_att, settled)


def pulse_quickness(model, op, axis: str, sizes, width: float = 0.5,
                    record: float = 6.0, start: float = 0.5,
                    azimuth_step_deg: float = 5.0, integrator: str = "rk4") -> list:
    """Quickness of the non-linear model for pulses of each size (rad) in the axis' control.

    Args:
        model: HelicopterModel; op: its OperatingPoint.
        axis: "roll" (theta_1c, p, phi) or "pitch" (theta_1s, q, theta).
        sizes: pulse sizes (rad); the sign sets the direction.
        width: pulse length (s); record: record after the pulse starts (s).
    """
    if axis not in QUICKNESS_AXES:
        raise ValueError(f"unknown axis {axis!r}; choose from {', '.join(QUICKNESS_AXES)}")
    control, rate, attitude = QUICKNESS_AXES[axis]
    out = []
    for size in sizes:
        run = model.simulate(op, start + record, azimuth_step_deg, integrator,
                             inputs=[Step(control, float(size), start),
                                     Step(control, -float(size), start + width)],
                             output_interval=0.01)
        q = attitude_quickness(run.time, run[rate], run[attitude], start)
        q.size, q.width = float(size), float(width)
        out.append(q)
    return out


assert all(r in C.BODY_STATES and a in C.BODY_STATES for _, r, a in QUICKNESS_AXES.values())
