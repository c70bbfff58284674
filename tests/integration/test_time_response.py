"""Non-linear response: trim hold, linear against non-linear, step-size convergence."""

import math

import numpy as np
import pytest

from heli_fmu.solvers.simulate import Step

BODY = ["u", "v", "w", "p", "q", "r", "theta", "phi"]


@pytest.mark.parametrize("inflow,mu,turn_deg_s", [
    ("drees", 0.0, 0.0), ("dynamic", 0.0, 0.0), ("updated_drees", 0.1, 0.0),
    ("uniform", 0.05, 0.0), ("dynamic", 0.3, 0.0), ("dynamic", 0.2, 23.4),
    ("updated_drees", 0.2, -23.4)])
def test_trim_is_held_for_two_seconds(get_model, get_trim, inflow, mu, turn_deg_s):
    op = get_trim(inflow, mu, math.radians(turn_deg_s))
    run = get_model(inflow).simulate(op, 2.0, azimuth_step_deg=0.5, integrator="rk4")
    # worst drift measured over these cases: 0.0063 m/s and 0.017 deg (dynamic inflow,
    # mu = 0.3, from the trim's residual 1e-6 growing on the unstable modes); bounds x3
    for name in ["u", "v", "w"]:
        assert np.max(np.abs(run[name] - run[name][0])) < 0.02, name
    for name in ["theta", "phi"]:
        assert np.degrees(np.max(np.abs(run[name] - run[name][0]))) < 0.05, name


@pytest.mark.parametrize("inflow", ["drees", "dynamic"])
def test_linear_and_nonlinear_heave_response_agree(get_model, get_trim, inflow):
    """0.1 deg collective step in hover: vertical velocity within 6 % over 2 s. The gap
    (measured 4.2 % Drees, 3.3 % dynamic) is the first 0.1 s, the flap and inflow
    transient the linear model (quasi-static rotor, as the paper's) leaves out; it is the
    same at 0.05 and 0.4 deg, so not an amplitude effect (see the next test); bound 1.5 x."""
    model, op = get_model(inflow), get_trim(inflow)
    size = math.radians(0.1)
    run = model.simulate(op, 2.0, 0.5, "rk4", [Step("theta_0", size, 0.0)],
                         output_interval=0.01)
    w_nl = run["w"] - run["w"][0]
    w_lin = model.linearize(op, 0.1).step_response("theta_0", size, run.time)[:, 2]
    assert np.max(np.abs(w_lin - w_nl)) <= 0.06 * np.max(np.abs(w_nl))
    assert w_nl[-1] < 0     # more collective: climbs (w negative, z down)


def test_rk4_converges_at_5_deg_azimuth(get_model, get_trim):
    """Hover 1 deg collective step, dynamic inflow: RK4 at 5 deg and at 0.5 deg agree within
    2e-4 of each body state's peak excursion over 5 s (measured 4.3e-5: fourth order, the
    0.5 deg run's own error is 1e-4 of that; bound x5)."""
    model, op = get_model("dynamic"), get_trim("dynamic")
    step = [Step("theta_0", math.radians(1.0), 0.5)]
    coarse = model.simulate(op, 5.0, 5.0, "rk4", step, output_interval=0.01)
    fine = model.simulate(op, 5.0, 0.5, "rk4", step, output_interval=0.01)
    for name in BODY:
        excursion = np.max(np.abs(fine[name] - fine[name][0]))
        assert np.max(np.abs(coarse[name] - fine[name])) <= 2e-4 * excursion, name


def test_euler_is_first_order(get_model, get_trim):
    """Explicit Euler error shrinks tenfold for a tenfold smaller step (vs RK4 ref):
    first order; measured 10.2, bounds 10 / 1.25 and 10 x 1.25."""
    model, op = get_model("drees"), get_trim("drees")
    step = [Step("theta_0", math.radians(1.0), 0.0)]
    ref = model.simulate(op, 0.5, 0.5, "rk4", step, output_interval=0.05)["w"]
    def euler_w(step_deg):
        return model.simulate(op, 0.5, step_deg, "euler", step, output_interval=0.05)["w"]

    e1 = np.max(np.abs(euler_w(1.0) - ref))
    e2 = np.max(np.abs(euler_w(0.1) - ref))
    assert 8 < e1 / e2 < 12.5


def test_linear_model_response_at_small_amplitude(get_model, get_trim):
    """After the rotor transient (t >= 0.5 s, five flap time constants 1/10.8 s), the
    non-linear heave response to a collective step a differs from the linear model's by
    e(a) = e_0 + k a: e_0 from the linearisation's forward differences (scale 0.1) and the
    remaining transient, k a from the quadratic terms. Measured e_0 = 0.43 %, k = 0.26 %
    per deg. Checked: e(0.1 deg) <= 1.5 (e_0 + k 0.1 deg); and the quadratic term is what
    the amplitude adds, so the non-linear responses per unit input move apart linearly in
    a: the change from 0.1 to 0.2 deg is half that from 0.2 to 0.4 deg (0.4-0.6)."""
    model, op = get_model("drees"), get_trim("drees")
    lin = model.linearize(op, 0.1)
    w = {}
    for deg in (0.1, 0.2, 0.4):
        size = math.radians(deg)
        run = model.simulate(op, 2.0, 0.5, "rk4", [Step("theta_0", size, 0.0)],
                             output_interval=0.01)
        w[deg] = (run["w"] - run["w"][0]) / size
    late = run.time >= 0.5
    w_lin = lin.step_response("theta_0", 1.0, run.time)[:, 2]
    peak = np.max(np.abs(w[0.1]))
    e = np.max(np.abs(w_lin - w[0.1])[late]) / peak
    assert e <= 1.5 * (0.0043 + 0.0026 * 0.1), e
    d1 = np.max(np.abs(w[0.2] - w[0.1]))
    d2 = np.max(np.abs(w[0.4] - w[0.2]))
    assert 0.4 < d1 / d2 < 0.6, d1 / d2


@pytest.mark.parametrize("inflow,integrator,step_deg", [
    ("dynamic", "rk4", 0.5), ("updated_drees", "euler", 2.0), ("drees", "rk4", 15.0)])
def test_reading_outputs_never_changes_the_run(get_model, get_trim, inflow, integrator,
                                                step_deg):
    """The Simulator (the FMU's stepping) reuses the outputs' derivative evaluation as the
    next step's first stage while the state and the controls stay as they are: a run that
    reads the outputs after every interval, through control changes and a state restored,
    must end on the very bits of one that never reads them, and of march's run."""
    from heli_fmu.solvers.simulate import Simulator, iter_chunks
    op = get_trim(inflow, 0.1, 0.0)
    new = op.controls + np.radians([0.5, 0.2, -0.3, 0.4])

    def run(read: bool):
        sim = Simulator(get_model(inflow), op, step_deg, integrator)
        for k in range(60):
            if read:
                sim.outputs()         # primes the reuse with the state and the controls
            if k == 20:
                sim.set_controls(new)  # ... which must drop it (the FMU's do_step order)
            if k == 40:               # a step taken, then undone (an FMU state restored)
                saved = sim.get_state()
                sim.advance(0.02)
                sim.outputs()
                sim.set_state(saved)
            sim.advance(0.01)
        return sim.outputs()

    read, unread = run(True), run(False)
    assert read.view(np.uint64).tolist() == unread.view(np.uint64).tolist()
    # and march (simulate), where every recorded point's evaluation is reused too
    steps = [Step(c, float(d), 0.2) for c, d in
             zip(("theta_0", "theta_1c", "theta_1s", "theta_tr"), new - op.controls)]
    *_, (t, outs, _) = iter_chunks(get_model(inflow), op, 0.6, step_deg, integrator, steps,
                                   output_interval=0.01)
    assert t[-1] == pytest.approx(0.6)
    assert np.abs(outs[-1] - read).max() <= 1e-12 * max(np.abs(read).max(), 1.0)
