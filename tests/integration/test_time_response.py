"""Non-linear response: trim hold, linear against non-linear, step-size convergence."""

import math

import numpy as np
import pytest

from heli_fmu.simulate import Step

BODY = ["u", "v", "w", "p", "q", "r", "theta", "phi"]


@pytest.mark.parametrize("inflow,mu,turn_deg_s", [
    ("drees", 0.0, 0.0), ("dynamic", 0.0, 0.0), ("updated_drees", 0.1, 0.0),
    ("uniform", 0.05, 0.0), ("dynamic", 0.3, 0.0), ("dynamic", 0.2, 23.4),
    ("updated_drees", 0.2, -23.4)])
def test_trim_is_held_for_two_seconds(get_model, get_trim, inflow, mu, turn_deg_s):
    op = get_trim(inflow, mu, math.radians(turn_deg_s))
    run = get_model(inflow).simulate(op, 2.0, azimuth_step_deg=0.5, integrator="rk4")
    for name in ["u", "v", "w"]:
        assert np.max(np.abs(run[name] - run[name][0])) < 0.05, name
    for name in ["theta", "phi"]:
        assert np.degrees(np.max(np.abs(run[name] - run[name][0]))) < 0.1, name


@pytest.mark.parametrize("inflow", ["drees", "dynamic"])
def test_linear_and_nonlinear_heave_response_agree(get_model, get_trim, inflow):
    """0.1 deg collective step in hover: vertical velocity within 15 % over 2 s."""
    model, op = get_model(inflow), get_trim(inflow)
    size = math.radians(0.1)
    run = model.simulate(op, 2.0, 0.5, "rk4", [Step("theta_0", size, 0.0)],
                         output_interval=0.01)
    w_nl = run["w"] - run["w"][0]
    w_lin = model.linearize(op, 0.1).step_response("theta_0", size, run.time)[:, 2]
    assert np.max(np.abs(w_lin - w_nl)) <= 0.15 * np.max(np.abs(w_nl))
    assert w_nl[-1] < 0     # more collective: climbs (w negative, z down)


def test_rk4_converges_at_5_deg_azimuth(get_model, get_trim):
    """Hover 1 deg collective step, dynamic inflow: RK4 at 5 deg and at 0.5 deg agree within
    1 % of each body state's peak excursion over 5 s."""
    model, op = get_model("dynamic"), get_trim("dynamic")
    step = [Step("theta_0", math.radians(1.0), 0.5)]
    coarse = model.simulate(op, 5.0, 5.0, "rk4", step, output_interval=0.01)
    fine = model.simulate(op, 5.0, 0.5, "rk4", step, output_interval=0.01)
    for name in BODY:
        excursion = np.max(np.abs(fine[name] - fine[name][0]))
        assert np.max(np.abs(coarse[name] - fine[name])) <= 0.01 * excursion, name


def test_euler_is_first_order(get_model, get_trim):
    """Explicit Euler error shrinks about tenfold for a tenfold smaller step (vs RK4 ref)."""
    model, op = get_model("drees"), get_trim("drees")
    step = [Step("theta_0", math.radians(1.0), 0.0)]
    ref = model.simulate(op, 0.5, 0.5, "rk4", step, output_interval=0.05)["w"]
    def euler_w(step_deg):
        return model.simulate(op, 0.5, step_deg, "euler", step, output_interval=0.05)["w"]

    e1 = np.max(np.abs(euler_w(1.0) - ref))
    e2 = np.max(np.abs(euler_w(0.1) - ref))
    assert 5 < e1 / e2 < 20
