"""Chirp and spectral estimate recover a known linear system's frequency response."""

import math

import numpy as np
import pytest
from scipy.signal import lsim

from heli_fmu.hq.sweep import Chirp, spectral_response

DT = 0.005


def test_chirp_shape():
    c = Chirp(amplitude=0.02, omega_min=0.3, omega_max=30.0, duration=100.0, fade=5.0)
    t = np.arange(0.0, 110.0, DT)
    u = c.value(t)
    assert np.max(np.abs(u)) <= 0.02 + 1e-15
    assert u[0] == 0.0 and np.all(u[t > 100.0] == 0.0)
    assert c.frequency(0.0) == pytest.approx(0.3) and c.frequency(100.0) == pytest.approx(30)
    # the instantaneous frequency is the derivative of the phase: count zero crossings
    # in the middle of the sweep (constant envelope) against the integral of omega / pi
    mid = (t > 20) & (t < 60)
    crossings = np.count_nonzero(np.diff(np.sign(u[mid])) != 0)
    lr = math.log(100.0)
    expected = 0.3 * 100 / lr * (math.exp(lr * 0.6) - math.exp(lr * 0.2)) / math.pi
    assert abs(crossings - expected) <= 1
    # fade: a quarter of the way into the fade the envelope is sin^2(pi/8)
    assert c.envelope(1.25) == pytest.approx(math.sin(math.pi / 8) ** 2)


def second_order_with_delay(wn=5.0, zeta=0.4, delay=0.04):
    """y = wn^2 e^(-delay s) / (s^2 + 2 zeta wn s + wn^2) u"""
    def H(w):
        s = 1j * w
        return wn ** 2 * np.exp(-s * delay) / (s * s + 2 * zeta * wn * s + wn ** 2)

    def run(t, u):
        n = int(round(delay / DT))
        ud = np.concatenate([np.zeros(n), u[:len(u) - n]])
        return lsim(([wn ** 2], [1.0, 2 * zeta * wn, wn ** 2]), ud, t)[1]
    return H, run


def rate_system(K=2.0, T=0.12):
    """y = K / (s (T s + 1)) u: an attitude response to a rate-type control"""
    def H(w):
        s = 1j * w
        return K / (s * (T * s + 1))

    def run(t, u):
        return lsim(([K], [T, 1.0, 0.0]), u, t)[1]
    return H, run


@pytest.mark.parametrize("system,differentiate", [(second_order_with_delay, False),
                                                  (rate_system, True)])
def test_sweep_recovers_response_where_coherent(system, differentiate):
    H, run = system()
    chirp = Chirp(amplitude=0.01, omega_min=0.3, omega_max=30.0, duration=150.0, fade=5.0,
                  start=2.0)
    t = np.arange(0.0, 160.0, DT)
    u = chirp.value(t)
    y = run(t, u)
    est = spectral_response(u, y, DT, window_s=2 * 2 * math.pi / 0.3, overlap=0.75,
                            differentiate=differentiate)
    good = est.coherence > 0.9
    band = (est.omega >= 0.5) & (est.omega <= 20.0)
    # the estimate is coherent over nearly all of the band (a failing estimate is not)
    assert np.count_nonzero(good & band) >= 0.9 * np.count_nonzero(band)
    exact = H(est.omega[good])
    err_db = 20 * np.log10(np.abs(est.response[good]) / np.abs(exact))
    err_deg = np.degrees(np.angle(est.response[good] / exact))
    print(f"{system.__name__}: max |error| {np.max(np.abs(err_db)):.3f} dB, "
          f"{np.max(np.abs(err_deg)):.3f} deg over {np.count_nonzero(good)} points, "
          f"{est.omega[good].min():.2f}-{est.omega[good].max():.2f} rad/s")
    assert np.max(np.abs(err_db)) < 0.5
    assert np.max(np.abs(err_deg)) < 3.0


def test_drift_of_an_integrating_response_biases_the_direct_estimate():
    """Why ``differentiate`` exists: directly, the integrator's drift gives an error
    over 0.5 dB at the lowest coherent frequency although the coherence is high."""
    H, run = rate_system()
    chirp = Chirp(amplitude=0.01, duration=150.0, start=2.0)
    t = np.arange(0.0, 160.0, DT)
    u = chirp.value(t)
    est = spectral_response(u, run(t, u), DT, window_s=2 * 2 * math.pi / 0.3)
    good = est.coherence > 0.9
    err_db = 20 * np.log10(np.abs(est.response[good]) / np.abs(H(est.omega[good])))
    assert np.max(np.abs(err_db)) > 0.5


def test_noise_lowers_coherence():
    H, run = second_order_with_delay()
    chirp = Chirp(amplitude=0.01, duration=150.0)
    t = np.arange(0.0, 155.0, DT)
    u = chirp.value(t)
    y = run(t, u) + np.random.default_rng(1).normal(0.0, 0.01, len(t))
    est = spectral_response(u, y, DT, window_s=40.0)
    clean = spectral_response(u, run(t, u), DT, window_s=40.0)
    hi = est.omega > 10.0          # where the response is small against the noise
    assert np.median(est.coherence[hi]) < np.median(clean.coherence[hi]) - 0.2
