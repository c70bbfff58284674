"""The FMU's `helicopter` parameter: a shipped helicopter by name flies what the native
model of that helicopter flies; a helicopter parameter the host sets overrides the file;
an unknown name is refused with the valid names; the paper's default is unchanged."""

import math

import numpy as np
import pytest
from fmpy import read_model_description
from fmu_helpers import Slave

from heli_fmu.physics import conventions as C
from heli_fmu.data.config import helicopter_names, load_helicopter
from heli_fmu.fmu import harness
from heli_fmu.fmu import interface as I
from heli_fmu.model import HelicopterModel
from heli_fmu.solvers.trim import FlightCondition

FATAL = 4
TRIM = tuple(f"trim_{c}" for c in C.CONTROLS)


def _name(s: Slave, name: str) -> None:
    s.fmu.setString([s.vr["helicopter"]], [name])


def _native_trim(heli, mu=0.0, inflow="dynamic"):
    return HelicopterModel(heli, inflow=inflow).trim(FlightCondition(mu=mu)).controls


def test_helicopter_is_a_fixed_string_parameter_naming_the_shipped_ones(fmus):
    v = {x.name: x for x in read_model_description(str(fmus["main"])).modelVariables}
    h = v["helicopter"]
    assert (h.type, h.causality, h.variability, h.start) == \
        ("String", "parameter", "fixed", "paper")
    assert all(n in h.description for n in helicopter_names())
    assert "overrides" in h.description              # the rule travels with the variable
    assert v["main_rotor.radius"].start == "6.6"     # the numeric starts stay the paper's


@pytest.mark.parametrize("name", ["bo105", "lynx"])
def test_named_helicopter_flies_as_the_native_model_of_it(fmus, name):
    """Trim and a 1 deg collective step at mu = 0.1 (dynamic inflow): every output and
    trim value within 1e-9 of its scale of HelicopterModel(load_helicopter(name))."""
    case = harness.Case(f"{name} collective", "dynamic", 0.1, duration=1.0,
                        steps=(harness._step("theta_0", 1.0, 0.3),), helicopter=name)
    assert case.start_values()["helicopter"] == name
    fmu = harness.run_fmu(fmus["main"], case)
    op, native = harness.run_native(case)
    assert np.allclose(op.controls, _native_trim(load_helicopter(name), 0.1), rtol=0,
                       atol=1e-12)                  # run_native flies that helicopter
    diffs = harness.compare(fmu, native, op, [0.3])
    worst = max(d / s for d, s in diffs.values())
    assert worst < 1e-9, {k: d / s for k, (d, s) in diffs.items() if d / s >= 1e-9}
    # and it is not the paper's: the trim collectives differ by more than 0.1 deg
    paper = _native_trim(load_helicopter("paper"), 0.1)
    assert abs(fmu["trim_theta_0"][0] - paper[0]) > math.radians(0.1)


@pytest.mark.parametrize("radius_first", [True, False])
def test_a_parameter_the_host_sets_overrides_the_named_file(fmus, radius_first):
    """main_rotor.radius = 5.0 m with bo105 (its file: 4.91 m): the trim is that of bo105
    with that radius, whichever is set first; the unset parameters read bo105's."""
    s = Slave(fmus["main"])
    s.fmu.setupExperiment(startTime=0.0)
    if radius_first:
        s.set(**{"main_rotor.radius": 5.0})
    _name(s, "bo105")
    if not radius_first:
        s.set(**{"main_rotor.radius": 5.0})
    bo105 = load_helicopter("bo105")
    before = s.get("main_rotor.radius", "body.mass", "main_rotor.angular_speed")
    assert before == [5.0, bo105.body.mass, bo105.main_rotor.angular_speed]
    s.fmu.enterInitializationMode()
    assert s.call("exitInitializationMode") is None
    expected = _native_trim(bo105.replace({"main_rotor.radius": 5.0}))
    assert np.max(np.abs(np.array(s.get(*TRIM)) - expected)) < 1e-12
    assert np.max(np.abs(expected - _native_trim(bo105))) > 1e-4    # the radius mattered
    assert s.fmu.getString([s.vr["helicopter"]]) == [b"bo105"]
    s.fmu.terminate()
    s.fmu.freeInstance()


def test_names_set_in_turn_leave_the_last_ones_values(fmus):
    """bo105 then paper again: every unset parameter is back to the paper's."""
    s = Slave(fmus["main"])
    _name(s, "bo105")
    _name(s, "paper")
    names = [n for n in I.HELICOPTER_PARAMETERS if I.BY_NAME[n].type == I.REAL]
    assert s.get(*names) == [I.BY_NAME[n].start for n in names]
    assert s.get("body.mass") != [load_helicopter("bo105").body.mass]
    s.fmu.freeInstance()


def test_unknown_name_is_refused_with_the_valid_names(fmus):
    s = Slave(fmus["main"])
    s.fmu.setupExperiment(startTime=0.0)
    _name(s, "bo106")
    errors = s.messages("ERROR")
    assert errors and "'bo106' is not a shipped helicopter" in errors[-1]
    assert all(n in errors[-1] for n in helicopter_names())
    s.fmu.enterInitializationMode()
    assert s.call("exitInitializationMode") == FATAL
    fatal = s.messages("FATAL")
    assert len(fatal) == 1 and "FMUParameterError(" in fatal[0]
    assert "valid: " + ", ".join(helicopter_names()) in fatal[0]
    s.fmu.freeInstance()
    t = Slave(fmus["main"], name="after")              # the host lives on
    assert t.init() is None and t.call("doStep", 0.0, 0.01) is None
    t.fmu.terminate()
    t.fmu.freeInstance()


def test_paper_by_name_is_the_default_bit_for_bit(fmus):
    runs = []
    for name in (None, "paper"):
        s = Slave(fmus["main"])
        s.fmu.setupExperiment(startTime=0.0)
        if name:
            _name(s, name)
        s.set(mu=0.05)
        s.fmu.enterInitializationMode()
        assert s.call("exitInitializationMode") is None
        ys = [s.get(*TRIM)]
        for i in range(20):
            assert s.call("doStep", i * 0.01, 0.01) is None
            ys.append(s.get(*C.OUTPUT_NAMES))
        s.fmu.terminate()
        s.fmu.freeInstance()
        runs.append(ys)
    assert runs[0] == runs[1]


def test_state_of_a_named_helicopter_restores_in_another_instance(fmus):
    """The serialized state carries the name and the explicitly set parameters: a new
    instance of the paper's default continues the bo105 run bit for bit."""
    a = Slave(fmus["main"], name="a")
    a.fmu.setupExperiment(startTime=0.0)
    _name(a, "bo105")
    a.set(**{"body.mass": 2300.0})
    a.fmu.enterInitializationMode()
    assert a.call("exitInitializationMode") is None
    for i in range(5):
        a.fmu.doStep(i * 0.01, 0.01)
    data = a.fmu.serializeFMUstate(a.fmu.getFMUstate())
    b = Slave(fmus["main"], name="b")
    assert b.init() is None
    b.fmu.setFMUstate(b.fmu.deSerializeFMUstate(data))
    assert b.fmu.getString([b.vr["helicopter"]]) == [b"bo105"]
    for s in (a, b):
        for i in range(5, 10):
            assert s.call("doStep", i * 0.01, 0.01) is None
    assert a.get(*C.OUTPUT_NAMES, "body.mass") == b.get(*C.OUTPUT_NAMES, "body.mass")
    for s in (a, b):
        s.fmu.terminate()
        s.fmu.freeInstance()


def test_a_name_that_is_not_utf8_is_an_error_and_the_host_lives_on(fmus):
    """The loader refuses a string pythonfmu could not decode (fmi2Error, nothing set:
    the instance keeps its helicopter and works); new instances work too."""
    from fmpy.fmi2 import fmi2String, fmi2ValueReference
    s = Slave(fmus["main"])
    vr = (fmi2ValueReference * 1)(s.vr["helicopter"])
    assert s.call("fmi2SetString", s.fmu.component, vr, 1,
                  (fmi2String * 1)(bytes([0xFF, 0x62]))) == 3     # fmi2Error
    assert s.fmu.getString([s.vr["helicopter"]]) == [b"paper"]
    s.fmu.freeInstance()
    t = Slave(fmus["main"], name="after")
    assert t.init() is None and t.call("doStep", 0.0, 0.01) is None
    t.fmu.terminate()
    t.fmu.freeInstance()
