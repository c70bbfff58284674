"""Main-rotor blade-element loads through the kernel against closed-form integrals.

A still rotor with the blades unflapped (beta = 0, beta' = 0) and a uniform induced
inflow lambda: each element at r (fraction of R) sees U_T = Omega R (r + mu sin psi) and
U_P = lambda Omega R, so with the model's linear lift and constant profile drag

    C_T = (sigma a / 2) int_rc^1 [theta(r) (r^2 + mu^2/2) - lambda r] dr      (4 blades:
          the instantaneous sum equals the azimuthal mean up to the 3rd harmonic)
    Q   = N_b 1/2 rho c (Omega R)^2 R int_rc^1 [a (theta r lambda - lambda^2) + delta r^2] r dr
    M_k = 1/2 rho c a (Omega R)^2 R int_rc^1 (r - e) [theta(r) r^2 - lambda r] dr   (hover)

and, unflapped and still, each blade's flap acceleration is M_k / I_beta. The integrals
are done by scipy's quad here, not by the model's Gauss rule. Tolerance 1e-10: both sides
are exact quadratures of polynomials, round-off only.
"""

import math

import numpy as np
import pytest
import scipy.integrate

from heli_fmu.physics import conventions as C
from heli_fmu.data.config import load_helicopter
from heli_fmu.physics.dynamics import derivatives, work_arrays
from heli_fmu.physics.kernel_params import kernel_params

HELI = load_helicopter()
MR = HELI.main_rotor
P = kernel_params(HELI, C.UNIFORM)
LAM = 0.06
RTOL = 1e-10


def _quad(f):
    return scipy.integrate.quad(f, MR.root_cutout, 1.0, epsabs=1e-15, epsrel=1e-13)[0]


def _theta(theta_ref):
    return lambda r: theta_ref + MR.twist * (r - MR.pitch_reference_radius)


def _kernel(u=0.0, controls=(math.radians(8.0), 0.0, 0.0, 0.12), azimuth=0.3, frozen=True):
    x = np.zeros(C.N_STATES)
    x[C.IU] = u
    x[C.ILAMBDA] = LAM
    x[C.IAZIMUTH] = azimuth
    xdot, aux, wk = work_arrays()
    derivatives(x, np.array(controls), P.record[0], frozen, xdot, aux, wk)
    return xdot, aux


@pytest.mark.parametrize("mu", [0.0, 0.1, 0.25])
def test_thrust_of_an_unflapped_rotor(mu):
    th = _theta(math.radians(8.0))
    C_T = 0.5 * MR.solidity * MR.lift_slope * _quad(
        lambda r: th(r) * (r * r + 0.5 * mu * mu) - LAM * r)
    for az in (0.0, 0.3, 1.1):
        _, aux = _kernel(u=mu * MR.tip_speed, azimuth=az)
        assert aux[C.A_CT] == pytest.approx(C_T, rel=RTOL)


def test_torque_and_flap_moment_of_an_unflapped_rotor_in_hover():
    th = _theta(math.radians(8.0))
    rho = HELI.atmosphere.density
    k = 0.5 * rho * MR.chord * MR.tip_speed ** 2 * MR.radius
    Q = 4 * k * MR.radius * _quad(
        lambda r: (MR.lift_slope * (th(r) * r * LAM - LAM ** 2) + MR.profile_drag * r * r) * r)
    M = k * MR.radius * MR.lift_slope * _quad(
        lambda r: (r - MR.hinge_offset) * (th(r) * r * r - LAM * r))
    xdot, aux = _kernel()
    # the reported torque is the drag's moment against the rotation: positive
    assert aux[C.A_QMR] == pytest.approx(Q, rel=RTOL)
    assert Q > 0
    np.testing.assert_allclose(xdot[C.IBETA_DOT:C.IBETA_DOT + 4], M / P.I_beta, rtol=RTOL)
    # axisymmetric: no hub moments
    assert abs(aux[C.A_CL]) < 1e-12 and abs(aux[C.A_CM]) < 1e-12


def test_cyclic_pitch_gives_a_once_per_rev_flap_moment():
    """theta_1s sin(psi): blade k's moment is M(theta_0 + theta_1s sin psi_k)."""
    th1s = math.radians(2.0)
    az = 0.3
    xdot, _ = _kernel(controls=(math.radians(8.0), 0.0, th1s, 0.12), azimuth=az)
    k = 0.5 * HELI.atmosphere.density * MR.chord * MR.tip_speed ** 2 * MR.radius ** 2
    for b in range(4):
        psi = az + b * math.pi / 2
        th = _theta(math.radians(8.0) + th1s * math.sin(psi))
        M = k * MR.lift_slope * _quad(lambda r: (r - MR.hinge_offset) * (th(r) * r * r - LAM * r))
        assert xdot[C.IBETA_DOT + b] == pytest.approx(M / P.I_beta, rel=RTOL)


def test_collective_step_heave_reaction_of_the_flapping_blades():
    """The instant of a collective step, blades unflapped and the body free: the hinges pass
    on the lift change dT less the inertial reaction S_beta dM / I_beta of the blades that
    start to flap (their body-coupling terms cancel over four blades), so
    w' = -N_b (dT - S_beta dM / I_beta) / m exactly."""
    d = math.radians(0.5)
    k = 0.5 * HELI.atmosphere.density * MR.chord * MR.lift_slope * MR.tip_speed ** 2 * MR.radius
    dT = k * d * _quad(lambda r: r * r)
    dM = k * MR.radius * d * _quad(lambda r: (r - MR.hinge_offset) * r * r)
    a, _ = _kernel(frozen=False)
    b, _ = _kernel(controls=(math.radians(8.0) + d, 0.0, 0.0, 0.12), frozen=False)
    expected = -4 * (dT - P.S_beta * dM / P.I_beta) / P.mass
    assert b[C.IW] - a[C.IW] == pytest.approx(expected, rel=1e-9)


def test_cyclic_inflow_enters_each_blade_at_its_azimuth():
    """lambda(r, psi) = lambda_0 + r (lambda_1c cos psi + lambda_1s sin psi) (hub axes)."""
    lam1c, lam1s, az = 0.012, -0.02, 0.3
    x = np.zeros(C.N_STATES)
    x[C.ILAMBDA:C.ILAMBDA + 3] = [LAM, lam1c, lam1s]
    x[C.IAZIMUTH] = az
    xdot, aux, wk = work_arrays()
    th0 = math.radians(8.0)
    derivatives(x, np.array([th0, 0.0, 0.0, 0.12]), P.record[0], True, xdot, aux, wk)
    k = 0.5 * HELI.atmosphere.density * MR.chord * MR.tip_speed ** 2 * MR.radius ** 2
    th = _theta(th0)
    for b in range(4):
        psi = az + b * math.pi / 2
        lam = lambda r: LAM + r * (lam1c * math.cos(psi) + lam1s * math.sin(psi))
        M = k * MR.lift_slope * _quad(lambda r: (r - MR.hinge_offset) * (th(r) * r * r
                                                                         - lam(r) * r))
        assert xdot[C.IBETA_DOT + b] == pytest.approx(M / P.I_beta, rel=RTOL)


@pytest.mark.parametrize("frozen", [True, False])
def test_lateral_cyclic_step_initial_roll_acceleration(frozen):
    """The instant of a theta_1s step, hover, blades unflapped: blade k's lift and hinge
    moment change by dT sin psi_k and dM sin psi_k. The hinge passes no moment yet (no
    flap, spring unloaded) but its shear dT - S_beta dM / I_beta acts at the hinge offset
    e R: a rolling moment L = -2 e R (dT - S_beta dM / I_beta) about the hub (n_x =
    -sin psi for blade k), and no vertical force (the sines sum to zero). For this
    blade the shear is negative, so the first roll is to the right, against the steady
    response. The in-plane (induced) drag -1/2 rho c a theta U_T U_P changes too, by
    sin psi_k along each blade's e_t = (sin psi, cos psi, 0): an H force
    X = -2 (1/2 rho c a Omega^2 R^3) lambda d int r dr, which pitches the body through
    the hub height (M = z_hub X). With the body held (trim inner loop) the rigid inertia takes it; with the
    body free, the blades, which do not follow a roll acceleration, take 2 c^2 / I_beta
    (c = I_beta + S_beta e R) out of Ixx and Iyy (sum of n n^T over four blades:
    2 diag(1, 1, 0)). Round-off tolerance."""
    d = math.radians(0.5)
    k = 0.5 * HELI.atmosphere.density * MR.chord * MR.lift_slope * MR.tip_speed ** 2 * MR.radius
    dT = k * d * _quad(lambda r: r * r)
    dM = k * MR.radius * d * _quad(lambda r: (r - MR.hinge_offset) * r * r)
    L0 = -2 * P.e_R * (dT - P.S_beta * dM / P.I_beta)
    assert L0 > 0
    X = -2 * k * LAM * d * _quad(lambda r: r)
    c = P.I_beta + P.S_beta * P.e_R
    removed = 0.0 if frozen else 2 * c * c / P.I_beta
    Ixx, Iyy = P.Ixx - removed, P.Iyy - removed
    det = Ixx * P.Izz - P.Ixz ** 2
    a, aux_a = _kernel(frozen=frozen)
    b, aux_b = _kernel(controls=(math.radians(8.0), 0.0, d, 0.12), frozen=frozen)
    # the aerodynamic hub moment (Pitt-Peters forcing): lift on the advancing side rolls
    # left, C_L = -2 (1/2 rho c a Omega^2 R^4) d int r^3 dr / (rho A (Omega R)^2 R)
    norm = HELI.atmosphere.density * MR.disc_area * MR.tip_speed ** 2 * MR.radius
    assert aux_b[C.A_CL] - aux_a[C.A_CL] == pytest.approx(
        -2 * k * MR.radius * d * _quad(lambda r: r ** 3) / norm, rel=1e-9)
    assert abs(aux_b[C.A_CM]) < 1e-12
    dw = b[C.IP:C.IP + 3] - a[C.IP:C.IP + 3]
    np.testing.assert_allclose(dw, [P.Izz * L0 / det, P.hub_z * X / Iyy, P.Ixz * L0 / det],
                               rtol=1e-9)
    np.testing.assert_allclose(b[C.IU:C.IU + 3] - a[C.IU:C.IU + 3], [X / P.mass, 0.0, 0.0],
                               rtol=1e-9, atol=1e-9 * abs(X / P.mass))


def test_longitudinal_cyclic_pitch_moment():
    """theta_1c cos psi: more lift over the tail (psi = 0) pitches the nose down:
    C_M = -2 (1/2 rho c a Omega^2 R^4) d int r^3 dr / (rho A (Omega R)^2 R), C_L = 0."""
    d = math.radians(0.5)
    k = 0.5 * HELI.atmosphere.density * MR.chord * MR.lift_slope * MR.tip_speed ** 2 * MR.radius
    norm = HELI.atmosphere.density * MR.disc_area * MR.tip_speed ** 2 * MR.radius
    _, a = _kernel()
    _, b = _kernel(controls=(math.radians(8.0), d, 0.0, 0.12))
    assert b[C.A_CM] - a[C.A_CM] == pytest.approx(
        -2 * k * MR.radius * d * _quad(lambda r: r ** 3) / norm, rel=1e-9)
    assert abs(b[C.A_CL]) < 1e-12


def test_aerodynamic_flap_damping():
    """A blade flapping up at beta' (hover, unflapped, still body) sees U_P grow by
    (r - e) R beta': its hinge moment falls by 1/2 rho c a Omega R^4 beta'
    int_rc^1 (r - e)^2 r dr (the Lock-number damping), on that blade only."""
    bd = 0.3
    x = np.zeros(C.N_STATES)
    x[C.ILAMBDA] = LAM
    x[C.IAZIMUTH] = 0.3
    u = np.array([math.radians(8.0), 0.0, 0.0, 0.12])
    xdot0, aux, wk = work_arrays()
    derivatives(x, u, P.record[0], True, xdot0, aux, wk)
    x[C.IBETA_DOT + 1] = bd
    xdot1, aux, wk = work_arrays()
    derivatives(x, u, P.record[0], True, xdot1, aux, wk)
    rho = HELI.atmosphere.density
    dM = -0.5 * rho * MR.chord * MR.lift_slope * MR.angular_speed * MR.radius ** 4 * bd \
        * _quad(lambda r: (r - MR.hinge_offset) ** 2 * r)
    dbdd = xdot1[C.IBETA_DOT:C.IBETA_DOT + 4] - xdot0[C.IBETA_DOT:C.IBETA_DOT + 4]
    # the flap rate's Coriolis term with a still body is zero: aerodynamics only
    np.testing.assert_allclose(dbdd, [0.0, dM / P.I_beta, 0.0, 0.0], rtol=1e-9,
                               atol=1e-9 * abs(dM / P.I_beta))
