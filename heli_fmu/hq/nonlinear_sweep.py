"""Frequency sweeps of the non-linear model about trim, through the native Simulator.

The bare airframe drifts off trim in a long sweep (the paper's helicopter has an unstable
slow oscillation in hover, Table 3), so the sweep runs inside a stabilising loop:

* the loop is full body-state feedback u = u_trim + delta - K (x - x_trim) on the eight
  states u, v, w, p, q, r, theta, phi (SI), with K the linear-quadratic regulator of the
  8-state linear model for Q = q_weight I, R = I (python-control ``lqr``). A small
  q_weight gives a low-gain loop: it moves the unstable poles to their mirror images and
  the stable ones little, so it holds trim without dominating the response;
* it is applied at every ``update_steps`` integration steps (sample and hold), and the
  sweep delta (a ``sweep.Chirp``) is added to one control.

What is compared is the response from the sweep input delta to the outputs, with the
same loop closed around the linear model, A_cl = A - B K (``closed_loop_linear``), or
the loop as it runs, sampled with the controls held (``sampled_closed_loop_response``);
a gain on the body states closes the same loop around a rotor-state model
(``linearize_rotor``). The spectral estimate is taken against the delta actually applied
(held at the loop's sample times). With the loop closed the inputs are correlated with the outputs, so this
is not the bare-airframe response; estimating that from several sweeps (one per
control, multi-input spectra) is not done here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..physics import conventions as C
from ..physics.rigid_body import earth_velocity
from .frequency import FrequencyResponse
from .sweep import Chirp, spectral_response

Q_WEIGHT = 1e-3


def stabilising_gain(lin, q_weight: float = Q_WEIGHT) -> np.ndarray:
    """K (4 x 8) of the LQR of a LinearModel with Q = q_weight I, R = I (SI units)."""
    import control
    K, _, _ = control.lqr(lin.A, lin.B, q_weight * np.eye(lin.A.shape[0]),
                          np.eye(lin.B.shape[1]))
    return np.asarray(K)


def closed_loop_linear(lin, K):
    """The LinearModel with the loop closed: A - B K, the same B (the sweep input).

    K may feed back only the first states: a gain on the eight body states (4 x 8) closes
    the same loop around a rotor-state model (``linearize_rotor``), zero on its rotor
    states, as ``run_sweep`` does around the non-linear model."""
    return replace(lin, A=lin.A - lin.B @ padded_gain(lin, K))


def padded_gain(lin, K) -> np.ndarray:
    """K (controls x k, k <= states) extended with zero columns to all of lin's states."""
    K = np.asarray(K, dtype=float)
    n = lin.A.shape[0]
    if K.ndim != 2 or K.shape[0] != lin.B.shape[1] or not 0 < K.shape[1] <= n:
        raise ValueError(f"loop gain must be {lin.B.shape[1]} x (at most {n}), "
                         f"got shape {K.shape}")
    return np.hstack([K, np.zeros((K.shape[0], n - K.shape[1]))])


def sampled_closed_loop_response(lin, K, dt: float, control: str, output: str):
    """A callable omega (rad/s) -> complex response of output to the sweep input of
    ``control`` for the linear model inside the loop as ``run_sweep`` closes it: sampled
    every dt (s), the controls held between samples (zero-order hold),

        x_(k+1) = Phi x_k + Gamma (-K x_k + e_j delta_k),  y_k = c x_k,
        H(omega) = c (z I - Phi + Gamma K)^-1 Gamma e_j,  z = exp(i omega dt),

    with Phi = exp(A dt), Gamma = int_0^dt exp(A s) ds B (one matrix exponential). K may
    cover the body states only (as ``closed_loop_linear``); output is one of
    ``conventions.LINEAR_OUTPUTS``. Below the Nyquist frequency this is what the spectral
    estimate of a sweep of the linear model would measure."""
    import scipy.linalg
    if not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"sample time must be finite and > 0, got {dt!r}")
    if output not in C.LINEAR_OUTPUTS:
        raise ValueError(f"unknown output {output!r}; choose from {', '.join(C.LINEAR_OUTPUTS)}")
    j = lin.inputs.index(control)
    n, m = lin.B.shape
    K = padded_gain(lin, K)
    M = np.zeros((n + m, n + m))
    M[:n, :n] = lin.A
    M[:n, n:] = lin.B
    E = scipy.linalg.expm(M * dt)
    Phi, Gam = E[:n, :n], E[:n, n:]
    Acl = Phi - Gam @ K
    c = lin.output_matrix()[C.LINEAR_OUTPUTS.index(output)]
    eye = np.eye(n)

    def H(omega):
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        h = np.array([c @ np.linalg.solve(np.exp(1j * wi * dt) * eye - Acl, Gam[:, j])
                      for wi in w])
        return h if np.ndim(omega) else h[0]

    return H


@dataclass
class SweepRecord:
    """Time histories of a non-linear sweep, at the loop's sample times (SI).

    ``delta``: sweep input applied (rad); ``controls`` (n, 4) the total controls;
    ``outputs``: {name: array} for p, q, r, phi, theta, psi and h_dot (perturbations
    from trim)."""

    time: np.ndarray
    delta: np.ndarray
    controls: np.ndarray
    outputs: dict
    control: str
    dt: float


def run_sweep(model, op, control: str, chirp: Chirp, K=None, azimuth_step_deg: float = 5.0,
              update_steps: int = 2, integrator: str = "rk4", tail: float = 5.0,
              progress=None) -> SweepRecord:
    """Sweep one control of the non-linear model about op inside the stabilising loop.

    Args:
        model: HelicopterModel; op: its OperatingPoint.
        control: the swept control (``conventions.CONTROLS``).
        chirp: the sweep input (rad).
        K: loop gain (4 x 8); default ``stabilising_gain`` of the model's linearisation.
        azimuth_step_deg, integrator: the Simulator's step and method.
        update_steps: integration steps per loop update (sample and hold).
        tail: time after the sweep (s), recorded with the loop holding trim.
        progress: optional callable(fraction done).
    """
    j = C.CONTROLS.index(control)
    if K is None:
        K = stabilising_gain(model.linearize(op))
    sim = model.simulator(op, azimuth_step_deg, integrator)
    dt = update_steps * sim.h
    n = int(math.ceil((chirp.start + chirp.duration + tail) / dt)) + 1
    x_trim = op.x0[:C.N_BODY].copy()
    u_trim = op.controls.copy()
    out0 = np.array(sim.output_list())
    names = ("p", "q", "r", "phi", "theta", "psi")
    idx = [C.OUTPUT_NAMES.index(nm) for nm in names]
    i_u, i_psi = C.OUTPUT_NAMES.index("u"), C.OUTPUT_NAMES.index("psi")
    rec = np.empty((n, len(names) + 1))
    ctrl = np.empty((n, 4))
    delta = np.empty(n)
    t = np.arange(n) * dt
    h0 = None
    for k in range(n):
        y = np.array(sim.output_list())
        x = y[i_u:i_u + C.N_BODY]
        d = float(chirp.value(t[k]))
        u = u_trim - K @ (x - x_trim)
        u[j] += d
        u_, v_, w_ = y[0], y[1], y[2]
        zd = earth_velocity(u_, v_, w_, y[C.OUTPUT_NAMES.index("theta")],
                            y[C.OUTPUT_NAMES.index("phi")], y[i_psi])[2]
        hd = -zd
        h0 = hd if h0 is None else h0
        rec[k, :len(names)] = y[idx] - out0[idx]
        rec[k, -1] = hd - h0
        ctrl[k] = u
        delta[k] = d
        sim.set_controls(u)
        sim.advance(dt)
        if progress is not None and k % 2000 == 0:
            progress(k / n)
    outputs = {nm: rec[:, i] for i, nm in enumerate(names)}
    outputs[C.VERTICAL_RATE] = rec[:, -1]
    return SweepRecord(t, delta, ctrl, outputs, control, dt)


def sweep_response(record: SweepRecord, output: str, window_s: float,
                   overlap: float = 0.75, omega_range=(0.3, 30.0)) -> FrequencyResponse:
    """Spectral estimate of output / delta from a SweepRecord (psi from its rate)."""
    return spectral_response(record.delta, record.outputs[output], record.dt, window_s,
                             overlap, omega_range, record.control, output,
                             differentiate=(output == "psi"))
