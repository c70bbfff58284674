"""Frequency responses (Bode data) of a linear model, SI inside.

H(j omega) = C (j omega I - A)^-1 B + D for each control, with the outputs of
``LinearModel.output_matrix``; the heading psi, not a state of the 8-state model, is the
integral of the heading rate, psi(j omega) = psi_dot(j omega) / (j omega).
Magnitudes are in output units per rad of control; phases in rad, unwrapped along the
frequency grid. Degrees and decibels only through ``magnitude_db`` and ``phase_deg``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..physics import conventions as C


@dataclass
class FrequencyResponse:
    """One input-output frequency response.

    Attributes:
        omega: frequencies (rad/s), increasing.
        response: complex response (output unit per input unit) at omega.
        input: input name; output: output name.
        coherence: squared coherence at omega (None for an exact linear response).
    """

    omega: np.ndarray
    response: np.ndarray
    input: str
    output: str
    coherence: np.ndarray | None = None

    @property
    def magnitude(self) -> np.ndarray:
        return np.abs(self.response)

    @property
    def phase(self) -> np.ndarray:
        """Phase (rad), unwrapped along omega."""
        return np.unwrap(np.angle(self.response))

    @property
    def magnitude_db(self) -> np.ndarray:
        return 20.0 * np.log10(self.magnitude)

    @property
    def phase_deg(self) -> np.ndarray:
        return np.degrees(self.phase)


def log_grid(omega_min: float = 0.1, omega_max: float = 100.0, n: int = 2000) -> np.ndarray:
    """n log-spaced frequencies (rad/s) from omega_min to omega_max."""
    if not (0 < omega_min < omega_max) or n < 2:
        raise ValueError(f"need 0 < omega_min < omega_max and n >= 2, got "
                         f"{omega_min!r}, {omega_max!r}, {n!r}")
    return np.logspace(np.log10(omega_min), np.log10(omega_max), int(n))


def state_space_response(A, B, Cm, D, omega) -> np.ndarray:
    """Complex responses (len(omega), n_outputs, n_inputs) of x' = A x + B u,
    y = Cm x + D u at the frequencies omega (rad/s)."""
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    Cm = np.asarray(Cm, dtype=float)
    D = np.asarray(D, dtype=float)
    n = A.shape[0]
    eye = np.eye(n)
    out = np.empty((len(omega), Cm.shape[0], B.shape[1]), dtype=complex)
    for i, w in enumerate(np.asarray(omega, dtype=float)):
        out[i] = Cm @ np.linalg.solve(1j * w * eye - A, B) + D
    return out


def response_function(lin, control: str, output: str):
    """A callable omega (rad/s, scalar or array) -> complex response of output to control
    for a LinearModel; output is one of ``conventions.FREQUENCY_RESPONSE_OUTPUTS`` or
    ``conventions.LINEAR_OUTPUTS``."""
    if control not in lin.inputs:
        raise ValueError(f"unknown control {control!r}; choose from {', '.join(lin.inputs)}")
    j = lin.inputs.index(control)
    integrate = output == "psi"
    name = C.HEADING_RATE if integrate else output
    if name not in C.LINEAR_OUTPUTS:
        raise ValueError(f"unknown output {output!r}; choose from "
                         f"{', '.join(C.FREQUENCY_RESPONSE_OUTPUTS)}")
    row = lin.output_matrix()[C.LINEAR_OUTPUTS.index(name)]
    A, b = lin.A, lin.B[:, j]
    eye = np.eye(A.shape[0])

    def H(omega):
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        h = np.array([row @ np.linalg.solve(1j * wi * eye - A, b) for wi in w])
        if integrate:
            h = h / (1j * w)
        return h if np.ndim(omega) else h[0]

    return H


def linear_frequency_response(lin, control: str, omega=None,
                              outputs=C.FREQUENCY_RESPONSE_OUTPUTS) -> dict:
    """Bode data of a LinearModel: {output: FrequencyResponse} for one control.

    Args:
        lin: LinearModel (with its trim state).
        control: one of ``conventions.CONTROLS``.
        omega: frequencies (rad/s); default ``log_grid()`` (0.1-100 rad/s).
        outputs: responses wanted, default p, q, r, phi, theta, psi and h_dot.
    """
    omega = log_grid() if omega is None else np.asarray(omega, dtype=float)
    return {out: FrequencyResponse(omega, response_function(lin, control, out)(omega),
                                   control, out)
            for out in outputs}
