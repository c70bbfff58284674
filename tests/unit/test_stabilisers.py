"""Stabiliser set angles: the incidence adds to the local angle of attack.

At a fixed state the change of the tailplane's force and moment is worked out by hand
(round-off, rel 1e-9). Through the trim, the change of the trim is predicted from the
8-state derivatives of the trim without the set angle (the quasi-static balance
J dy = -df with J the derivatives of the six force and moment equations with respect to
the four controls and the attitudes, level flight at the same speed), and the trimmed
model must move by that amount, in that direction.
"""

import math

import numpy as np
import pytest

from heli_fmu.physics import conventions as C
from heli_fmu.physics.airframe import stabiliser_loads
from heli_fmu.physics.kernel_params import with_values
from heli_fmu.solvers.linearize import body_derivatives
from heli_fmu.model import HelicopterModel
from heli_fmu.solvers.trim import FlightCondition, Trimmer, trim_body_state

ROUND_OFF = 1e-9
DELTA_I = math.radians(1.0)


def test_tailplane_incidence_moment_is_the_closed_form(get_model):
    p0 = get_model("dynamic").params
    p = with_values(p0, ht_incidence=DELTA_I)
    V = 40.0
    v_b, omega = (V, 0.0, 0.0), (0.0, 0.0, 0.0)
    F0, M0 = (np.array(a) for a in stabiliser_loads(p0, v_b, omega))
    F1, M1 = (np.array(a) for a in stabiliser_loads(p, v_b, omega))
    # u_s = V cos i, w_s = V sin i: normal force -1/2 rho S a V^2 sin i cos i along
    # (sin i, 0, cos i); its moment about the CG h_z F_x - h_x F_z
    N = -0.5 * p.rho * p.ht_S * p.ht_a * V * V * math.sin(DELTA_I) * math.cos(DELTA_I)
    F = np.array([N * math.sin(DELTA_I), 0.0, N * math.cos(DELTA_I)])
    dM = p.ht_z * F[0] - p.ht_x * F[2]
    np.testing.assert_allclose(F1 - F0, F, rtol=ROUND_OFF, atol=ROUND_OFF * abs(N))
    assert M1[1] - M0[1] == pytest.approx(dM, rel=ROUND_OFF)
    # the small-angle form 1/2 rho V^2 S a delta_i l (l = -x, nose down for a tail
    # behind the CG with the nose-up set angle): O(delta_i^2) and O(h_z delta_i / l) apart
    l = -p.ht_x
    small = -0.5 * p.rho * V * V * p.ht_S * p.ht_a * DELTA_I * l
    assert dM == pytest.approx(small, rel=2.0 * (DELTA_I + abs(p.ht_z) * DELTA_I / l))
    assert dM < 0.0


def test_fin_incidence_acts_as_a_sideslip_to_the_right(get_model):
    """Leading edge left by i at v = 0: the same normal force as a sideslip of i with no
    set angle, pointing to the left (-y) for i > 0."""
    p0 = get_model("dynamic").params
    p = with_values(p0, vf_incidence=DELTA_I)
    V = 40.0
    F_set, _ = stabiliser_loads(p, (V, 0.0, 0.0), (0.0, 0.0, 0.0))
    F_slip, _ = stabiliser_loads(p0, (V * math.cos(DELTA_I), V * math.sin(DELTA_I), 0.0),
                                 (0.0, 0.0, 0.0))
    # along the fin's normal (sin i, cos i, 0): the body y axis turned left by i
    N = F_slip[1]
    np.testing.assert_allclose(F_set, [N * math.sin(DELTA_I), N * math.cos(DELTA_I), 0.0],
                               rtol=ROUND_OFF)
    assert N < 0.0


def _trim_jacobian(params, op):
    """d(u', v', w', p', q', r') / d(theta_0, theta_1c, theta_1s, theta_tr, Theta, Phi)
    at op, level flight at op's speed: forward differences as linearize takes them, the
    attitudes through the trim's body state (trim_body_state)."""
    V = math.hypot(op.x0[C.IU], op.x0[C.IW])
    f0 = body_derivatives(params, op.x0, op.controls)[:6]
    J = np.empty((6, 6))
    for j in range(6):
        x, u = op.x0.copy(), op.controls.copy()
        d = 1e-3
        if j < 4:
            u[j] += d
        else:
            theta, phi = op.theta + d * (j == 4), op.phi + d * (j == 5)
            x[:C.N_BODY] = trim_body_state(V, 0.0, theta, phi)
        J[:, j] = (body_derivatives(params, x, u)[:6] - f0) / d
    return J


def test_tailplane_incidence_moves_the_trim_as_the_derivatives_predict():
    model = HelicopterModel(inflow="dynamic")
    condition = FlightCondition(mu=0.15)
    op0 = model.trim(condition)
    p1 = with_values(model.params, ht_incidence=DELTA_I)
    df = (body_derivatives(p1, op0.x0, op0.controls)
          - body_derivatives(model.params, op0.x0, op0.controls))[:6]
    # through the kernel at the trim state: the closed-form change of the tailplane's
    # pitching moment over I_yy (q' of the mean revolution; round-off)
    p, (u, w) = model.params, op0.x0[[C.IU, C.IW]]
    ci, si = math.cos(DELTA_I), math.sin(DELTA_I)
    N1 = -0.5 * p.rho * p.ht_S * p.ht_a * (u * ci - w * si) * (w * ci + u * si)
    N0 = -0.5 * p.rho * p.ht_S * p.ht_a * u * w
    dM = p.ht_z * N1 * si - p.ht_x * (N1 * ci - N0)
    assert df[C.IQ] * p.Iyy == pytest.approx(dM, rel=1e-9)
    dy = np.linalg.solve(_trim_jacobian(model.params, op0), -df)
    moved = type("M", (), {"params": p1, "inflow": model.inflow})()
    op1 = Trimmer(moved).solve(condition, op0)
    actual = np.array([*(op1.controls - op0.controls), op1.theta - op0.theta,
                       op1.phi - op0.phi])
    # the set angle's nose-down moment is balanced by aft cyclic (theta_1s up); with the
    # disc tilted back on the shaft for the same propulsive force, the fuselage pitches
    # nose down
    assert actual[4] < 0.0 and dy[4] < 0.0
    assert actual[2] > 0.0 and dy[2] > 0.0
    # the linear prediction: forward differences over 1e-3 rad against curvatures on a
    # scale of 0.1 rad (about 1 %), the second-order terms of a 7e-4 rad change (< 0.1 %)
    # and the trim tolerance; measured within 1 % (theta_0 0.9 %, Theta 0.3 %); 3 %
    np.testing.assert_allclose(actual, dy, rtol=0.03)
