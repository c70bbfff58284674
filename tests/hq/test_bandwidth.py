"""ADS-33E bandwidth and phase delay against closed forms.

H(s) = K e^(-tau s) / (s (T s + 1)): phase phi(w) = -pi/2 - atan(w T) - w tau,
gain |H| = K / (w sqrt(1 + w^2 T^2)).
Choosing omega_180 and T fixes tau = (pi/2 - atan(omega_180 T)) / omega_180. Then
    tau_p = (-pi - phi(2 omega_180)) / (2 omega_180)
          = (atan(2 omega_180 T) + 2 omega_180 tau - pi/2) / (2 omega_180),
    omega_BW_gain: w^2 (1 + w^2 T^2) = omega_180^2 (1 + omega_180^2 T^2) / 10^(6/10)
                   a quadratic in w^2,
    omega_BW_phase: atan(w T) + w tau = pi/4, one root (the left side increases with w).
With T = 0 everything is explicit: omega_180 = pi/(2 tau), omega_BW_phase = pi/(4 tau),
omega_BW_gain = omega_180 / 10^(6/20), tau_p = tau/2.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from heli_fmu.hq.bandwidth import ATTITUDE, RATE, attitude_bandwidth
from heli_fmu.hq.frequency import log_grid


def rate_system(K, T, tau):
    return lambda w: K * np.exp(-1j * w * tau) / (1j * w * (1j * w * T + 1))


def closed_form(w180, T):
    tau = (math.pi / 2 - math.atan(w180 * T)) / w180
    c = w180 ** 2 * (1 + w180 ** 2 * T ** 2) / 10 ** 0.6
    w_gain = (math.sqrt((-1 + math.sqrt(1 + 4 * T ** 2 * c)) / (2 * T ** 2)) if T > 0
              else math.sqrt(c))
    w_phase = brentq(lambda w: math.atan(w * T) + w * tau - math.pi / 4, 1e-6, w180)
    tau_p = (math.atan(2 * w180 * T) + 2 * w180 * tau - math.pi / 2) / (2 * w180)
    return tau, w_gain, w_phase, tau_p


@pytest.mark.parametrize("w180,T", [(6.0, 0.0), (6.0, 0.1), (12.0, 0.25), (3.0, 1.0)])
@pytest.mark.parametrize("exact", [True, False])
def test_rate_response_bandwidth_and_phase_delay(w180, T, exact):
    tau, w_gain, w_phase, tau_p = closed_form(w180, T)
    if T == 0:                                        # the explicit forms
        assert w_phase == pytest.approx(math.pi / (4 * tau), rel=1e-12)
        assert tau_p == pytest.approx(tau / 2, rel=1e-12)
    H = rate_system(2.5, T, tau)
    omega = log_grid(0.1, 100.0, 3000)
    res = attitude_bandwidth(omega, H(omega), RATE, response_fn=H if exact else None)
    rel = 1e-9 if exact else 2e-4
    assert res.omega_180 == pytest.approx(w180, rel=rel)
    assert res.omega_bw_phase == pytest.approx(w_phase, rel=rel)
    assert res.omega_bw_gain == pytest.approx(w_gain, rel=rel)
    assert res.phase_delay == pytest.approx(tau_p, rel=rel, abs=1e-9)
    assert res.bandwidth == pytest.approx(min(w_gain, w_phase), rel=rel)
    assert res.criterion == ("gain" if w_gain < w_phase else "phase")


@pytest.mark.parametrize("zeta", [0.15, 0.7])
def test_rate_response_with_second_order_mode(zeta):
    """H = K wn^2 / (s (s^2 + 2 zeta wn s + wn^2)): phase -pi/2 - atan2(2 zeta wn w,
    wn^2 - w^2), so omega_180 = wn, omega_BW_phase = wn (sqrt(zeta^2 + 1) - zeta),
    tau_p = (pi/2 - atan(4 zeta / 3)) / (2 wn), and omega_BW_gain is the smallest root
    x = w^2 < wn^2 of x ((wn^2 - x)^2 + 4 zeta^2 wn^2 x) = 4 zeta^2 wn^6 / 10^(6/10).
    A light mode is gain-limited, a well-damped one phase-limited."""
    K, wn = 3.0, 4.0
    H = lambda w: K * wn ** 2 / (1j * w * ((1j * w) ** 2 + 2 * zeta * wn * 1j * w  # noqa
                                           + wn ** 2))
    w_phase = wn * (math.sqrt(zeta ** 2 + 1) - zeta)
    tau_p = (math.pi / 2 - math.atan(4 * zeta / 3)) / (2 * wn)
    a = wn ** 2
    roots = np.roots([1.0, -2 * a + 4 * zeta ** 2 * a, a ** 2,
                      -4 * zeta ** 2 * a ** 3 / 10 ** 0.6])
    x = min(r.real for r in roots if abs(r.imag) < 1e-9 and 0 < r.real < a)
    w_gain = math.sqrt(x)
    omega = log_grid(0.1, 100.0, 3000)
    res = attitude_bandwidth(omega, H(omega), RATE, response_fn=H)
    assert res.omega_180 == pytest.approx(wn, rel=1e-9)
    assert res.omega_bw_phase == pytest.approx(w_phase, rel=1e-9)
    assert res.omega_bw_gain == pytest.approx(w_gain, rel=1e-9)
    assert res.phase_delay == pytest.approx(tau_p, rel=1e-9)
    assert res.criterion == ("gain" if zeta < 0.5 else "phase")
    assert res.bandwidth == pytest.approx(min(w_gain, w_phase), rel=1e-9)


def test_attitude_response_type_uses_phase_bandwidth_only():
    # ACAH-like: K e^(-tau s) / (T s + 1)^2, phase -2 atan(w T) - w tau
    K, T, tau = 1.5, 0.2, 0.06
    H = lambda w: K * np.exp(-1j * w * tau) / (1j * w * T + 1) ** 2   # noqa: E731
    w_phase = brentq(lambda w: 2 * math.atan(w * T) + w * tau - 3 * math.pi / 4, 0.1, 50)
    omega = log_grid(0.05, 200.0, 3000)
    res = attitude_bandwidth(omega, H(omega), ATTITUDE, response_fn=H)
    assert res.bandwidth == pytest.approx(w_phase, rel=1e-9)
    assert res.criterion == "phase"
    rate = attitude_bandwidth(omega, H(omega), RATE, response_fn=H)
    assert rate.bandwidth == pytest.approx(min(rate.omega_bw_gain, w_phase), rel=1e-9)


def test_negative_control_sense_and_missing_crossings():
    H = rate_system(-1.0, 0.1, 0.05)
    omega = log_grid(0.1, 100.0, 2000)
    flipped = attitude_bandwidth(omega, H(omega), RATE, sign=-1.0, response_fn=H)
    plain = attitude_bandwidth(omega, -H(omega), RATE, response_fn=lambda w: -H(w))
    assert flipped.bandwidth == pytest.approx(plain.bandwidth, rel=1e-12)
    # no -180 deg crossing: no gain bandwidth, no phase delay, and it says so
    lag = lambda w: 1.0 / (1j * w * (0.1j * w + 1))                    # noqa: E731
    res = attitude_bandwidth(omega, lag(omega), RATE)
    assert res.omega_180 is None and res.phase_delay is None and res.omega_bw_gain is None
    assert res.bandwidth == pytest.approx(10.0, rel=1e-3)       # atan(0.1 w) = 45 deg
    assert any("-180" in n for n in res.notes)


def test_slow_modes_are_skipped_with_a_reference_frequency():
    """A slow unstable oscillation (the phugoid-like pair 0.0175 +- 0.35j) turns the
    phase by 360 deg below 1 rad/s; with omega_ref above it the crossings are those of
    the continuous phase phi(w) = -pi/2 - atan(wT) - w tau + arg M(jw), found here by
    root finding (arg M is near 0 above 1 rad/s, so np.angle does not wrap)."""
    from heli_fmu.hq.bandwidth import reference_frequency
    K, T, tau = 2.0, 0.1, 0.08
    num, den = [1.0, 0.012, 0.09], [1.0, -0.035, 0.1225]
    M = lambda w: np.polyval(num, 1j * w) / np.polyval(den, 1j * w)   # noqa: E731
    H = lambda w: M(w) * rate_system(K, T, tau)(w)                    # noqa: E731
    phi = lambda w: -math.pi / 2 - math.atan(w * T) - w * tau + np.angle(M(w))  # noqa
    w180 = brentq(lambda w: phi(w) + math.pi, 1.0, 50.0)
    w135 = brentq(lambda w: phi(w) + 3 * math.pi / 4, 1.0, 50.0)
    tau_p = (-math.pi - phi(2 * w180)) / (2 * w180)
    omega = log_grid(0.05, 100.0, 3000)
    w_ref = reference_frequency(np.roots(den))
    assert w_ref == pytest.approx(2 * abs(np.roots(den)[0]), rel=1e-12)
    res = attitude_bandwidth(omega, H(omega), RATE, response_fn=H, omega_ref=w_ref)
    assert res.omega_180 == pytest.approx(w180, rel=1e-9)
    assert res.omega_bw_phase == pytest.approx(w135, rel=1e-9)
    assert res.phase_delay == pytest.approx(tau_p, rel=1e-9)
    # from the bottom of the range the slow pair's phase turn spoils the branch
    naive = attitude_bandwidth(omega, H(omega), RATE, response_fn=H)
    assert naive.omega_bw_phase != pytest.approx(w135, rel=1e-3)
