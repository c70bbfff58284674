"""ModelStructure/Outputs declares which outputs depend on which inputs directly, and
the FMU does what it declares: after a change of one input, with no doStep, exactly the
declared outputs change (the states only through the integration), so a host can close a
loop through a controller with feedthrough without an algebraic loop."""

from __future__ import annotations

import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from fmu_helpers import Slave

from heli_fmu.fmu import interface as I
from heli_fmu.physics import conventions as C
from heli_fmu.physics.outputs import FEEDTHROUGH


def declared(fmu) -> dict[str, set[str]]:
    """output name -> the input names its <Outputs> entry lists."""
    root = ET.fromstring(zipfile.ZipFile(fmu).read("modelDescription.xml"))
    names = [sv.get("name") for sv in root.find("ModelVariables")]
    out = {}
    for u in root.find("ModelStructure").find("Outputs"):
        deps = u.get("dependencies")
        assert deps is not None, u.attrib               # every output says it
        out[names[int(u.get("index")) - 1]] = {names[int(i) - 1] for i in deps.split()}
        kinds = (u.get("dependenciesKind") or "").split()
        assert len(kinds) == len(deps.split()) and set(kinds) <= {"dependent"}
    return out


def test_every_output_declares_its_inputs(fmus):
    for fmu in (fmus["main"], fmus["osp"]):
        d = declared(fmu)
        assert set(d) == {v.name for v in I.VARIABLES if v.causality == I.OUTPUT}
        assert {n: deps for n, deps in d.items() if deps} == \
            {n: set(c) for n, c in FEEDTHROUGH.items()}


@pytest.mark.parametrize("inflow", ["updated_drees", "dynamic"])
def test_an_input_changes_at_once_exactly_the_declared_outputs(fmus, inflow):
    d = declared(fmus["main"])
    outputs = list(d)
    s = Slave(fmus["main"], name=f"structure_{inflow}")
    assert s.init(mu=0.1, inflow_model=I.enum_value("InflowModel", inflow)) is None
    assert s.call("doStep", 0.0, 0.01) is None
    before = np.array(s.get(*outputs))
    for control in C.CONTROLS:
        u0 = s.get(control)[0]
        s.set(**{control: u0 + 0.01})
        changed = {n for n, a, b in zip(outputs, before, s.get(*outputs)) if a != b}
        s.set(**{control: u0})
        assert np.array_equal(np.array(s.get(*outputs)), before)      # and back
        undeclared = {n for n in changed if control not in d[n]}
        assert not undeclared, f"{control} changes {undeclared} at once, undeclared"
        if inflow == "updated_drees":      # its inflow in use is algebraic in the controls
            assert changed == {n for n in outputs if control in d[n]}, (control, changed)
        else:                              # dynamic inflow: the inflow is a state
            assert changed == {n for n in outputs
                               if control in d[n] and not n.startswith("lambda")}, changed
    s.fmu.terminate()
    s.fmu.freeInstance()
