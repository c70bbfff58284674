"""A tilted shaft (main_rotor.shaft_tilt, forward positive) in the kernel: the hub axes are
the only place it enters. The default configuration has zero tilt, so these tests set it."""

import math

import numpy as np
import pytest

from heli_fmu.physics import conventions as C
from heli_fmu.data.config import load_helicopter
from heli_fmu.physics.dynamics import derivatives, work_arrays
from heli_fmu.physics.kernel_params import kernel_params

TILT = math.radians(3.0)


def test_hub_velocity_is_the_body_velocity_in_tilted_axes():
    """Forward tilt tau: the shaft (hub z, down) is (-sin tau, 0, cos tau) in body axes,
    hub x is (cos tau, 0, sin tau). Flying forward, air goes down through a forward-tilted
    disc: mu_z = (u sin tau - w cos tau) / (Omega R) > 0 for small w."""
    h = load_helicopter().replace({"main_rotor.shaft_tilt": TILT})
    p = kernel_params(h, C.UNIFORM)
    x = np.zeros(C.N_STATES)
    x[C.IU:C.IU + 3] = [50.0, 3.0, 2.0]
    x[C.IQ] = 0.1
    xdot, aux, wk = work_arrays()
    derivatives(x, np.array([0.13, 0, 0, 0.14]), p.record[0], True, xdot, aux, wk)
    mr = h.main_rotor
    hub = np.array([mr.hub_x, mr.hub_y, mr.hub_z])
    v = x[C.IU:C.IU + 3] + np.cross(x[C.IP:C.IP + 3], hub)
    x_h = np.array([math.cos(TILT), 0, math.sin(TILT)])
    y_h = np.array([0.0, 1.0, 0.0])
    z_h = np.array([-math.sin(TILT), 0, math.cos(TILT)])
    tip = mr.angular_speed * mr.radius
    assert aux[C.A_MU] == pytest.approx(math.hypot(v @ x_h, v @ y_h) / tip, rel=1e-12)
    assert aux[C.A_MUZ] == pytest.approx(-(v @ z_h) / tip, rel=1e-12)
    assert aux[C.A_MUZ] > 0


def test_tilted_rotor_sees_the_body_motion_in_hub_axes():
    """A rotor on a shaft tilted by tau, body velocity v and rates omega, hub at h, is the
    same rotor as one on an untilted shaft with v, omega and h turned into hub axes
    (R^T v, R^T omega, R^T h): same thrust, hub moments, advance ratio, inflow and flap
    accelerations, to round-off. R has the hub axes as columns (body components)."""
    c, s = math.cos(TILT), math.sin(TILT)
    R = np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]])
    h = load_helicopter().replace({"main_rotor.shaft_tilt": TILT})
    mr = h.main_rotor
    hub = np.array([mr.hub_x, mr.hub_y, mr.hub_z])
    hub_h = R.T @ hub
    flat = load_helicopter().replace({"main_rotor.hub_x": hub_h[0], "main_rotor.hub_y": hub_h[1],
                                      "main_rotor.hub_z": hub_h[2]})
    v, w = np.array([30.0, 2.0, 1.0]), np.array([0.2, -0.3, 0.1])
    x = np.zeros(C.N_STATES)
    x[C.IBETA:C.IBETA + 8] = [0.04, 0.05, 0.03, 0.045, 0.5, -0.3, 0.2, 0.1]
    x[C.ILAMBDA:C.ILAMBDA + 3] = [0.04, 0.01, -0.005]
    x[C.IAZIMUTH] = 0.7
    u = np.radians([8.0, 1.0, -2.0, 8.0])
    out = []
    for heli, vv, ww in ((h, v, w), (flat, R.T @ v, R.T @ w)):
        xi = x.copy()
        xi[C.IU:C.IU + 3] = vv
        xi[C.IP:C.IP + 3] = ww
        xdot, aux, wk = work_arrays()
        derivatives(xi, u, kernel_params(heli, C.DYNAMIC).record[0], True, xdot, aux, wk)
        out.append((xdot.copy(), aux.copy()))
    (xa, aa), (xb, ab) = out
    for i in (C.A_CT, C.A_CL, C.A_CM, C.A_MU, C.A_MUZ, C.A_QMR):
        assert aa[i] == pytest.approx(ab[i], rel=1e-11, abs=1e-14), C.AUX_NAMES[i]
    np.testing.assert_allclose(xa[C.IBETA_DOT:C.IBETA_DOT + 4], xb[C.IBETA_DOT:C.IBETA_DOT + 4],
                               rtol=1e-11)
    np.testing.assert_allclose(xa[C.ILAMBDA:C.ILAMBDA + 3], xb[C.ILAMBDA:C.ILAMBDA + 3],
                               rtol=1e-10, atol=1e-13)
