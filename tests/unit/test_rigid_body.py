"""Eq. (6)-(8) against hand-derived cases. pytest.approx's default (rel 1e-6) and exact
equality are round-off bounds here: each value is a few products of O(1-1e4) numbers."""

import math

import numpy as np
import pytest

from heli_fmu.physics.rigid_body import (attitude_rates, earth_velocity, gyroscopic_terms, solve3,
                                 translational_rates)


def test_gravity_only_level_attitude():
    assert translational_rates(0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1000.0, 9.81) == (0, 0, 9.81)


def test_gravity_components_pitched_and_rolled():
    th, ph = math.radians(10), math.radians(-20)
    du, dv, dw = translational_rates(0, 0, 0, 0, 0, 0, th, ph, 0, 0, 0, 1.0, 9.81)
    assert du == pytest.approx(-9.81 * math.sin(th))
    assert dv == pytest.approx(9.81 * math.cos(th) * math.sin(ph))
    assert dw == pytest.approx(9.81 * math.cos(th) * math.cos(ph))


def test_coriolis_terms_of_eq_6():
    # u' = -(w q - v r), v' = -(u r - w p), w' = -(v p - u q)
    # numbers for which no bracket vanishes (3 * 0.2 - 2 * 0.3 would)
    du, dv, dw = translational_rates(10, 2, 3, 0.1, 0.2, 0.5, 0, 0, 0, 0, 0, 1.0, 0.0)
    assert (du, dv, dw) == pytest.approx((-(3 * .2 - 2 * .5), -(10 * .5 - 3 * .1),
                                          -(2 * .1 - 10 * .2)), rel=1e-14)
    assert min(abs(du), abs(dv), abs(dw)) > 0.3


def test_moment_equations_7_with_product_of_inertia():
    """Solving J omega' = G + M reproduces eq. (7a)-(7c) as printed."""
    Ixx, Iyy, Izz, Ixz = 5000., 20000., 16700., 3700.
    p, q, r = 0.1, -0.2, 0.3
    L, M, N = 100., 200., -300.
    G = gyroscopic_terms(p, q, r, Ixx, Iyy, Izz, Ixz)
    pd, qd, rd = solve3(Ixx, 0, -Ixz, 0, Iyy, 0, -Ixz, 0, Izz, G[0] + L, G[1] + M, G[2] + N)
    assert Ixx * pd == pytest.approx((Iyy - Izz) * r * q + Ixz * (rd + p * q) + L)
    assert Iyy * qd == pytest.approx((Izz - Ixx) * r * p + Ixz * (r * r - p * p) + M)
    assert Izz * rd == pytest.approx((Ixx - Iyy) * p * q + Ixz * (pd - r * q) + N)


def test_kinematics_8_and_heading():
    th, ph = 0.1, 0.2
    dth, dph, dps = attitude_rates(0.01, 0.02, 0.03, th, ph)
    assert dth == pytest.approx(0.02 * math.cos(ph) - 0.03 * math.sin(ph))
    assert dph == pytest.approx(0.01 + 0.02 * math.sin(ph) * math.tan(th)
                                + 0.03 * math.cos(ph) * math.tan(th))
    assert dps == pytest.approx((0.02 * math.sin(ph) + 0.03 * math.cos(ph)) / math.cos(th))


def test_earth_velocity_is_a_rotation():
    v = np.array(earth_velocity(10., 2., -1., 0.2, -0.3, 1.1))
    assert np.linalg.norm(v) == pytest.approx(math.sqrt(105.))
    assert earth_velocity(10., 0, 0, 0, 0, math.pi / 2) == pytest.approx((0, 10., 0), abs=1e-12)


def test_solve3_on_a_full_matrix():
    """Cramer's rule against LAPACK on matrices with no zero entry (the inertia matrix has
    zeros that would hide terms): round-off of a condition number ~10 system."""
    rng = np.random.default_rng(3)
    for _ in range(5):
        A = rng.normal(size=(3, 3)) + 3 * np.eye(3)
        b = rng.normal(size=3)
        x = solve3(*A.ravel(), *b)
        np.testing.assert_allclose(x, np.linalg.solve(A, b), rtol=1e-12, atol=1e-13)
