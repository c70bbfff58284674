"""A tilted shaft (main_rotor.shaft_tilt, forward positive) in trim (the kernel-level
checks are in tests/unit/test_tilted_shaft.py)."""

import math

import pytest

from heli_fmu.data.config import load_helicopter
from heli_fmu.model import HelicopterModel
from heli_fmu.solvers.trim import FlightCondition


@pytest.mark.parametrize("tilt_deg", [3.0, -2.0])
def test_shaft_tilt_shifts_the_hover_attitude_by_the_tilt(tilt_deg):
    """In hover, with the hub on the CG's vertical at the CG (so that tilting the body
    moves no force line), a shaft tilted forward by tau is flown with the body pitched up
    by tau: the rotor then sits in the air exactly as before. What is left is the tail
    rotor's rolling and yawing moments, which mix by sin tau in hub axes and move the
    pitch attitude by 0.017 deg at 3 deg tilt and 0.012 deg at -2 deg (0.6 % of the tilt);
    tolerance 2 % of the tilt, three times that."""
    h = load_helicopter().replace({"main_rotor.hub_x": 0.0, "main_rotor.hub_z": 0.0})
    base = HelicopterModel(h, "uniform").trim(FlightCondition(0.0))
    tau = math.radians(tilt_deg)
    tilted = HelicopterModel(h.replace({"main_rotor.shaft_tilt": tau}), "uniform").trim(
        FlightCondition(0.0))
    assert tilted.theta - base.theta == pytest.approx(tau, rel=0.02)
    # collective and thrust nearly unchanged: the rotor does the same job, apart from the
    # bank, which moves by 0.13 deg and changes the thrust needed by 1.1e-4 (x4 margin)
    assert tilted.controls[0] == pytest.approx(base.controls[0], abs=math.radians(0.005))
    assert tilted.aux["C_T"] == pytest.approx(base.aux["C_T"], rel=5e-4)
