"""Fuselage forces and moments from coefficient tables against incidence and sideslip,
by closed form at chosen angles, and the sign of the pitch stiffness they give.

Coefficients (docs/parameters.md): forces / (1/2 rho V^2 S_ref) in wind axes (drag along
-V, lift perpendicular to V upward in the x-z plane), moments / (1/2 rho V^2 S_ref l_ref)
about the CG in body axes. Tolerances are round-off (rel 1e-9) unless a comment says
otherwise.
"""

import math

import numpy as np
import pytest

from heli_fmu.physics import conventions as C
from heli_fmu.physics.airframe import fuselage_force, fuselage_loads, table_value
from heli_fmu.data.config import load_helicopter
from heli_fmu.physics.kernel_params import kernel_params, with_values
from heli_fmu.solvers.linearize import BASELINE_STATE, linearize

HELI = load_helicopter()
P = kernel_params(HELI, C.UNIFORM)
RHO = HELI.atmosphere.density
ROUND_OFF = 1e-9
S_REF, L_REF = 10.0, 12.0
GRID = np.radians([-20.0, 0.0, 20.0])


def tables(p=P, cd=(0.2, 0.1, 0.2), cl=(-0.3, 0.0, 0.3), cm=(-0.1, 0.0, 0.1),
           cy=(0.4, 0.0, -0.4), croll=(0.01, 0.0, -0.01), cn=(-0.05, 0.0, 0.05)):
    return with_values(p, fus_S_ref=S_REF, fus_l_ref=L_REF, fus_alpha=GRID,
                       fus_cd=np.array(cd), fus_cl=np.array(cl), fus_cm=np.array(cm),
                       fus_beta=GRID, fus_cy=np.array(cy), fus_croll=np.array(croll),
                       fus_cn=np.array(cn))


def _loads(p, v):
    F, M = fuselage_loads(p.record[0], tuple(v))
    return np.array(F), np.array(M)


def test_without_tables_the_fuselage_is_the_flat_plate_exactly():
    v = (40.0, -3.0, 5.0)
    F, M = _loads(P, v)
    assert tuple(F) == fuselage_force(P, v)
    assert tuple(M) == (0.0, 0.0, 0.0)


@pytest.mark.parametrize("alpha_deg", [-12.0, 7.0, 15.0])
def test_drag_along_minus_V_and_lift_perpendicular_up(alpha_deg):
    p = tables()
    V, a = 50.0, math.radians(alpha_deg)
    v = V * np.array([math.cos(a), 0.0, math.sin(a)])
    F, M = _loads(p, v)
    q = 0.5 * RHO * V ** 2
    # closed form: the tables are linear between 0 and +-20 deg
    c_d = 0.1 + 0.1 * abs(alpha_deg) / 20.0
    c_l = 0.3 * alpha_deg / 20.0
    c_m = 0.1 * alpha_deg / 20.0
    e_v = v / V
    e_l = np.array([math.sin(a), 0.0, -math.cos(a)])      # up at a = 0, normal to V
    assert F @ e_v == pytest.approx(-q * S_REF * c_d, rel=ROUND_OFF)
    assert F @ e_l == pytest.approx(q * S_REF * c_l, rel=ROUND_OFF)
    assert F[1] == pytest.approx(0.0, abs=ROUND_OFF * q * S_REF)
    np.testing.assert_allclose(M, [0.0, q * S_REF * L_REF * c_m, 0.0], rtol=ROUND_OFF,
                               atol=ROUND_OFF * q * S_REF * L_REF)
    if alpha_deg > 0:          # positive incidence: lift has a forward body component
        assert F[0] > -q * S_REF * c_d * math.cos(a)


def test_sideslip_side_force_and_moments():
    p = tables()
    V, b = 40.0, math.radians(10.0)
    v = V * np.array([math.cos(b), math.sin(b), 0.0])
    F, M = _loads(p, v)
    q = 0.5 * RHO * V ** 2
    c_y, c_d = -0.2, 0.1                          # C_Y(10 deg); C_D(alpha = 0)
    # side force along body y, drag along -V (its y part -C_D sin(beta))
    assert F[1] == pytest.approx(q * S_REF * (c_y - c_d * math.sin(b)), rel=ROUND_OFF)
    assert F @ (v / V) == pytest.approx(q * S_REF * (-c_d + c_y * math.sin(b)), rel=ROUND_OFF)
    np.testing.assert_allclose(M, q * S_REF * L_REF * np.array([-0.005, 0.0, 0.025]),
                               rtol=ROUND_OFF)


def test_tables_are_clamped_outside_their_grid():
    grid = np.radians([-20.0, 0.0, 20.0])
    values = np.array([1.0, 2.0, 5.0])
    assert table_value(grid, values, 3, math.radians(-60.0)) == 1.0
    assert table_value(grid, values, 3, math.radians(35.0)) == 5.0
    assert table_value(grid, values, 3, math.radians(10.0)) == pytest.approx(3.5, rel=1e-15)


@pytest.mark.parametrize("slope", [2.0, -2.0])
def test_pitch_moment_slope_gives_the_sign_of_Mw(get_model, get_trim, slope):
    """dC_m/dalpha > 0 adds a positive M_w (unstable), < 0 a negative one. Linearised at
    the same operating point with and without the table (the flat plate off too: the
    table has no drag), every other part is the same (the rotor's periodic solution does
    not depend on the airframe), so A[q, w] changes by the fuselage's forward difference
    over the linearisation's step, worked out here by hand from
    M = 1/2 rho (u^2 + w^2) S l C_m(atan2(w, u)) / I_yy (rel 1e-6: the two linearisations
    converge their inner loops separately)."""
    op = get_trim("uniform", 0.15)
    base = get_model("uniform")
    cm = tuple(slope * GRID)
    flat = tables(base.params, cd=(0.0,) * 3, cl=(0.0,) * 3, cm=cm, cy=(0.0,) * 3,
                  croll=(0.0,) * 3, cn=(0.0,) * 3)
    with_table = type("M", (), {"params": flat, "inflow": base.inflow})()
    without = type("M", (), {"params": with_values(base.params, fus_f=0.0),
                             "inflow": base.inflow})()
    dA = linearize(with_table, op).A - linearize(without, op).A
    u, w = op.x0[C.IU], op.x0[C.IW]
    d = BASELINE_STATE[C.IW] * 0.1

    def M(w_):
        return 0.5 * RHO * (u * u + w_ * w_) * S_REF * L_REF * slope * math.atan2(w_, u)

    expected = (M(w + d) - M(w)) / d / P.Iyy
    assert dA[C.IQ, C.IW] == pytest.approx(expected, rel=1e-6)
    assert math.copysign(1.0, expected) == math.copysign(1.0, slope)
    if slope > 0:          # the paper's helicopter is already slightly unstable in w
        assert linearize(with_table, op).A[C.IQ, C.IW] > 0.0
