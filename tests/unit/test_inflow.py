"""Inflow models against momentum theory and the Pitt-Peters closed forms."""

import math

import numpy as np
import pytest
import scipy.optimize

from heli_fmu.physics.inflow.drees import drees_coefficients, drees_harmonics
from heli_fmu.physics.inflow.momentum import momentum_inflow
from heli_fmu.physics.inflow.pitt_peters import pitt_peters_rates

CT = 0.0056


def test_momentum_inflow_hover_and_forward_flight():
    # Newton to |step| < 1e-15 on lambda ~ 0.05: rel 1e-12 is round-off. Glauert's high-
    # speed limit holds to O((lambda / mu)^2) = 3e-4 at mu = 0.4: bound 1e-3.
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
    # k_c carries the factor mu: zero in hover whatever the inflow (windmill, lambda < 0)
    assert drees_coefficients(0.0, -0.05) == (0.0, 0.0)
    assert drees_coefficients(0.0, 0.0) == (0.0, 0.0)


def _steady(CT_, CL, CM, mu, mu_z):
    def f(lam):
        return pitt_peters_rates(lam[0], lam[1], lam[2], CT_, CL, CM, mu, mu_z, 1.0, 0.0, 1.0)
    sol = scipy.optimize.fsolve(f, [0.05, 0.0, 0.0], xtol=1e-14)
    assert np.max(np.abs(f(sol))) < 1e-12
    return sol


def test_pitt_peters_steady_hover_is_momentum_theory():
    # fsolve to xtol 1e-14 on states ~ 0.05: rel 1e-10 leaves a margin of 100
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


# --- Pitt-Peters against the published matrices (Peters & HaQuang 1988; the paper's
# eq. A.2-A.3, with the notes' corrected A.1) -------------------------------------------

def _published_rates(lam, forcing, mu, mu_z):
    """{lambda_0, lambda_1s, lambda_1c}' = M^-1 ({C_T, C_L, C_M} - L^-1 {lambda}), built
    with numpy from the matrices as printed (wind axes = hub axes in straight flight)."""
    lam0 = lam[0]
    lam_t = mu_z + lam0
    V_T = math.hypot(mu, lam_t)
    V_m = (mu * mu + lam_t * (lam_t + lam0)) / V_T
    chi = math.atan2(mu, lam_t)
    X = math.tan(chi / 2)
    Lt = np.array([[0.5, 0.0, 15 * math.pi / 64 * X],
                   [0.0, -4 / (1 + math.cos(chi)), 0.0],
                   [15 * math.pi / 64 * X, 0.0, -4 * math.cos(chi) / (1 + math.cos(chi))]])
    L = Lt @ np.diag([1 / V_T, 1 / V_m, 1 / V_m])
    M = np.diag([8 / (3 * math.pi), -16 / (45 * math.pi), -16 / (45 * math.pi)])
    return np.linalg.solve(M, np.asarray(forcing) - np.linalg.solve(L, lam))


@pytest.mark.parametrize("mu,mu_z", [(0.05, 0.0), (0.15, 0.01), (0.3, 0.03), (0.3, -0.01)])
def test_pitt_peters_rates_are_the_published_matrices_in_forward_flight(mu, mu_z):
    """Off-equilibrium states and moment forcing, so that every entry of L (the skew
    coupling 15 pi X / 64 both ways, the cos(chi) terms) and of M enters."""
    rng = np.random.default_rng(int(mu * 100))
    for _ in range(5):
        lam = np.array([0.04, 0.0, 0.0]) + rng.normal(scale=[0.01, 0.01, 0.01])  # 0, 1s, 1c
        forcing = np.array([CT, 0.0, 0.0]) + rng.normal(scale=[5e-4, 2e-4, 2e-4])
        d0, dc, ds = pitt_peters_rates(lam[0], lam[2], lam[1], forcing[0], forcing[1],
                                       forcing[2], mu, mu_z, 1.0, 0.0, 1.0)
        ref = _published_rates(lam, forcing, mu, mu_z)
        # round-off of a 3x3 solve with entries O(1-20): 1e-12 of the largest rate
        np.testing.assert_allclose([d0, ds, dc], ref, rtol=0, atol=1e-12 * np.max(np.abs(ref)))


def _step_time_constant(index, forcing_step, final):
    """Time constant (in tau = Omega t) of one hover inflow state after a small step in
    its forcing, measured from an integration of pitt_peters_rates: the time it takes to
    cover 1 - 1/e of the way to the closed-form steady value `final`."""
    import scipy.integrate
    lam0 = math.sqrt(CT / 2)
    base = np.array([CT, 0.0, 0.0])
    forcing = base + forcing_step

    def f(_t, y):       # y = lambda_0, lambda_1c, lambda_1s (kernel order)
        return pitt_peters_rates(y[0], y[1], y[2], forcing[0], forcing[1], forcing[2],
                                 0.0, 0.0, 1.0, 0.0, 1.0)
    sol = scipy.integrate.solve_ivp(f, (0, 20.0), [lam0, 0.0, 0.0], rtol=1e-12, atol=1e-15,
                                    dense_output=True)
    tau = np.linspace(0, 20.0, 20001)
    y = sol.sol(tau)[index]
    start = y[0]
    target = start + (1 - math.exp(-1)) * (final - start)
    i = np.argmax(np.abs(y - start) >= abs(target - start))
    return tau[i]


def test_inflow_time_constants_from_a_thrust_step():
    """Hover, linearised: M11 lambda_0' + 4 lambda_0 dlambda_0 = dC_T, so
    tau_0 = M11 / (4 lambda_0); the cyclic states decay with M22 = M33 = -16/(45 pi) against
    L22^-1 = -V_m / 2 = -lambda_0: tau_1 = 16 / (45 pi lambda_0)."""
    lam0 = math.sqrt(CT / 2)
    tau_0 = 8 / (3 * math.pi) / (4 * lam0)
    tau_1 = 16 / (45 * math.pi * lam0)
    # a 1e-3 relative step: non-linearity O(1e-3), time grid 1e-3 tau
    # steady values: lambda_0 = sqrt(C_T / 2); lambda_1s = -C_L / lambda_0,
    # lambda_1c = -C_M / lambda_0 (L22^-1 = L33^-1 = -lambda_0)
    t0 = _step_time_constant(0, [1e-3 * CT, 0, 0], math.sqrt(1.001 * CT / 2))
    t1s = _step_time_constant(2, [0, 1e-6, 0], -1e-6 / lam0)
    t1c = _step_time_constant(1, [0, 0, 1e-6], -1e-6 / lam0)
    assert t0 == pytest.approx(tau_0, rel=3e-3)
    assert t1s == pytest.approx(tau_1, rel=3e-3)
    assert t1c == pytest.approx(tau_1, rel=3e-3)


def test_updated_drees_inflow_in_the_kernel_is_momentum_theory_of_the_instant():
    """Updated Drees (eq. 2 with the instantaneous thrust): the kernel's lambda_0 solves
    lambda_0 = C_T / (2 sqrt(mu^2 + (mu_z + lambda_0)^2)) with the C_T it reports, and its
    harmonics are lambda_0 times the Drees k_c, k_s (wind along hub x here)."""
    from heli_fmu.physics import conventions as C
    from heli_fmu.data.config import load_helicopter
    from heli_fmu.physics.dynamics import derivatives, work_arrays
    from heli_fmu.physics.kernel_params import kernel_params
    p = kernel_params(load_helicopter(), C.UPDATED_DREES)
    x = np.zeros(C.N_STATES)
    x[C.IU], x[C.IW] = 40.0, 1.5
    x[C.IBETA:C.IBETA + 4] = [0.04, 0.05, 0.03, 0.045]
    x[C.IAZIMUTH] = 0.4
    xdot, aux, wk = work_arrays()
    derivatives(x, np.radians([8.0, 1.5, -2.0, 7.0]), p.record[0], False, xdot, aux, wk)
    mu, mu_z, lam0 = aux[C.A_MU], aux[C.A_MUZ], aux[C.A_LAM0]
    tip = p.Omega * p.R
    assert mu == pytest.approx(40.0 / tip, rel=1e-12)
    assert mu_z == pytest.approx(-1.5 / tip, rel=1e-12)
    # Newton to 1e-15 on lambda_0 ~ 0.03
    assert lam0 == pytest.approx(aux[C.A_CT] / (2 * math.hypot(mu, mu_z + lam0)), rel=1e-10)
    V = math.hypot(mu, mu_z + lam0)
    k_c = 4 / 3 * ((1 - 1.8 * mu ** 2) * V / mu - (mu_z + lam0) / mu)   # notes' first form
    assert aux[C.A_LAM1C] == pytest.approx(lam0 * k_c, rel=1e-10)
    assert aux[C.A_LAM1S] == pytest.approx(lam0 * -2 * mu, rel=1e-10)


def test_drees_harmonics_are_lambda_0_times_the_coefficients_turned_to_hub_axes():
    """lambda_1c, lambda_1s = lambda_0 (k_c, k_s) at the total inflow mu_z + lambda_0, in
    wind axes; turned by the wind azimuth (cos, sin) = (0.6, 0.8) into hub axes."""
    lam0, mu, mu_z = 0.03, 0.15, 0.01
    k_c, k_s = drees_coefficients(mu, mu_z + lam0)
    assert drees_harmonics(lam0, mu, mu_z, 1.0, 0.0) == pytest.approx(
        (lam0 * k_c, lam0 * k_s), rel=1e-14)
    c, s = 0.6, 0.8
    lc, ls = drees_harmonics(lam0, mu, mu_z, c, s)
    # lambda_0 [k_c cos(psi - psi_w) + k_s sin(psi - psi_w)] expanded in cos psi, sin psi
    assert (lc, ls) == pytest.approx((lam0 * (k_c * c - k_s * s), lam0 * (k_c * s + k_s * c)),
                                     rel=1e-14)


@pytest.mark.parametrize("rotation", [1.0, -1.0])
def test_wind_azimuth_of_sideways_flight(rotation):
    """Harmonics in wind axes take the advancing blade at az' = 90 deg. A counter-clockwise
    rotor (azimuth 0 over the tail, 90 deg to the right) flying to the right: the blade
    moving right is the one over the tail (az = 0), so the wind azimuth is -90 deg; for a
    clockwise rotor, +90 deg. Flying forward: 0."""
    from heli_fmu.physics.inflow.momentum import wind_axes
    assert wind_axes(0.1, 0.0, rotation) == pytest.approx((0.1, 1.0, 0.0))
    assert wind_axes(0.0, 0.1, rotation) == pytest.approx((0.1, 0.0, -rotation))
    mu, c, s = wind_axes(0.06, 0.08, rotation)
    assert (mu, c, s) == pytest.approx((0.1, 0.6, -0.8 * rotation), rel=1e-14)


def test_updated_drees_in_sideslip():
    """Updated Drees with the wind from the side: lambda_0 still solves eq. (2) with the
    reported thrust, and the harmonics are the Drees pair turned by the wind azimuth."""
    from heli_fmu.physics import conventions as C
    from heli_fmu.data.config import load_helicopter
    from heli_fmu.physics.dynamics import derivatives, work_arrays
    from heli_fmu.physics.inflow.momentum import wind_axes
    from heli_fmu.physics.kernel_params import kernel_params
    p = kernel_params(load_helicopter(), C.UPDATED_DREES)
    x = np.zeros(C.N_STATES)
    x[C.IU], x[C.IV], x[C.IW] = 30.0, 20.0, 1.0
    x[C.IBETA:C.IBETA + 4] = [0.04, 0.05, 0.03, 0.045]
    x[C.IAZIMUTH] = 0.4
    xdot, aux, wk = work_arrays()
    derivatives(x, np.radians([8.0, 1.5, -2.0, 7.0]), p.record[0], False, xdot, aux, wk)
    mu, mu_z, lam0 = aux[C.A_MU], aux[C.A_MUZ], aux[C.A_LAM0]
    assert lam0 == pytest.approx(aux[C.A_CT] / (2 * math.hypot(mu, mu_z + lam0)), rel=1e-10)
    k_c, k_s = drees_coefficients(mu, mu_z + lam0)
    tip = p.Omega * p.R
    _, c, s = wind_axes(30.0 / tip, (20.0 + 0.0) / tip, 1.0)
    assert aux[C.A_LAM1C] == pytest.approx(lam0 * (k_c * c - k_s * s), rel=1e-10)
    assert aux[C.A_LAM1S] == pytest.approx(lam0 * (k_c * s + k_s * c), rel=1e-10)
