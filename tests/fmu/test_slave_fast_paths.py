"""The adapter's get_real fast path gives exactly what pythonfmu's generic get_real (one
registered getter per variable) gives, in every phase, for any list of references."""

import math

import pytest
from pythonfmu import Fmi2Slave

from heli_fmu.fmu import interface as I
from heli_fmu.fmu.slave import HelicopterAdapter

VR = {v.name: i for i, v in enumerate(I.VARIABLES)}
REALS = [i for i, v in enumerate(I.VARIABLES) if v.type == I.REAL]
OUTPUTS = [VR[n] for n in I.OUTPUTS]


def _lists():
    return [REALS, OUTPUTS, OUTPUTS[::-1], [VR["C_T"]], [VR["u"], VR["body.mass"], VR["u"]],
            [VR["trim_theta_0"], VR["lambda_0"]], []]


def _same(slave):
    for vrs in _lists():
        fast = slave.get_real(vrs)
        generic = Fmi2Slave.get_real(slave, vrs)
        assert fast == generic and all(type(x) is float for x in fast), vrs


def test_get_real_equals_the_generic_path_before_and_after_initialisation():
    s = HelicopterAdapter(instance_name="fast")
    _same(s)                                     # start values
    s.set_real([VR["azimuth_step"]], [math.radians(10.0)])
    s.enter_initialization_mode()
    s.exit_initialization_mode()
    _same(s)                                     # trim
    for _ in range(3):
        assert s.do_step(0.0, 0.01)
        _same(s)
    s.set_real([VR["theta_0"]], [math.radians(1.0)])
    _same(s)                                     # a new input feeds through to C_T at once
    assert s.do_step(0.03, 0.01)
    _same(s)


@pytest.mark.parametrize("name", ["inflow_model", "inputs_are_offsets", "main_rotor.blades"])
def test_get_real_of_another_type_is_the_same_error(name):
    s = HelicopterAdapter(instance_name="types")
    s.enter_initialization_mode()
    s.exit_initialization_mode()
    for vrs in ([VR[name]], [VR["u"], VR[name]]):
        with pytest.raises(TypeError, match=f"valueReference={VR[name]} is not of type Real"):
            s.get_real(vrs)
        with pytest.raises(TypeError):
            Fmi2Slave.get_real(s, vrs)
