"""Non-linear frequency sweeps against the rotor-state linear model, the same stabilising
loop closed around both (dynamic inflow, hover and mu = 0.1): pitch rate q / theta_1s and
roll rate p / theta_1c agree within 1 dB and 5 deg over 1-10 rad/s where the coherence
is above 0.9; the 8-state quasi-static model misses the bar there.

The linear side is the loop as ``run_sweep`` closes it, sampled and held
(``sampled_closed_loop_response``). Sweep: 0.5 deg chirp 0.3-20 rad/s over 120 s (the
lowest compared frequency, 1 rad/s, gets several periods per 20 s window and the
highest, 10 rad/s, is well inside the chirp), 5 deg azimuth step, loop every 2 steps.

Measured (worst over 1-10 rad/s, coherence > 0.9), rotor-state model: hover q/theta_1s
0.60 dB, 0.9 deg; hover p/theta_1c 0.53 dB, 1.0 deg; mu 0.1 q/theta_1s 0.46 dB, 1.5 deg;
mu 0.1 p/theta_1c 0.05 dB, 0.5 deg (the largest errors at 1-1.5 rad/s, the edge of the
coherent band). The 8-state model over 3-10 rad/s: 5.1 / 3.8 / 6.5 / 3.3 dB and 57 / 33 /
62 / 24 deg. Without the sample and hold in the linear side the rotor-state phase error
above 3 rad/s grows from at most 0.6 to at most 1.7 deg (the hold's half-sample
delay, 2.7 ms: 1.5 deg at 10 rad/s).
"""

import math

import numpy as np
import pytest

from heli_fmu.hq.nonlinear_sweep import (run_sweep, sampled_closed_loop_response,
                                         stabilising_gain, sweep_response)
from heli_fmu.hq.sweep import Chirp
from heli_fmu.solvers.linearize_rotor import linearize_rotor_states

CHIRP = Chirp(amplitude=math.radians(0.5), omega_min=0.3, omega_max=20.0, duration=120.0,
              fade=3.0, start=0.5)
WINDOW = 20.0            # s
BAND = (1.0, 10.0)       # rad/s
HIGH = 3.0               # rad/s: above it the 8-state model's quasi-static rotor fails
CASES = [(mu, control, output) for mu in (0.0, 0.1)
         for control, output in (("theta_1s", "q"), ("theta_1c", "p"))]


@pytest.fixture(scope="module")
def models(get_model, get_trim):
    def build(mu):
        model, op = get_model("dynamic"), get_trim("dynamic", mu)
        lin8 = model.linearize(op)
        return model, op, lin8, linearize_rotor_states(model, op), stabilising_gain(lin8)
    return {mu: build(mu) for mu in (0.0, 0.1)}


def errors(est, lin, K, dt, control, output, mask):
    """Worst |dB| and |deg| of the sweep estimate against the linear loop on mask."""
    r = est.response[mask] / sampled_closed_loop_response(lin, K, dt, control,
                                                          output)(est.omega[mask])
    return np.max(np.abs(20 * np.log10(np.abs(r)))), np.max(np.abs(np.degrees(np.angle(r))))


@pytest.mark.parametrize("mu, control, output", CASES,
                         ids=[f"mu{c[0]}-{c[2]}-{c[1]}" for c in CASES])
def test_sweep_agrees_with_the_rotor_state_model(models, mu, control, output):
    model, op, lin8, lin, K = models[mu]
    rec = run_sweep(model, op, control, CHIRP, K, azimuth_step_deg=5.0, update_steps=2,
                    tail=3.0)
    est = sweep_response(rec, output, WINDOW)
    band = (est.omega >= BAND[0]) & (est.omega <= BAND[1])
    good = band & (est.coherence > 0.9)
    assert np.count_nonzero(good) >= 0.9 * np.count_nonzero(band)
    db, deg = errors(est, lin, K, rec.dt, control, output, good)
    high = good & (est.omega >= HIGH)
    db8, deg8 = errors(est, lin8, K, rec.dt, control, output, high)
    print(f"mu {mu} {output}/{control}: rotor-state {db:.2f} dB {deg:.2f} deg; "
          f"8-state above {HIGH} rad/s {db8:.2f} dB {deg8:.1f} deg")
    assert db < 1.0 and deg < 5.0
    # the paper's point: the quasi-static rotor does not meet the bar there
    assert db8 > 1.0 or deg8 > 5.0
