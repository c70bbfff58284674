"""The flap equation with body rates and angular accelerations against a symbolic derivation.

sympy differentiates the position of a blade element on a hub turning with the body
(angular velocity omega(t) = (p, q, r)(t)) and takes the moment of the element's inertial
force about the flap hinge; nothing of rotor/flapping.py is used. The blade is the
model's: a rigid beam hinged at e R, flap angle beta up, azimuth zero over the tail and
running counter-clockwise seen from above (physics notes), mass moments
m_b, S_beta, I_beta about the hinge, root spring K_beta. In vacuum (no air) each blade obeys

    -int (rho e_b) x a(rho) . n dm - K_beta beta = 0,

a the inertial acceleration of the element (hub centre at rest, as the model's blade
equation assumes). The kernel's blade accelerations and body angular accelerations, both
solved together in dynamics.derivatives, must satisfy it.
"""

import functools
import math

import numpy as np
import pytest
import sympy as sp

from heli_fmu.physics import conventions as C
from heli_fmu.data.config import load_helicopter
from heli_fmu.physics.dynamics import derivatives, work_arrays
from heli_fmu.physics.kernel_params import kernel_params, with_values


@functools.lru_cache(maxsize=None)
def _flap_residual():
    t, rho_, Om, eR, az0, K, S, I = sp.symbols("t rho Omega eR az0 K S I", real=True)
    beta = sp.Function("beta")(t)
    p, q, r = (sp.Function(n)(t) for n in "pqr")
    az = Om * t + az0
    e_r = sp.Matrix([-sp.cos(az), sp.sin(az), 0])
    e_up = sp.Matrix([0, 0, -1])
    e_b = sp.cos(beta) * e_r + sp.sin(beta) * e_up
    pos = eR * e_r + rho_ * e_b
    w = sp.Matrix([p, q, r])
    vel = pos.diff(t)
    acc = pos.diff(t, 2) + 2 * w.cross(vel) + w.diff(t).cross(pos) + w.cross(w.cross(pos))
    n = e_r.cross(e_up)
    moment = sp.expand((rho_ * e_b).cross(acc).dot(n))
    poly = sp.Poly(moment, rho_)
    assert poly.degree() == 2 and poly.coeff_monomial(1) == 0
    residual = -(poly.coeff_monomial(rho_) * S + poly.coeff_monomial(rho_ ** 2) * I) - K * beta
    # numbers for the time functions and their derivatives
    b0, b1, b2, P_, Q_, R_, Pd, Qd, Rd = sp.symbols("b0 b1 b2 P Q R Pd Qd Rd")
    subs = [(beta.diff(t, 2), b2), (beta.diff(t), b1), (p.diff(t), Pd), (q.diff(t), Qd),
            (r.diff(t), Rd), (beta, b0), (p, P_), (q, Q_), (r, R_)]
    residual = residual.subs(subs).subs(t, 0)
    return sp.lambdify((az0, b0, b1, b2, P_, Q_, R_, Pd, Qd, Rd, Om, eR, K, S, I), residual)


def test_symbolic_flap_equation_reduces_to_nu_beta():
    """Sanity of the derivation itself: still hub, small beta -> the notes' nu_beta."""
    p = kernel_params(load_helicopter(), C.UNIFORM)
    f = _flap_residual()
    b = 1e-7
    # residual = -(I beta'' + ...) => beta'' from the linear part
    b2 = -f(0.3, b, 0.0, 0.0, 0, 0, 0, 0, 0, 0, p.Omega, p.e_R, p.K_beta, p.S_beta,
            p.I_beta) / (f(0.3, 0, 0, 1.0, 0, 0, 0, 0, 0, 0, p.Omega, p.e_R, 0, 0, p.I_beta))
    nu = math.sqrt(-b2 / b) / p.Omega
    assert nu == pytest.approx(1.09, rel=1e-6)   # config's flap_frequency, tiny-beta limit


def _random_flapping(p, seed):
    """A state with random body rates, flap angles, flap rates and azimuth (the rest
    zero), and the kernel's derivatives there with the body free."""
    rng = np.random.default_rng(seed)
    x = np.zeros(C.N_STATES)
    x[C.IP:C.IP + 3] = rng.normal(scale=0.5, size=3)
    x[C.IBETA:C.IBETA + 4] = rng.normal(scale=0.08, size=4)
    x[C.IBETA_DOT:C.IBETA_DOT + 4] = rng.normal(scale=2.0, size=4)
    x[C.IAZIMUTH] = rng.uniform(0, 2 * math.pi)
    xdot, aux, wk = work_arrays()
    derivatives(x, np.zeros(4), p.record[0], False, xdot, aux, wk)
    return x, xdot


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_kernel_flap_equation_with_body_rates_and_accelerations(seed):
    """Random flap angles, flap rates and body rates, no air: each blade's beta'' from the
    kernel, with the kernel's own p', q', r' (non-zero: the blades push the body), zeroes
    the symbolic flap equation to round-off."""
    p = with_values(kernel_params(load_helicopter(), C.UNIFORM), rho=0.0)
    x, xdot = _random_flapping(p, seed)
    omega_dot = xdot[C.IP:C.IP + 3]
    assert np.max(np.abs(omega_dot)) > 0.1       # the coupling is exercised
    f = _flap_residual()
    scale = p.I_beta * p.Omega ** 2 * 0.1        # size of the terms (beta ~ 0.1)
    for k in range(4):
        az = x[C.IAZIMUTH] + k * math.pi / 2
        res = f(az, x[C.IBETA + k], x[C.IBETA_DOT + k], xdot[C.IBETA_DOT + k],
                *x[C.IP:C.IP + 3], *omega_dot, p.Omega, p.e_R, p.K_beta, p.S_beta,
                p.I_beta)
        # round-off: terms of size `scale`, a few dozen operations in double precision
        assert abs(res) < 1e-10 * scale, (k, res)
        # and the angular acceleration term matters at this size: leaving it out
        res0 = f(az, x[C.IBETA + k], x[C.IBETA_DOT + k], xdot[C.IBETA_DOT + k],
                 *x[C.IP:C.IP + 3], 0.0, 0.0, 0.0, p.Omega, p.e_R, p.K_beta, p.S_beta,
                 p.I_beta)
        assert abs(res0) > 1e-4 * scale


def test_frozen_kernel_flap_equation_has_no_angular_acceleration():
    """frozen=True (trim inner loop) holds the body: the flap equation with omega' = 0."""
    p = with_values(kernel_params(load_helicopter(), C.UNIFORM), rho=0.0)
    rng = np.random.default_rng(5)
    x = np.zeros(C.N_STATES)
    x[C.IP:C.IP + 3] = rng.normal(scale=0.5, size=3)
    x[C.IBETA:C.IBETA + 4] = rng.normal(scale=0.08, size=4)
    x[C.IBETA_DOT:C.IBETA_DOT + 4] = rng.normal(scale=2.0, size=4)
    xdot, aux, wk = work_arrays()
    derivatives(x, np.zeros(4), p.record[0], True, xdot, aux, wk)
    f = _flap_residual()
    scale = p.I_beta * p.Omega ** 2 * 0.1
    for k in range(4):
        res = f(x[C.IAZIMUTH] + k * math.pi / 2, x[C.IBETA + k], x[C.IBETA_DOT + k],
                xdot[C.IBETA_DOT + k], *x[C.IP:C.IP + 3], 0.0, 0.0, 0.0, p.Omega, p.e_R,
                p.K_beta, p.S_beta, p.I_beta)
        assert abs(res) < 1e-10 * scale, (k, res)


@functools.lru_cache(maxsize=None)
def _blade_hub_loads():
    """Force and moment about the CG that one blade's motion relative to the body puts on
    the body: -int (r_rel'' + 2 omega x r_rel') dm and the moment of that at h + r_rel
    (body-frame derivatives; the rigid-body share is in the helicopter's mass and
    inertia, eq. 6-7)."""
    t, rho_, Om, eR, az0, m, S, I, hx, hy, hz = sp.symbols(
        "t rho Omega eR az0 m S I hx hy hz", real=True)
    beta = sp.Function("beta")(t)
    az = Om * t + az0
    e_r = sp.Matrix([-sp.cos(az), sp.sin(az), 0])
    e_up = sp.Matrix([0, 0, -1])
    pos = eR * e_r + rho_ * (sp.cos(beta) * e_r + sp.sin(beta) * e_up)
    P_, Q_, R_ = sp.symbols("P Q R")
    w = sp.Matrix([P_, Q_, R_])
    acc = pos.diff(t, 2) + 2 * w.cross(pos.diff(t))
    h = sp.Matrix([hx, hy, hz])
    moment = (h + pos).cross(-acc)
    masses = {0: m, 1: S, 2: I}

    def integrate(expr):
        poly = sp.Poly(sp.expand(expr), rho_)
        return sum(c * masses[k[0]] for k, c in zip(poly.monoms(), poly.coeffs()))

    F = [integrate(-acc[i]) for i in range(3)]
    M = [integrate(moment[i]) for i in range(3)]
    b0, b1, b2 = sp.symbols("b0 b1 b2")
    subs = [(beta.diff(t, 2), b2), (beta.diff(t), b1), (beta, b0)]
    FM = [e.subs(subs).subs(t, 0) for e in F + M]
    return sp.lambdify((az0, b0, b1, b2, P_, Q_, R_, Om, eR, m, S, I, hx, hy, hz), FM)


@pytest.mark.parametrize("seed,tilt_deg", [(0, 0.0), (3, 0.0), (4, 5.0)])
def test_kernel_body_equations_carry_the_blade_loads(seed, tilt_deg):
    """No air, body at rest in translation and level: the kernel's u', v', w' and
    p', q', r' must satisfy eq. (6)-(7) with the four blades' relative-motion loads from
    the symbolic derivation, using the kernel's own beta''. With a tilted shaft the
    derivation is done in hub axes (omega and h turned by R^T) and its loads turned back."""
    tau = math.radians(tilt_deg)
    heli = load_helicopter().replace({"main_rotor.shaft_tilt": tau})
    R = np.array([[math.cos(tau), 0, -math.sin(tau)], [0, 1, 0],
                  [math.sin(tau), 0, math.cos(tau)]])
    p = with_values(kernel_params(heli, C.UNIFORM), rho=0.0)
    x, xdot = _random_flapping(p, seed)
    loads = _blade_hub_loads()
    F = np.zeros(3)
    M = np.zeros(3)
    w_h = R.T @ x[C.IP:C.IP + 3]
    h_h = R.T @ np.array([p.hub_x, p.hub_y, p.hub_z])
    for k in range(4):
        fm = loads(x[C.IAZIMUTH] + k * math.pi / 2, x[C.IBETA + k], x[C.IBETA_DOT + k],
                   xdot[C.IBETA_DOT + k], *w_h, p.Omega, p.e_R, p.m_b,
                   p.S_beta, p.I_beta, *h_h)
        F += R @ np.array(fm[:3], dtype=float)
        M += R @ np.array(fm[3:], dtype=float)
    # eq. (6) at rest and level: m (u', v', w' - g) = (X, Y, Z)
    acc = xdot[C.IU:C.IU + 3] - [0.0, 0.0, p.g]
    scale_F = p.m_b * p.R * p.Omega ** 2 * 0.1        # size of the blade loads
    np.testing.assert_allclose(p.mass * acc, F, rtol=0, atol=1e-10 * scale_F)
    # eq. (7): J omega' - G(omega) = (L, M, N), written out by hand
    pp, qq, rr = x[C.IP:C.IP + 3]
    pd, qd, rd = xdot[C.IP:C.IP + 3]
    lhs = np.array([p.Ixx * pd - p.Ixz * rd - (p.Iyy - p.Izz) * rr * qq - p.Ixz * pp * qq,
                    p.Iyy * qd - (p.Izz - p.Ixx) * rr * pp - p.Ixz * (rr * rr - pp * pp),
                    p.Izz * rd - p.Ixz * pd - (p.Ixx - p.Iyy) * pp * qq + p.Ixz * rr * qq])
    np.testing.assert_allclose(lhs, M, rtol=0, atol=1e-10 * scale_F * p.R)
    assert np.max(np.abs(M)) > 1e-3 * scale_F * p.R      # the loads are exercised
