"""Inflow models against momentum theory and the Pitt-Peters closed forms."""

import math

import numpy as np
import pytest
import scipy.optimize

from heli_fmu.inflow.drees import drees_coefficients
from heli_fmu.inflow.momentum import momentum_inflow
from heli_fmu.inflow.pitt_peters import pitt_peters_rates

CT = 0.0056


def test_momentum_inflow_hover_and_forward_flight():
    assert momentum_inflow(CT, 0.0, 0.0) == pytest.approx(math.sqrt(CT / 2), rel=1e-12)
    for mu, mu_z in [(0.05, 0.0), (0.1, 0.01), (0.3, 0.02)]:
        li = momentum_inflow(CT, mu, mu_z)
        assert li == pytest.approx(CT / (2 * math.hypot(mu, mu_z + li)), rel=1e-12)
    # high speed: Glauert's lambda_i -> C_T / (2 mu)
    assert momentum_inflow(CT, 0.4, 0.0) == pytest.approx(CT / 0.8, rel=1e-3)


def test_drees_kc_equals_the_paper_form_and_is_finite_in_hover():
    for mu, lam in [(0.05, 0.045), (0.1, 0.03), (0.3, 0.02)]:
        chi = math.atan2(mu, lam)
        paper = 4 / 3 * ((1 - 1.8 * mu ** 2) / math.sin(chi) - 1 / math.tan(chi))
        k_c, k_s = drees_coefficients(mu, lam)
        assert k_c == pytest.approx(paper, rel=1e-12)
        assert k_s == -2 * mu
    assert drees_coefficients(0.0, 0.05) == (0.0, 0.0)


def _steady(CT_, CL, CM, mu, mu_z):
    def f(lam):
        return pitt_peters_rates(lam[0], lam[1], lam[2], CT_, CL, CM, mu, mu_z, 1.0, 0.0, 1.0)
    sol = scipy.optimize.fsolve(f, [0.05, 0.0, 0.0], xtol=1e-14)
    assert np.max(np.abs(f(sol))) < 1e-12
    return sol


def test_pitt_peters_steady_hover_is_momentum_theory():
    lam0, lam1c, lam1s = _steady(CT, 0.0, 0.0, 0.0, 0.0)
    assert lam0 == pytest.approx(math.sqrt(CT / 2), rel=1e-10)
    assert abs(lam1c) < 1e-14 and abs(lam1s) < 1e-14


@pytest.mark.parametrize("mu,mu_z", [(0.05, 0.0), (0.1, 0.005), (0.2, 0.01), (0.3, 0.02)])
def test_pitt_peters_steady_forward_flight(mu, mu_z):
    lam0, lam1c, lam1s = _steady(CT, 0.0, 0.0, mu, mu_z)
    V_T = math.hypot(mu, mu_z + lam0)
    assert lam0 == pytest.approx(CT / (2 * V_T), rel=1e-10)
    chi = math.atan2(mu, mu_z + lam0)
    assert lam1c / lam0 == pytest.approx(15 * math.pi / 32 * math.tan(chi / 2), rel=1e-10)
    assert abs(lam1s) < 1e-14


def test_pitt_peters_moment_signs():
    """Lift on the advancing side (C_L < 0) gives lambda_1s > 0; lift over the tail
    (C_M < 0) gives lambda_1c > 0 (physics notes)."""
    _, _, lam1s = _steady(CT, -1e-4, 0.0, 0.0, 0.0)
    _, lam1c, _ = _steady(CT, 0.0, -1e-4, 0.0, 0.0)
    assert lam1s > 0 and lam1c > 0
    lam0 = math.sqrt(CT / 2)
    assert lam1s == pytest.approx(2e-4 / (2 * lam0), rel=1e-8)   # -2 C_L / V_m, V_m = 2 lam0


def test_pitt_peters_turns_with_the_wind():
    """Wind from 90 deg to the right: the skew coupling moves to the sine harmonic."""
    mu, mu_z = 0.1, 0.005
    ahead = _steady(CT, 0.0, 0.0, mu, mu_z)

    def f(lam):
        return pitt_peters_rates(lam[0], lam[1], lam[2], CT, 0.0, 0.0, mu, mu_z, 0.0, -1.0, 1.0)
    side = scipy.optimize.fsolve(f, [0.05, 0.0, 0.0], xtol=1e-14)
    assert side[0] == pytest.approx(ahead[0], rel=1e-10)
    assert side[2] == pytest.approx(-ahead[1], rel=1e-8) and abs(side[1]) < 1e-12
