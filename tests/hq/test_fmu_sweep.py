"""The non-linear sweep through the FMU (fmpy) is the native sweep: every recorded output
and the loop's controls agree to 1e-9 of their scale (the FMU-against-native tolerance
and scale floor of ``fmu.harness``), and ``assess(fmu=...)`` gives the native metrics."""

import math

import numpy as np
import pytest

from heli_fmu.fmu.harness import SCALE_FLOOR, TOLERANCE
from heli_fmu.hq.assess import assess
from heli_fmu.hq.fmu_sweep import run_fmu_sweep
from heli_fmu.hq.nonlinear_sweep import run_sweep, stabilising_gain
from heli_fmu.hq.sweep import Chirp
from heli_fmu.solvers.trim import FlightCondition

from .hq_settings import INFLOW, TINY


def relative_difference(a, b):
    scale = max(float(np.max(np.abs(a))), SCALE_FLOOR)
    return float(np.max(np.abs(a - b))) / scale


@pytest.mark.parametrize("inflow,mu,control", [("dynamic", 0.0, "theta_1c"),
                                               ("updated_drees", 0.1, "theta_1s")])
def test_fmu_sweep_equals_native(fmus, get_model, get_trim, inflow, mu, control):
    model, op = get_model(inflow), get_trim(inflow, mu)
    K = stabilising_gain(model.linearize(op))
    chirp = Chirp(math.radians(0.5), 1.0, 20.0, duration=3.0, fade=0.5, start=0.2)
    native = run_sweep(model, op, control, chirp, K, tail=0.5)
    fmu = run_fmu_sweep(fmus["main"], model, op, control, chirp, K, tail=0.5)
    assert np.array_equal(native.time, fmu.time) and np.array_equal(native.delta, fmu.delta)
    worst = {name: relative_difference(native.outputs[name], fmu.outputs[name])
             for name in native.outputs}
    worst["controls"] = relative_difference(native.controls, fmu.controls)
    assert max(np.max(np.abs(native.outputs[n])) for n in ("p", "q")) > 1e-3   # it moved
    assert max(worst.values()) < TOLERANCE, worst


def test_assess_through_the_fmu_gives_the_native_metrics(fmus, get_model, hover_assessment):
    native = hover_assessment[0]
    fmu = assess(get_model(INFLOW), FlightCondition(mu=0.0), settings=TINY,
                 fmu=fmus["main"])
    assert fmu["sweep_source"].startswith("fmu")
    for axis in ("roll", "pitch", "yaw"):
        for key in ("bandwidth_rad_s", "phase_delay_s", "omega_180_rad_s"):
            a, b = native[axis][key], fmu[axis][key]
            assert (a is None) == (b is None)
            if a is not None:
                assert abs(a - b) <= TOLERANCE * abs(a), (axis, key, a, b)
