"""Frequency sweeps and spectral estimation of a frequency response with coherence.

The sweep is an exponential chirp: the instantaneous frequency grows exponentially from
omega_min to omega_max over the duration T,

    omega(t) = omega_min r^(t/T),  r = omega_max / omega_min,
    u(t) = A e(t) sin(omega_min T (r^(t/T) - 1) / ln r),

so it spends the same time in each octave (T / log2 r) and starts and ends at zero
phase. e(t) is a raised-cosine fade in over the first ``fade`` seconds and fade out over
the last, so the input starts and ends without a step. The default range 0.3-30 rad/s
covers the ADS-33E bandwidth and phase-delay frequencies of a helicopter (2 omega_180 up
to about 20-30 rad/s); the amplitude is the user's (a small-amplitude sweep, about 1 deg
of control, stays linear). Sweep practice (range, record length of several periods of
the lowest frequency, windowed and overlapped spectra, coherence as the quality
measure): M. B. Tischler and R. K. Remple, "Aircraft and Rotorcraft System
Identification", AIAA, 2nd ed. 2012, chapters on frequency sweeps and frequency-response
identification.

``spectral_response`` estimates H(j omega) = G_uy / G_uu (the H1 estimate) and the
squared coherence gamma^2 = |G_uy|^2 / (G_uu G_yy) from Welch-averaged auto- and
cross-spectra (scipy.signal.welch and csd): Hann windows, overlapping (75 % by
default), each window detrended linearly (an attitude response drifts). The window
should hold at least two periods of the lowest frequency wanted.

An integrating response (attitude after a rate-type control) drifts during the sweep,
and the drift biases the low-frequency estimate although the coherence stays high
(measured in tests/hq/test_sweep.py: 0.7 dB and 10 deg at 0.45 rad/s for
K/(s(Ts+1))). With ``differentiate=True`` the response of dy/dt (central differences)
is estimated instead and divided by the central difference's own response
j sin(omega dt)/dt, which removes the bias; for a non-integrating response it is worse
at low frequency, so it is an option.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .frequency import FrequencyResponse


@dataclass(frozen=True)
class Chirp:
    """Exponential chirp with fade in and out (see the module docstring).

    Attributes:
        amplitude: peak input (rad for a control).
        omega_min, omega_max: start and end frequency (rad/s).
        duration: sweep length T (s).
        fade: fade-in and fade-out length (s), at most T/2.
        start: time the sweep starts (s).
    """

    amplitude: float
    omega_min: float = 0.3
    omega_max: float = 30.0
    duration: float = 120.0
    fade: float = 5.0
    start: float = 0.0

    def __post_init__(self):
        if not (0 < self.omega_min < self.omega_max):
            raise ValueError("need 0 < omega_min < omega_max")
        if not (self.duration > 0 and 0 <= self.fade <= self.duration / 2):
            raise ValueError("need duration > 0 and 0 <= fade <= duration/2")
        if not math.isfinite(self.amplitude):
            raise ValueError("amplitude must be finite")

    @property
    def ratio(self) -> float:
        return self.omega_max / self.omega_min

    def frequency(self, t) -> np.ndarray:
        """Instantaneous frequency (rad/s) at t (s), inside the sweep."""
        s = np.clip((np.asarray(t, dtype=float) - self.start) / self.duration, 0.0, 1.0)
        return self.omega_min * self.ratio ** s

    def envelope(self, t) -> np.ndarray:
        tau = np.asarray(t, dtype=float) - self.start
        env = np.where((tau >= 0) & (tau <= self.duration), 1.0, 0.0)
        if self.fade > 0:
            a = np.clip(tau / self.fade, 0.0, 1.0)
            b = np.clip((self.duration - tau) / self.fade, 0.0, 1.0)
            env = env * 0.5 * (1 - np.cos(math.pi * a)) * 0.5 * (1 - np.cos(math.pi * b))
        return env

    def value(self, t) -> np.ndarray:
        """Input u(t) (the amplitude's unit); zero outside the sweep."""
        tau = np.clip(np.asarray(t, dtype=float) - self.start, 0.0, self.duration)
        lr = math.log(self.ratio)
        phase = self.omega_min * self.duration / lr * (np.exp(lr * tau / self.duration) - 1)
        return self.amplitude * self.envelope(t) * np.sin(phase)


def spectral_response(u, y, dt: float, window_s: float, overlap: float = 0.75,
                      omega_range=(0.3, 30.0), input_name: str = "u",
                      output_name: str = "y", differentiate: bool = False
                      ) -> FrequencyResponse:
    """H1 frequency-response estimate with squared coherence.

    Args:
        u, y: input and output time histories, equally spaced by dt (s), perturbations.
        window_s: window length (s).
        overlap: fraction of a window shared with the next, in [0, 1).
        omega_range: frequencies kept (rad/s).
        differentiate: estimate from dy/dt (for integrating responses, see above).
    Returns:
        FrequencyResponse with ``coherence`` set.
    """
    from scipy.signal import csd, welch
    u = np.asarray(u, dtype=float)
    y = np.asarray(y, dtype=float)
    if u.shape != y.shape or u.ndim != 1:
        raise ValueError("u and y must be 1-D and of the same length")
    if not (0 <= overlap < 1):
        raise ValueError(f"overlap must be in [0, 1), got {overlap!r}")
    fs = 1.0 / dt
    nperseg = int(round(window_s * fs))
    if nperseg < 8 or nperseg > len(u):
        raise ValueError(f"window of {window_s} s does not fit a record of "
                         f"{len(u) * dt:.4g} s")
    if differentiate:
        y = np.gradient(y, dt)
    kw = dict(fs=fs, window="hann", nperseg=nperseg, noverlap=int(overlap * nperseg),
              detrend="linear")
    f, Guy = csd(u, y, **kw)
    _, Guu = welch(u, **kw)
    _, Gyy = welch(y, **kw)
    omega = 2 * math.pi * f
    keep = (omega >= omega_range[0]) & (omega <= omega_range[1]) & (Guu > 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        H = Guy[keep] / Guu[keep]
        coh = np.abs(Guy[keep]) ** 2 / (Guu[keep] * Gyy[keep])
    if differentiate:
        H = H / (1j * np.sin(omega[keep] * dt) / dt)
    return FrequencyResponse(omega[keep], H, input_name, output_name,
                             np.nan_to_num(coh, nan=0.0))
