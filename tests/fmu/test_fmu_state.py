"""Get/set and serialize FMU state: restoring and continuing is bit-identical."""

import json
import math

import numpy as np
from fmu_helpers import Slave

from heli_fmu.physics import conventions as C

N0, N1 = 50, 100


def _theta_0(i):
    return math.radians(-0.5) if i >= 70 else (math.radians(1.0) if i >= 20 else 0.0)


def advance(s, i0, i1):
    ys = []
    for i in range(i0, i1):
        s.set(theta_0=_theta_0(i), theta_1c=math.radians(0.3) if i >= 60 else 0.0)
        assert s.call("doStep", i * 0.01, 0.01) is None
        ys.append(s.get(*C.OUTPUT_NAMES))
    return np.array(ys)


def test_state_round_trip_is_bit_identical(fmus):
    s = Slave(fmus["main"], "a")
    assert s.init(mu=0.1) is None          # dynamic inflow: the lag states matter
    advance(s, 0, N0)
    state = s.fmu.getFMUstate()
    blob = bytes(s.fmu.serializeFMUstate(state))
    ref = advance(s, N0, N1)

    for _ in range(2):                     # same instance, twice (state not consumed)
        s.fmu.setFMUstate(state)
        assert np.array_equal(advance(s, N0, N1), ref)
    s.fmu.freeFMUstate(state)

    doc = json.loads(blob.decode())        # JSON with the whole internal state
    assert len(doc["sim"]) == C.N_STATES + 5 and doc["values"]["mu"] == 0.1
    assert doc["trim"]["x0"] and doc["diverged"] is None

    other = Slave(fmus["main"], "b")       # never initialised: rebuilt without trimming
    st = other.fmu.deSerializeFMUstate(blob)
    other.fmu.setFMUstate(st)
    other.fmu.freeFMUstate(st)
    assert np.array_equal(advance(other, N0, N1), ref)

    s.fmu.setFMUstate(s.fmu.deSerializeFMUstate(blob))   # bytes back into the first
    assert np.array_equal(advance(s, N0, N1), ref)
    for x in (s, other):
        x.fmu.terminate()
        x.fmu.freeInstance()


def test_state_carries_the_input_error_flag(fmus):
    s = Slave(fmus["main"])
    assert s.init() is None
    s.set(theta_0=float("nan"))
    state = s.fmu.getFMUstate()
    s.set(theta_0=0.0)
    assert s.call("doStep", 0.0, 0.01) is None
    s.fmu.setFMUstate(state)                # back to "a NaN is pending"
    assert s.call("doStep", 0.0, 0.01) == 2
    s.fmu.freeFMUstate(state)
    s.fmu.terminate()
    s.fmu.freeInstance()
