"""The inflow registry is the one list of inflow models: conventions, the FMU enumeration
and the kernel's dispatch follow it."""

from __future__ import annotations

import pytest

from heli_fmu.physics import conventions as C
from heli_fmu.fmu.interface import ENUMERATIONS
from heli_fmu.physics.inflow.registry import REGISTRY, by_id, by_name


def test_conventions_and_the_fmu_enumeration_follow_the_registry():
    assert C.INFLOW_MODELS == tuple(m.name for m in REGISTRY)
    assert [(m.name, m.id + 1, m.label) for m in REGISTRY] == ENUMERATIONS["InflowModel"]
    assert (C.UNIFORM, C.DREES, C.UPDATED_DREES, C.DYNAMIC) == tuple(
        by_name(n).id for n in ("uniform", "drees", "updated_drees", "dynamic"))


@pytest.mark.parametrize("model", REGISTRY, ids=lambda m: m.name)
def test_each_model_names_functions_that_exist(model):
    assert by_id(model.id) is model and by_name(model.name.replace("_", "-")) is model
    for i in range(len(model.functions)):
        assert callable(model.function(i))


def test_only_dynamic_inflow_has_states_and_the_time_invariant_models_are_held():
    assert [m.name for m in REGISTRY if m.has_states] == ["dynamic"]
    assert [m.name for m in REGISTRY if m.held] == ["uniform", "drees"]


def test_an_unknown_model_is_a_one_line_error():
    with pytest.raises(ValueError, match="unknown inflow model 'vortex'; choose from uniform"):
        by_name("vortex")
    with pytest.raises(ValueError, match="unknown inflow model id 9"):
        by_id(9)
