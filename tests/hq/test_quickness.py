"""Attitude quickness against closed forms, and from pulses through the non-linear model."""

import math

import numpy as np
import pytest

from heli_fmu.hq.quickness import attitude_quickness, pulse_quickness


def test_first_order_rate_response_to_a_pulse():
    """p = K/(Ts+1) after a pulse A for D s: p_pk = K A (1 - e^(-D/T)), the attitude
    settles at K A D (the rate decays without returning through zero), so the quickness
    is (1 - e^(-D/T)) / D."""
    K, T, A, D = 8.0, 0.2, 0.02, 0.5
    t = np.arange(0.0, 8.0, 0.001)
    p = np.where(t <= D, K * A * (1 - np.exp(-t / T)),
                 K * A * (1 - math.exp(-D / T)) * np.exp(-(t - D) / T))
    phi = np.where(t <= D, K * A * (t - T * (1 - np.exp(-t / T))),
                   K * A * D - T * p)
    q = attitude_quickness(t, p, phi)
    assert not q.settled
    assert q.peak_rate == pytest.approx(K * A * (1 - math.exp(-D / T)), rel=1e-9)
    assert q.peak_attitude_change == pytest.approx(K * A * D, rel=1e-9)
    assert q.quickness == pytest.approx((1 - math.exp(-D / T)) / D, rel=1e-9)


def test_attitude_response_with_overshoot():
    """Second-order attitude step response: the peak rate wn e^(-zeta wn t_p) at
    t_p = atan2(sqrt(1 - zeta^2), zeta) / wd, the first attitude extremum
    1 + exp(-zeta pi / sqrt(1 - zeta^2)) at pi / wd where the rate returns through 0."""
    wn, zeta = 4.0, 0.3
    wd = wn * math.sqrt(1 - zeta ** 2)
    t = np.arange(0.0, 10.0, 1e-4)
    e = np.exp(-zeta * wn * t)
    phi = 1 - e * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t))
    p = wn / math.sqrt(1 - zeta ** 2) * e * np.sin(wd * t)
    q = attitude_quickness(t, p, phi)
    t_p = math.atan2(math.sqrt(1 - zeta ** 2), zeta) / wd
    assert q.settled
    assert q.peak_rate == pytest.approx(wn * math.exp(-zeta * wn * t_p), rel=1e-6)
    assert q.peak_attitude_change == pytest.approx(
        1 + math.exp(-zeta * math.pi / math.sqrt(1 - zeta ** 2)), rel=1e-6)


def test_pulses_through_the_nonlinear_model(get_model, get_trim):
    model, op = get_model("drees"), get_trim("drees")
    qs = pulse_quickness(model, op, "roll", np.radians([0.5, 1.0, 4.0]))
    # small pulses are in the linear range: quickness independent of size, attitude
    # change proportional to it
    assert qs[1].quickness == pytest.approx(qs[0].quickness, rel=0.01)
    assert qs[1].peak_attitude_change == pytest.approx(2 * qs[0].peak_attitude_change,
                                                       rel=0.01)
    assert all(q.quickness > 0 and q.settled for q in qs)
    shorter = pulse_quickness(model, op, "roll", np.radians([1.0]), record=3.0)[0]
    assert shorter.quickness == pytest.approx(qs[1].quickness, rel=1e-9)
