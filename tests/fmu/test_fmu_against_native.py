"""The FMU flies what the native model flies: validate-fmu's cases (in a fresh process,
so the FMU's bundled heli_fmu runs), trim hold, absolute controls."""

import math

import numpy as np
import pytest
from fmu_helpers import Slave

from heli_fmu.physics import conventions as C
from heli_fmu.fmu import harness
from heli_fmu.fmu import interface as I


def test_fmu_matches_native_for_the_validation_cases(fmus):
    report = harness.validate_against_native(fmus["main"])
    print(report.table())
    names = {c.name for c in report.cases}
    assert any("hover collective" in n for n in names)
    assert any("mu 0.1 lateral cyclic" in n for n in names)
    assert {c.inflow for c in report.cases} == set(C.INFLOW_MODELS)
    assert set(report.worst) == set(C.OUTPUT_NAMES) | set(I.CALCULATED_PARAMETERS)
    assert report.ok, report.table()
    assert max(rel for rel, *_ in report.worst.values()) < 1e-9


@pytest.mark.parametrize("inflow,mu,turn_deg", [("dynamic", 0.0, 0.0), ("uniform", 0.2, 0.0),
                                                ("drees", 0.15, 10.0),
                                                ("updated_drees", 0.3, -5.0)])
def test_untouched_inputs_fly_the_trim(fmus, inflow, mu, turn_deg):
    s = Slave(fmus["main"])
    assert s.init(inflow_model=I.enum_value("InflowModel", inflow), mu=mu,
                  turn_rate=math.radians(turn_deg)) is None
    body = ("u", "v", "w", "p", "q", "r", "theta", "phi")
    x0 = np.array(s.get(*body))
    worst = np.zeros(len(body))
    for i in range(100):                     # 1 s; the inputs are never set
        assert s.call("doStep", i * 0.01, 0.01) is None
        worst = np.maximum(worst, np.abs(np.array(s.get(*body)) - x0))
    s.fmu.terminate()
    s.fmu.freeInstance()
    # the blade-passage (4/rev) oscillation only: speeds within 1 cm/s, rates within
    # 0.01 rad/s, attitude within 1e-3 rad over 1 s
    assert np.all(worst[:3] < 1e-2) and np.all(worst[3:6] < 1e-2) \
        and np.all(worst[6:] < 1e-3), dict(zip(body, worst))


def test_absolute_controls_equal_offsets_from_trim(fmus):
    """inputs_are_offsets = false: a master drives absolute angles; set to the trim
    (read from trim_*) they fly exactly the run with zero offsets."""
    runs = []
    for offsets in (True, False):
        s = Slave(fmus["main"])
        assert s.init(mu=0.1, inputs_are_offsets=offsets) is None
        trim = dict(zip(C.CONTROLS, s.get(*(f"trim_{c}" for c in C.CONTROLS))))
        ys = []
        for i in range(60):
            u = {c: (0.0 if offsets else trim[c]) for c in C.CONTROLS}
            if i >= 20:
                u["theta_0"] += math.radians(1.0)
            s.set(**u)
            assert s.call("doStep", i * 0.01, 0.01) is None
            ys.append(s.get(*C.OUTPUT_NAMES))
        s.fmu.terminate()
        s.fmu.freeInstance()
        runs.append(np.array(ys))
    assert np.max(np.abs(runs[0] - runs[1])) < 1e-12


def test_any_communication_step_sub_steps_at_the_azimuth_step(fmus):
    """A 0.0137 s communication step (not a multiple of the integration step) gives the
    native run on the same grid."""
    case = harness.Case("odd comm step", "dynamic", 0.05,
                        steps=(harness._step("theta_1s", 1.0, 0.137),),
                        duration=0.685, comm_step=0.0137)
    fmu = harness.run_fmu(fmus["main"], case)
    op, native = harness.run_native(case)
    diffs = harness.compare(fmu, native, op, [0.137])
    assert max(d / s for d, s in diffs.values()) < 1e-9
