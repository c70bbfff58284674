"""Heave response in hover: first-order-plus-delay equivalent system of h_dot/delta_0.

ADS-33E-PRF para. 3.3.9.1 (height response characteristics, hover and low speed) judges
the vertical-rate response to a step of collective by the parameters of a first-order
equivalent system fitted to it over the first 5 s,

    h_dot / delta_0 = K e^(-tau s) / (T s + 1),

i.e. for a step of size d at t0:  h_dot(t) = K d (1 - exp(-(t - t0 - tau) / T)) for
t > t0 + tau and 0 before. Here the fit is a least-squares fit in the time domain
(scipy.optimize.least_squares, several starts) and its quality is reported as the
coefficient of determination r^2 = 1 - SS_res / SS_tot and the RMS residual. The names
are the standard's T_hdot_eq (``T``) and tau_hdot_eq (``tau``). (Paragraph number as the
standard is commonly cited, see docs/handling-qualities.md.)
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

FIT_DURATION = 5.0      # s, ADS-33E-PRF 3.3.9.1


@dataclass
class HeaveFit:
    """K (m/s per rad of collective), T (s), tau (s), r_squared, rms (m/s) and the
    number of samples and the duration (s) fitted."""

    K: float
    T: float
    tau: float
    r_squared: float
    rms: float
    samples: int
    duration: float

    def as_dict(self) -> dict:
        return asdict(self)


def first_order_delay_step(t, K: float, T: float, tau: float, step_size: float,
                           step_time: float = 0.0) -> np.ndarray:
    """h_dot (m/s) of K e^(-tau s)/(T s + 1) after a step of step_size (rad) at step_time."""
    s = np.asarray(t, dtype=float) - step_time - tau
    return np.where(s > 0, K * step_size * (1.0 - np.exp(-np.maximum(s, 0.0) / T)), 0.0)


def fit_heave(t, h_dot, step_size: float, step_time: float = 0.0,
              duration: float = FIT_DURATION, max_delay: float = 1.0) -> HeaveFit:
    """Fit K, T, tau to a vertical-rate response h_dot(t) (m/s, up) after a collective step.

    Args:
        t: times (s); h_dot: vertical rate (m/s), the trim value is removed (the value at
            step_time).
        step_size: collective step (rad), non-zero.
        step_time: time of the step (s).
        duration: length of the fit after the step (s), 5 s in ADS-33E.
        max_delay: upper bound of tau (s).
    """
    from scipy.optimize import least_squares
    if step_size == 0 or not np.isfinite(step_size):
        raise ValueError(f"step size must be finite and non-zero, got {step_size!r}")
    t = np.asarray(t, dtype=float)
    y = np.asarray(h_dot, dtype=float)
    y = y - np.interp(step_time, t, y)
    sel = (t >= step_time) & (t <= step_time + duration + 1e-12)
    ts, ys = t[sel], y[sel]
    if len(ts) < 10 or ts[-1] - step_time < 0.9 * duration:
        raise ValueError(f"the response must cover {duration} s after the step with at "
                         "least 10 samples")
    k0 = ys[-1] / step_size

    def res(x):
        return first_order_delay_step(ts, x[0], x[1], x[2], step_size, step_time) - ys

    best = None
    for T0 in (0.3, 1.0, 3.0, 10.0):
        for tau0 in (0.0, 0.1, 0.3):
            x0 = [k0 * (1.0 + T0 / duration), T0, min(tau0, max_delay)]
            sol = least_squares(res, x0, bounds=([-np.inf, 1e-3, 0.0],
                                                 [np.inf, 1e3, max_delay]),
                                xtol=1e-14, ftol=1e-14, gtol=1e-14)
            if best is None or sol.cost < best.cost:
                best = sol
    r = res(best.x)
    ss_tot = float(np.sum((ys - ys.mean()) ** 2))
    r2 = 1.0 - float(np.sum(r ** 2)) / ss_tot if ss_tot > 0 else float("nan")
    return HeaveFit(float(best.x[0]), float(best.x[1]), float(best.x[2]), r2,
                    float(np.sqrt(np.mean(r ** 2))), int(len(ts)), float(duration))
