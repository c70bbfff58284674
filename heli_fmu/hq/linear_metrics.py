"""Handling-qualities metrics of a LinearModel: attitude bandwidth and phase delay per
axis, the heave fit, and a summary with Levels from a boundary file.

Axes (ADS-33E-PRF pitch, roll and yaw attitude responses to the cockpit control):
roll phi/theta_1c, pitch theta/theta_1s, yaw psi/theta_tr. Control sense: the sign of
the initial angular acceleration of the axis after a step (the B-matrix entry of p, q
or r), so that a positive control gives a positive attitude. The phase branch is fixed
above the slow modes at ``bandwidth.reference_frequency`` of the model's poles.
"""

from __future__ import annotations

import math

import numpy as np

from ..physics import conventions as C
from .bandwidth import RATE, BandwidthResult, attitude_bandwidth, reference_frequency
from .boundaries import assess, load_boundaries
from .frequency import log_grid, response_function
from .heave import FIT_DURATION, HeaveFit, fit_heave

AXES = {"roll": ("theta_1c", "phi", "p"), "pitch": ("theta_1s", "theta", "q"),
        "yaw": ("theta_tr", "psi", "r")}
"""axis: (control, attitude, rate)"""
HEAVE_STEP = math.radians(1.0)       # rad; the linear fit does not depend on it


def control_sign(lin, axis: str) -> float:
    """+1 or -1: the sign of the axis' angular acceleration just after a control step."""
    control, _, rate = AXES[axis]
    b = lin.B[lin.states.index(rate), lin.inputs.index(control)]
    return 1.0 if b >= 0 else -1.0


def linear_bandwidth(lin, axis: str, response_type: str = RATE,
                     omega=None) -> BandwidthResult:
    """ADS-33E bandwidth and phase delay of one axis of a LinearModel (rad/s, s)."""
    if axis not in AXES:
        raise ValueError(f"unknown axis {axis!r}; choose from {', '.join(AXES)}")
    control, attitude, _ = AXES[axis]
    omega = log_grid(0.05, 200.0, 4000) if omega is None else np.asarray(omega, float)
    H = response_function(lin, control, attitude)
    return attitude_bandwidth(omega, H(omega), response_type, sign=control_sign(lin, axis),
                              response_fn=H,
                              omega_ref=reference_frequency(lin.eigenvalues()))


def linear_heave(lin, dt: float = 0.01) -> HeaveFit:
    """First-order-plus-delay fit of the linear model's h_dot after a collective step."""
    t = np.arange(0.0, FIT_DURATION + dt / 2, dt)
    x = lin.step_response("theta_0", HEAVE_STEP, t)
    h_dot = x @ lin.output_matrix()[C.LINEAR_OUTPUTS.index(C.VERTICAL_RATE)]
    return fit_heave(t, h_dot, HEAVE_STEP)


def linear_summary(lin, boundaries=None) -> dict:
    """Every metric of the linear model with its Level (JSON-ready, SI units).

    Keys ``roll``, ``pitch``, ``yaw`` (``bandwidth_rad_s``, ``phase_delay_s`` and the
    crossing frequencies) and ``heave`` (``K_m_s_per_rad``, ``T_s``, ``tau_s``,
    ``r_squared``), each with ``level`` from the boundary file (the shipped one by
    default); ``modes``: every pole with natural frequency and damping ratio (mid-term
    modes; no Level, no boundary is shipped)."""
    boundaries = load_boundaries() if boundaries is None else boundaries
    out = {}
    for axis in AXES:
        r = linear_bandwidth(lin, axis)
        values = {"bandwidth_rad_s": r.bandwidth, "phase_delay_s": r.phase_delay,
                  "omega_180_rad_s": r.omega_180, "omega_bw_phase_rad_s": r.omega_bw_phase,
                  "omega_bw_gain_rad_s": r.omega_bw_gain, "criterion": r.criterion,
                  "response_type": r.response_type, "notes": list(r.notes)}
        values["level"] = assess(axis, values, boundaries).as_dict()
        out[axis] = values
    wn, zeta, poles = lin.damp()
    out["modes"] = [{"real_1_s": float(p.real), "imag_rad_s": float(p.imag),
                     "natural_frequency_rad_s": float(w), "damping_ratio": float(z)}
                    for w, z, p in zip(wn, zeta, poles)]
    h = linear_heave(lin)
    heave = {"K_m_s_per_rad": h.K, "T_s": h.T, "tau_s": h.tau, "r_squared": h.r_squared,
             "rms_m_s": h.rms, "fit_duration_s": h.duration}
    heave["level"] = assess("heave", heave, boundaries).as_dict()
    out["heave"] = heave
    return out
