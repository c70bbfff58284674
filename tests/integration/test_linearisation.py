"""Columns of the linearisation's B matrix against closed forms (hover, Drees inflow held
at trim, as section 3.3 prescribes for the linear model)."""

import math

import numpy as np
import pytest

from heli_fmu.data.config import load_helicopter
from heli_fmu.solvers.linearize import BASELINE_CONTROL
from tests.unit.test_airframe import _tail_rotor_bemt   # the quadrature BEMT, one copy

SCALE = 0.1


@pytest.fixture(scope="module")
def hover_lin(get_model, get_trim):
    return get_model("drees").linearize(get_trim("drees"), SCALE)


def test_tail_rotor_pitch_column(hover_lin, get_trim):
    """theta_tr acts only through the tail rotor: the side force dT / m, and the rolling
    and yawing moments (-z dT, x dT) through the inertia with Ixz; dT by the quadrature
    blade-element-momentum thrust over the same forward difference (0.01 rad). The main
    rotor does not respond (body held in the inner loop). Tolerance 1e-6: the inner
    loops' convergence (1e-9 of the rates) over a 0.01 rad difference."""
    h = load_helicopter()
    tr, b = h.tail_rotor, h.body
    d = BASELINE_CONTROL[3] * SCALE
    th0 = get_trim("drees").controls[3]
    norm = h.atmosphere.density * math.pi * tr.radius ** 2 * (tr.angular_speed * tr.radius) ** 2
    dT = (_tail_rotor_bemt(th0 + d, 0.0, 0.0) - _tail_rotor_bemt(th0, 0.0, 0.0)) * norm / d
    L, N = -tr.hub_z * dT, tr.hub_x * dT
    det = b.Ixx * b.Izz - b.Ixz ** 2
    col = hover_lin.B[:, 3]
    expected = [0.0, dT / b.mass, 0.0, (b.Izz * L + b.Ixz * N) / det, 0.0,
                (b.Ixz * L + b.Ixx * N) / det, 0.0, 0.0]
    np.testing.assert_allclose(col, expected, rtol=1e-6, atol=1e-6 * abs(dT / b.mass))


def test_collective_column_heave(hover_lin):
    """Quasi-static collective in hover with the inflow held: each blade's lift grows by
    (1/2 rho c a Omega^2 R^3) int_rc^1 r^2 dr per radian, the blades cone up and stay
    there, so Z_theta0 = -N_b dT / m. Coning tilts each blade's lift by beta_0
    (cos^2 beta_0 = 0.27 %) and changes over the 0.01 rad difference; measured 0.65 %,
    bound 1.5 %."""
    h = load_helicopter()
    mr = h.main_rotor
    k = 0.5 * h.atmosphere.density * mr.chord * mr.lift_slope * mr.angular_speed ** 2
    dT = k * mr.radius ** 3 * (1 - mr.root_cutout ** 3) / 3
    assert hover_lin.B[2, 0] == pytest.approx(-4 * dT / h.body.mass, rel=0.015)
