"""Time responses against closed forms and conservation laws, outside the model."""

import math

import numpy as np
import pytest

from heli_fmu.physics import conventions as C
from heli_fmu.data.config import load_helicopter
from heli_fmu.physics.dynamics import derivatives, work_arrays
from heli_fmu.solvers.integrators import advance_from
from heli_fmu.physics.kernel_params import kernel_params, with_values
from heli_fmu.solvers.simulate import Step


def _blade_step_loads(step_rad):
    """Per blade, the change in thrust and in aerodynamic flap moment about the hinge the
    instant collective is raised, hover (U_T = Omega r R, inflow unchanged):
    dT = 1/2 rho c a Omega^2 R^3 dtheta int_rc^1 r^2 dr,
    dM = 1/2 rho c a Omega^2 R^4 dtheta int_rc^1 (r - e) r^2 dr."""
    h = load_helicopter()
    mr = h.main_rotor
    rc, e = mr.root_cutout, mr.hinge_offset
    k = 0.5 * h.atmosphere.density * mr.chord * mr.lift_slope * mr.angular_speed ** 2
    dT = k * mr.radius ** 3 * step_rad * (1 - rc ** 3) / 3
    dM = k * mr.radius ** 4 * step_rad * ((1 - rc ** 4) / 4 - e * (1 - rc ** 3) / 3)
    return dT, dM


@pytest.mark.parametrize("inflow", ["drees", "dynamic"])
def test_initial_heave_acceleration_after_a_collective_step(get_model, get_trim, inflow):
    """At the instant of the step the blades have not flapped and the inflow (a state, or
    held at trim) has not changed. Each blade's lift rises by dT and it starts to flap up
    at dM / I_beta; the hinge passes on dT less the blade's inertial reaction
    S_beta dM / I_beta, so w' = -N_b (dT - S_beta dM / I_beta) / m. For this blade the
    reaction is larger than dT (the famous initial downward hub load of a flapping blade):
    the helicopter first sinks. Coning (cos^2 beta_0, 0.2 %) and the trim's cyclic flap
    change both terms a little and their difference is 1/11 of either: measured 0.23 %,
    bound 1 %."""
    model, op = get_model(inflow), get_trim(inflow)
    p = model.params
    step = math.radians(0.5)
    dT, dM = _blade_step_loads(step)
    expected = -4 * (dT - p.S_beta * dM / p.I_beta) / p.mass
    assert expected > 0
    x = op.x0.copy()
    a, b = work_arrays(), work_arrays()
    derivatives(x, op.controls, p.record[0], False, *a)
    derivatives(x, op.controls + [step, 0, 0, 0], p.record[0], False, *b)
    dw0 = b[0][C.IW] - a[0][C.IW]
    assert dw0 == pytest.approx(expected, rel=0.01)
    # and the blades' mean flap acceleration is dM / I_beta: the body's angular
    # acceleration (the torque rises with collective and, through Ixz, rolls the body)
    # moves opposite blades by +-5 % and cancels in the mean (measured 0.13 %; bound 1 %)
    dbdd = b[0][C.IBETA_DOT:C.IBETA_DOT + 4] - a[0][C.IBETA_DOT:C.IBETA_DOT + 4]
    assert np.mean(dbdd) == pytest.approx(dM / p.I_beta, rel=0.01)
    # the time response shows the same initial acceleration over its first step
    run = model.simulate(op, 0.002, 0.5, "rk4", [Step("theta_0", step, 0.0)])
    h = run.time[1] - run.time[0]
    initial = (run["w"][1] - run["w"][0]) / h
    # over one 0.5 deg step (0.27 ms) the blades start to move: measured 0.35 %, bound 2 %
    assert initial == pytest.approx(dw0 + (a[0][C.IW]), rel=0.02, abs=0.02)


def _bare_body_params(gravity):
    """The kernel with nothing but the rigid body: no air, massless blades, no spring."""
    p = kernel_params(load_helicopter(), C.UNIFORM)
    return with_values(p, rho=0.0, m_b=0.0, S_beta=0.0, I_beta=1e-9, K_beta=0.0, g=gravity)


def test_free_rigid_body_conserves_energy_and_angular_momentum():
    """Torque-free tumbling of a body with Ixz (Euler's equations): the rotational energy
    1/2 w.Jw and the magnitude |Jw| of the angular momentum are invariants, and so, under
    gravity alone, is 1/2 |V|^2 - g z_e (z down). Integrated with RK4 at 1 ms for 3 s the
    drift is the integrator's (measured 9e-12 relative); bound 1e-9."""
    p = _bare_body_params(9.81)
    x = np.zeros(C.N_STATES)
    x[C.IU:C.IU + 3] = [20.0, 3.0, -2.0]
    x[C.IP:C.IP + 3] = [0.8, 0.3, -0.5]
    x[C.ITHETA], x[C.IPHI] = 0.1, -0.2
    J = np.array([[p.Ixx, 0, -p.Ixz], [0, p.Iyy, 0], [-p.Ixz, 0, p.Izz]])

    def invariants(x):
        w = x[C.IP:C.IP + 3]
        return np.array([0.5 * w @ J @ w, np.linalg.norm(J @ w),
                         0.5 * np.sum(x[C.IU:C.IU + 3] ** 2) - p.g * x[C.IZE]])

    start = invariants(x)
    for _ in range(30):
        assert advance_from(x, np.zeros(4), p.record, 1e-3, 0.1, C.RK4,
                            np.empty(C.N_STATES), np.empty(C.N_AUX), False) == 0
    end = invariants(x)
    np.testing.assert_allclose(end, start, rtol=1e-9)
    # it did move: the angular velocity turned in the body (Ixx != Izz) and it fell
    assert x[C.IZE] > 10.0
    assert np.linalg.norm(x[C.IP:C.IP + 3] - [0.8, 0.3, -0.5]) > 0.1
