"""Forward-flight trim (mu above 0.05) against closed forms."""

import math

import numpy as np
import pytest


@pytest.mark.parametrize("mu", [0.1, 0.3])
def test_dynamic_inflow_trim_is_the_published_steady_pitt_peters_solution(get_trim, mu):
    """In a trimmed (periodic) flight the mean dynamic-inflow states are the steady
    solution {lambda} = [L] {C_T, C_L, C_M} with the published L matrix (notes' corrected
    A.1 with A.2), evaluated at the trim's own mean forcing, mu, mu_z and lambda_0: not
    lambda_0 = C_T / (2 V_T) alone, the moment C_M feeds lambda_0 through the skew term
    (4.6 % at mu = 0.3). The means of the periodic solution differ from the steady
    solution by the 4/rev ripple's second-order terms: measured 1.2e-6 of lambda_0;
    bound 5e-6."""
    a = get_trim("dynamic", mu).aux
    lam0 = a["lambda_0"]
    lam = a["mu_z"] + lam0
    V_T = math.hypot(a["mu"], lam)
    V_m = (a["mu"] ** 2 + lam * (lam + lam0)) / V_T
    chi = math.atan2(a["mu"], lam)
    X = math.tan(chi / 2)
    Lt = np.array([[0.5, 0, 15 * math.pi / 64 * X],
                   [0, -4 / (1 + math.cos(chi)), 0],
                   [15 * math.pi / 64 * X, 0, -4 * math.cos(chi) / (1 + math.cos(chi))]])
    L = Lt @ np.diag([1 / V_T, 1 / V_m, 1 / V_m])
    steady = L @ np.array([a["C_T"], a["C_L"], a["C_M"]])
    ours = np.array([lam0, a["lambda_1s"], a["lambda_1c"]])
    np.testing.assert_allclose(ours, steady, rtol=0, atol=5e-6 * lam0)
    # forward flight: the longitudinal inflow gradient is large and positive
    assert a["lambda_1c"] > 0.5 * lam0


@pytest.mark.parametrize("inflow,mu,turn_deg_s", [("dynamic", 0.3, 0.0),
                                                  ("dynamic", 0.2, 23.4),
                                                  ("updated_drees", 0.2, -23.4)])
def test_trimmed_state_is_level_flight_at_the_airspeed_and_turn_rate(get_trim, get_model,
                                                                     inflow, mu, turn_deg_s):
    """The trim's body state, turned to earth axes by eq. (8)'s Euler angles: no vertical
    speed, horizontal speed mu Omega R, heading rate the turn rate. Round-off (1e-9)."""
    from heli_fmu.physics.rigid_body import attitude_rates, earth_velocity
    op = get_trim(inflow, mu, math.radians(turn_deg_s))
    p = get_model(inflow).params
    u, v, w, pp, q, r, theta, phi = op.x0[:8]
    xe, ye, ze = earth_velocity(u, v, w, theta, phi, 0.0)
    V = mu * p.Omega * p.R
    assert abs(ze) < 1e-9 * V
    assert math.hypot(xe, ye) == pytest.approx(V, rel=1e-9)
    assert abs(v) < 1e-9 * V                           # no sideslip
    dtheta, dphi, dpsi = attitude_rates(pp, q, r, theta, phi)
    assert dpsi == pytest.approx(math.radians(turn_deg_s), abs=1e-9)
    assert abs(dtheta) < 1e-9 and abs(dphi) < 1e-9
    if turn_deg_s:
        # coordinated turn: bank tan(phi) ~ V psi' / g, to the side of the turn
        assert np.sign(phi) == np.sign(turn_deg_s)
