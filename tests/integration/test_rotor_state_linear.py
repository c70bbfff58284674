"""The rotor-state linear model (body, multi-blade flap and inflow states): its shape, its
low-frequency modes against the 8-state quasi-static model, and its flap modes with the
body held against the closed form of the isolated hover rotor in multi-blade
coordinates."""

import math

import numpy as np
import pytest

from heli_fmu.physics import conventions as C
from heli_fmu.solvers.linearize import LinearModel
from heli_fmu.solvers.linearize_rotor import linearize_rotor_states, rotor_state_names

#: Low-frequency modes (|lambda| below 1.5 rad/s: phugoid, heave and yaw subsidences, the
#: slow lateral oscillation) of the two models agree within 0.04 rad/s. Measured: 0.023
#: rad/s at most (hover Drees, the heave/yaw subsidence -1.094 against -1.117), 0.014
#: with dynamic inflow. The faster 8-state roots (pitch and roll subsidence) are not
#: compared: with the rotor's states they couple with the regressing flap mode.
LOW_FREQUENCY = 1.5
EIG_TOLERANCE = 0.04


@pytest.fixture(scope="module", params=[("drees", 0.0), ("dynamic", 0.0), ("dynamic", 0.1)],
                ids=lambda c: f"{c[0]}-mu{c[1]}")
def case(request, get_model, get_trim):
    inflow, mu = request.param
    model, op = get_model(inflow), get_trim(inflow, mu)
    return inflow, model.linearize(op), linearize_rotor_states(model, op)


def test_states_controls_and_export(case):
    inflow, _, lin = case
    assert isinstance(lin, LinearModel)
    assert lin.states == rotor_state_names(inflow == "dynamic")
    assert lin.states[:C.N_BODY] == C.BODY_STATES
    assert len(lin.states) == (19 if inflow == "dynamic" else 16)
    assert lin.A.shape == (len(lin.states),) * 2 and lin.B.shape == (len(lin.states), 4)
    d = lin.as_dict()
    assert {"states", "controls", "A", "B", "eigenvalues"} <= set(d)
    assert d["controls"] == list(C.CONTROLS)
    ss = lin.to_statespace()
    assert list(ss.state_labels) == list(lin.states)
    assert list(ss.output_labels) == list(C.LINEAR_OUTPUTS)


def test_low_frequency_modes_match_the_quasi_static_model(case):
    _, lin8, lin = case
    ev = lin.eigenvalues()
    slow = [e for e in lin8.eigenvalues() if abs(e) < LOW_FREQUENCY]
    assert len(slow) >= 4
    worst = max(np.min(np.abs(ev - e)) for e in slow)
    print(f"worst low-frequency eigenvalue difference {worst:.4f} rad/s")
    assert worst < EIG_TOLERANCE
    # and the rotor-state model has the same number of slow roots
    assert np.count_nonzero(np.abs(ev) < LOW_FREQUENCY) == len(slow)


def test_isolated_rotor_flap_modes_in_hover(get_model, get_trim):
    """Body held, hover, Drees inflow held: each blade obeys
    beta'' + (gamma*/8) Omega beta' + nu_beta^2 Omega^2 beta = 0, with the effective Lock
    number gamma* = 4 gamma int (x - e)^2 x dx over the aerofoil span (x = r/R from the
    root cutout to the tip, e the hinge offset; gamma* = gamma for e = 0 and no cutout).
    Its roots s = Omega (-gamma*/16 +- i w), w = sqrt(nu^2 - (gamma*/16)^2), are those of
    the coning and differential modes; in multi-blade coordinates the cyclic modes are
    shifted by +-i Omega: regressing Omega (-gamma*/16 +- i (w - 1)), advancing
    Omega (-gamma*/16 +- i (w + 1)). Tolerance 0.5 % of Omega (0.16 rad/s): the closed
    form leaves out the aerodynamic flap stiffness, small in hover (measured within
    0.01 rad/s)."""
    model, op = get_model("drees"), get_trim("drees")
    mr, p = model.helicopter.main_rotor, model.params
    lin = linearize_rotor_states(model, op, body_held=True)
    flap = np.linalg.eigvals(lin.A[8:16, 8:16])
    e, x0 = mr.hinge_offset, mr.root_cutout

    def F(x):
        return x ** 4 / 4 - 2 * e * x ** 3 / 3 + e * e * x ** 2 / 2

    g16 = 4 * mr.lock_number(p.rho) * (F(1.0) - F(x0)) / 16
    w = math.sqrt(mr.flap_frequency ** 2 - g16 ** 2)
    expected = [p.Omega * complex(-g16, s * f) for f in (w, w, w - 1, w + 1) for s in (1, -1)]
    for s in expected:
        assert np.min(np.abs(flap - s)) < 0.005 * p.Omega, (s, np.sort_complex(flap))
    # the regressing mode is the slow one, near (nu - 1) Omega for light damping
    regressing = flap[np.argmin(np.abs(flap.imag))]
    assert abs(regressing.imag) < 0.1 * p.Omega


def test_bad_arguments_are_one_line_errors(get_model, get_trim):
    model, op = get_model("drees"), get_trim("drees")
    with pytest.raises(ValueError, match="azimuth samples must divide 72"):
        linearize_rotor_states(model, op, azimuth_samples=7)
    with pytest.raises(ValueError, match="perturbation scale"):
        linearize_rotor_states(model, op, perturbation_scale=0.0)
