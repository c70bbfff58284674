"""A frequency sweep of the non-linear model about hover trim, inside the stabilising
loop, against the 8-state linear model with the same loop closed.

Measured (Drees inflow, hover, 0.5 deg chirp 0.3-30 rad/s over 150 s, 5 deg azimuth
step; coherence > 0.9): yaw rate r/theta_tr agrees within 0.09 dB and 0.4 deg over 1-3
rad/s and 0.19 dB and 1.6 deg over 3-10 rad/s; roll and pitch attitude differ by up to
21 and 48 deg over 3-10 rad/s, where the 8-state model's quasi-static flapping misses
the rotor's dynamics (docs/handling-qualities.md). The yaw tolerance below is the
issue's 1 dB and 5 deg: the tail rotor has no dynamic state in either model, so nothing
the 8-state model leaves out acts directly on this response.
"""

import math

import numpy as np
import pytest

from heli_fmu.hq.frequency import response_function
from heli_fmu.hq.nonlinear_sweep import (closed_loop_linear, run_sweep, stabilising_gain,
                                         sweep_response)
from heli_fmu.hq.sweep import Chirp

CHIRP = Chirp(amplitude=math.radians(0.5), omega_min=0.3, omega_max=30.0, duration=150.0,
              start=1.0)
WINDOW = 2 * 2 * math.pi / 0.3


@pytest.fixture(scope="module")
def hover(get_model, get_trim):
    model, op = get_model("drees"), get_trim("drees")
    lin = model.linearize(op)
    K = stabilising_gain(lin)
    return model, op, lin, K


def test_loop_stabilises_the_linear_model(hover):
    _, _, lin, K = hover
    assert np.max(np.linalg.eigvals(lin.A).real) > 0          # the bare airframe drifts
    assert np.max(np.linalg.eigvals(closed_loop_linear(lin, K).A).real) < 0


def test_yaw_sweep_agrees_with_the_linear_model(hover):
    model, op, lin, K = hover
    rec = run_sweep(model, op, "theta_tr", CHIRP, K)
    for name in ("phi", "theta"):                               # trim is held
        assert np.max(np.abs(rec.outputs[name])) < math.radians(5.0)
    est = sweep_response(rec, "r", WINDOW)
    band = (est.omega >= 1.0) & (est.omega <= 10.0)
    good = band & (est.coherence > 0.9)
    assert np.count_nonzero(good) >= 0.9 * np.count_nonzero(band)
    H = response_function(closed_loop_linear(lin, K), "theta_tr", "r")(est.omega[good])
    err_db = 20 * np.log10(np.abs(est.response[good] / H))
    err_deg = np.degrees(np.angle(est.response[good] / H))
    print(f"yaw rate 1-10 rad/s: max {np.max(np.abs(err_db)):.3f} dB, "
          f"{np.max(np.abs(err_deg)):.3f} deg")
    assert np.max(np.abs(err_db)) < 1.0
    assert np.max(np.abs(err_deg)) < 5.0


def test_roll_sweep_is_coherent_and_holds_trim(hover):
    model, op, lin, K = hover
    rec = run_sweep(model, op, "theta_1c", CHIRP, K)
    assert np.max(np.abs(rec.outputs["theta"])) < math.radians(5.0)
    est = sweep_response(rec, "phi", WINDOW)
    band = (est.omega >= 0.5) & (est.omega <= 10.0)
    assert np.count_nonzero(band & (est.coherence > 0.9)) >= 0.9 * np.count_nonzero(band)
    H = response_function(closed_loop_linear(lin, K), "theta_1c", "phi")(est.omega)
    s = band & (est.coherence > 0.9) & (est.omega >= 3.0)
    print(f"roll attitude 3-10 rad/s against the 8-state model: max "
          f"{np.max(np.abs(20 * np.log10(np.abs(est.response[s] / H[s])))):.2f} dB, "
          f"{np.max(np.abs(np.degrees(np.angle(est.response[s] / H[s])))):.1f} deg")
