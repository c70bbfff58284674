"""The main rotor's wake on the tailplane and the fuselage: the geometric rule of
airframe.wake_fraction and the surfaces' loads with the wake's velocity, by closed form.
Tolerances are round-off (rel 1e-9) unless a comment says otherwise."""

import math

import numpy as np
import pytest

from heli_fmu.physics.airframe import (WAKE_BAND, airframe_loads, fuselage_loads,
                                       stabilisers_in_wake, wake_fraction, wake_velocity)
from heli_fmu.data.config import load_helicopter
from heli_fmu.physics.kernel_params import kernel_params, with_values

P = kernel_params(load_helicopter(), "dynamic")
ROUND_OFF = 1e-9


def _rec(p):
    return p.record[0]


def test_wake_fraction_follows_the_skewed_wake_boundaries():
    rec = _rec(P)
    x, z = P.hub_x - 0.5 * P.R, P.hub_z + 2.0   # under the disc, 2 m below the hub
    chi_front = math.atan2(P.R - (x - P.hub_x), 2.0)
    assert wake_fraction(rec, x, z, 0.0) == 1.0                      # hover: inside
    assert wake_fraction(rec, x, z, chi_front - WAKE_BAND) == pytest.approx(1.0)
    assert wake_fraction(rec, x, z, chi_front) == pytest.approx(0.5, rel=ROUND_OFF)
    assert wake_fraction(rec, x, z, chi_front + WAKE_BAND) == pytest.approx(0.0, abs=1e-15)
    assert wake_fraction(rec, x, P.hub_z - 0.1, 0.0) == 0.0          # above the disc
    # a point 1.5 R behind the hub is reached only once the wake is skewed past the
    # rear edge's line
    x_far = P.hub_x - 1.5 * P.R
    chi_rear = math.atan2(-P.R - (x_far - P.hub_x), 2.0)
    assert wake_fraction(rec, x_far, z, chi_rear - WAKE_BAND) == pytest.approx(0.0, abs=1e-15)
    assert wake_fraction(rec, x_far, z, chi_rear) == pytest.approx(0.5, rel=ROUND_OFF)


def test_no_wake_factor_leaves_the_airframe_as_in_still_air():
    rec = _rec(P)
    v, w = (30.0, 1.0, 2.0), (0.01, 0.02, -0.03)
    F, M = airframe_loads(rec, v, w, 0.05, 0.1, 0.0)
    F_s, M_s = stabilisers_in_wake(rec, v, w, (0.0, 0.0, 0.0))
    F_f, _ = fuselage_loads(rec, v)
    assert F == tuple(a + b for a, b in zip(F_f, F_s))
    assert M == tuple(0.0 + b for b in M_s)


def test_tailplane_in_the_wake_sees_k_v_i0_down_the_shaft():
    """The paper's tailplane sits 0.8 m behind the disc's edge, 1.1 m below the hub: in
    the wake for skew angles between 36 and 86 deg; at chi = atan(0.1 / 0.06) = 59 deg
    fraction 1, the local velocity v_b - k v_i0 e_shaft, e_shaft = (-sin tilt, 0, cos
    tilt)."""
    k = 1.3
    p = with_values(P, wake_ht=k)
    lam0, mu, mu_z = 0.06, 0.1, 0.0
    assert wake_fraction(_rec(p), p.ht_x, p.ht_z, 0.0) == 0.0     # hover: behind the wake
    assert wake_fraction(_rec(p), p.ht_x, p.ht_z, math.atan2(mu, mu_z + lam0)) == 1.0
    u, w = 8.0, 0.5
    F, M = airframe_loads(_rec(p), (u, 0.0, w), (0.0, 0.0, 0.0), lam0, mu, mu_z)
    F0, M0 = airframe_loads(_rec(P), (u, 0.0, w), (0.0, 0.0, 0.0), lam0, mu, mu_z)
    v_i = k * lam0 * p.Omega * p.R
    u_l, w_l = u + p.tilt_s * v_i, w - p.tilt_c * v_i
    N = -0.5 * p.rho * p.ht_S * p.ht_a * u_l * w_l
    N0 = -0.5 * p.rho * p.ht_S * p.ht_a * u * w
    assert F[2] - F0[2] == pytest.approx(N - N0, rel=ROUND_OFF)
    assert M[1] - M0[1] == pytest.approx(-p.ht_x * (N - N0), rel=ROUND_OFF)
    assert N - N0 > 0.0                     # the downwash pushes the tailplane down


def test_the_wake_leaves_the_tailplane_at_high_speed():
    """Bo105 at 100 kt: mu ~ 0.23, the wake nearly flat (chi near 85 deg) passes above
    the tailplane, 4.6 m behind and 1.5 m below the hub: no wake there."""
    p = kernel_params(load_helicopter("bo105"), "dynamic")
    chi = math.atan2(0.23, -0.02 + 0.012)
    assert wake_fraction(_rec(p), p.ht_x, p.ht_z, chi) == 0.0
    np.testing.assert_array_equal(
        wake_velocity(_rec(p), p.wake_ht, p.ht_x, p.ht_z, 0.012, 0.23, -0.02), 0.0)
    # in hover it is fully in the wake
    assert wake_fraction(_rec(p), p.ht_x, p.ht_z, 0.0) == 1.0


def test_fuselage_in_the_wake_sees_the_downwash():
    """Hover in the wake with the flat plate: drag along the local air velocity,
    1/2 rho f V_l^2 with V_l = k v_i0 down the shaft (the body at rest)."""
    k = 1.0
    p = with_values(P, wake_fus=k)
    lam0 = 0.06
    F, _ = airframe_loads(_rec(p), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), lam0, 0.0, 0.0)
    F_s, _ = stabilisers_in_wake(_rec(p), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    v_i = k * lam0 * p.Omega * p.R
    D = 0.5 * p.rho * p.fus_f * v_i * v_i
    np.testing.assert_allclose(np.subtract(F, F_s), [-D * p.tilt_s, 0.0, D * p.tilt_c],
                               rtol=ROUND_OFF, atol=ROUND_OFF * D)
