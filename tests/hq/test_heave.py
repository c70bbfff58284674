"""The first-order-plus-delay heave fit recovers a synthetic response."""

import numpy as np
import pytest
from scipy.signal import lsim

from heli_fmu.hq.heave import first_order_delay_step, fit_heave


@pytest.mark.parametrize("K,T,tau", [(150.0, 0.94, 0.0), (80.0, 2.5, 0.15),
                                     (40.0, 6.0, 0.3)])
def test_recovers_exact_parameters(K, T, tau):
    t = np.arange(0.0, 7.0, 0.01)
    step = np.radians(1.0)
    y = first_order_delay_step(t, K, T, tau, step, step_time=1.0)
    fit = fit_heave(t, y, step, step_time=1.0)
    assert fit.K == pytest.approx(K, rel=1e-6)
    assert fit.T == pytest.approx(T, rel=1e-6)
    assert fit.tau == pytest.approx(tau, abs=1e-6)
    assert fit.r_squared == pytest.approx(1.0, abs=1e-10)
    assert fit.samples == 501


def test_noise_and_a_trim_offset():
    rng = np.random.default_rng(7)
    t = np.arange(0.0, 5.0, 0.02)
    step = 0.02
    y = 0.3 + first_order_delay_step(t, 60.0, 1.8, 0.12, step) + rng.normal(0, 0.01, len(t))
    fit = fit_heave(t, y, step)
    assert fit.K == pytest.approx(60.0, rel=0.02)
    assert fit.T == pytest.approx(1.8, rel=0.03)
    assert fit.tau == pytest.approx(0.12, abs=0.01)
    assert 0.99 < fit.r_squared < 1.0
    assert fit.rms == pytest.approx(0.01, rel=0.2)


def test_a_second_order_response_fits_worse():
    # an oscillatory response is not first order: r^2 drops, and the fit says so
    t = np.arange(0.0, 5.0, 0.01)
    u = np.ones_like(t)
    y = lsim(([4.0], [1.0, 0.4, 4.0]), u, t)[1]
    fit = fit_heave(t, y, 1.0)
    assert fit.r_squared < 0.95


def test_refuses_a_short_record():
    t = np.arange(0.0, 2.0, 0.01)
    with pytest.raises(ValueError, match="5"):
        fit_heave(t, t, 0.1)
