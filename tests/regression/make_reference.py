"""The reference net: trims, linearisations and short non-linear responses of every inflow
model, computed by the current code and stored in data/reference_net.npz.

Run it only when the model's numbers are meant to change (then say why in the commit):

    PYTHONPATH=. python -m tests.regression.make_reference

test_reference_net.py recomputes every quantity and compares it with the stored one.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from heli_fmu.physics import conventions as C
from heli_fmu.model import HelicopterModel
from heli_fmu.solvers.simulate import Step
from heli_fmu.solvers.trim import FlightCondition

DATA = Path(__file__).with_name("data") / "reference_net.npz"

#: flight conditions: (name, mu, turn rate in rad/s)
CONDITIONS = (("hover", 0.0, 0.0), ("mu010", 0.1, 0.0), ("mu030", 0.3, 0.0),
              ("turn", 0.2, math.radians(23.4)))
#: the responses: 1 s, 0.5 deg azimuth step, rows every 0.05 s, a 1 deg step at 0.2 s
DURATION = 1.0
AZIMUTH_STEP_DEG = 0.5
OUTPUT_INTERVAL = 0.05
STEP_TIME = 0.2
STEP_CONTROLS = ("theta_0", "theta_1s")
INTEGRATORS = ("rk4", "euler")
#: response columns kept: body states, blade flap angles, inflow in use
RESPONSE_NAMES = (*C.BODY_STATES, *(f"beta_{k}" for k in range(1, C.N_BLADES + 1)),
                  "lambda_0", "lambda_1c", "lambda_1s")


def compute(inflow: str) -> dict[str, np.ndarray]:
    """Every reference quantity of one inflow model, by key."""
    model = HelicopterModel(inflow=inflow)
    out: dict[str, np.ndarray] = {}
    for name, mu, turn_rate in CONDITIONS:
        op = model.trim(FlightCondition(mu=mu, turn_rate=turn_rate))
        key = f"{inflow}/{name}"
        out[f"{key}/trim"] = np.array([*op.controls, op.theta, op.phi])
        out[f"{key}/x0"] = op.x0.copy()
        lin = model.linearize(op, 0.1)
        out[f"{key}/A"] = lin.A
        out[f"{key}/B"] = lin.B
        for integrator in INTEGRATORS:
            for control in STEP_CONTROLS:
                run = model.simulate(op, DURATION, AZIMUTH_STEP_DEG, integrator,
                                     [Step(control, math.radians(1.0), STEP_TIME)],
                                     OUTPUT_INTERVAL)
                out[f"{key}/{integrator}/{control}"] = np.column_stack(
                    [run[n] for n in RESPONSE_NAMES])
    return out


def compute_all() -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for inflow in C.INFLOW_MODELS:
        out.update(compute(inflow))
    return out


def main() -> None:
    DATA.parent.mkdir(exist_ok=True)
    np.savez_compressed(DATA, **compute_all())
    print(f"wrote {DATA}")


if __name__ == "__main__":
    main()
