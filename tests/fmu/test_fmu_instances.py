"""fmi2Reset, and two instances with different parameters in one process."""

import math

import numpy as np
from fmu_helpers import Slave

from heli_fmu.physics import conventions as C


def run(s, n=60, size=1.0):
    ys = []
    for i in range(n):
        s.set(theta_1s=math.radians(size) if i >= 10 else 0.0)
        assert s.call("doStep", i * 0.01, 0.01) is None
        ys.append(s.get(*C.OUTPUT_NAMES))
    return np.array(ys)


def test_reset_starts_again_from_the_defaults(fmus):
    s = Slave(fmus["main"])
    assert s.init(mu=0.2, inflow_model=1) is None
    first = run(s)
    s.fmu.reset()
    assert s.get("mu") == [0.0]             # parameters back to their start values
    assert s.init(mu=0.2, inflow_model=1) is None
    assert np.array_equal(run(s), first)
    s.fmu.reset()
    assert s.init() is None                 # defaults: hover, dynamic inflow
    fresh = Slave(fmus["main"], "fresh")
    assert fresh.init() is None
    assert np.array_equal(run(s), run(fresh))
    for x in (s, fresh):
        x.fmu.terminate()
        x.fmu.freeInstance()


def test_two_instances_with_different_parameters_are_independent(fmus):
    a, b = Slave(fmus["main"], "a"), Slave(fmus["main"], "b")
    assert a.init(mu=0.1, **{"body.mass": 4000.0}) is None
    assert b.init(mu=0.0, inflow_model=2, azimuth_step=math.radians(1.0)) is None
    ya, yb = [], []
    for i in range(60):                     # lock-step
        for s, y, size in ((a, ya, 1.0), (b, yb, -0.5)):
            s.set(theta_1s=math.radians(size) if i >= 10 else 0.0)
            assert s.call("doStep", i * 0.01, 0.01) is None
            y.append(s.get(*C.OUTPUT_NAMES))
    solo_a, solo_b = Slave(fmus["main"], "sa"), Slave(fmus["main"], "sb")
    assert solo_a.init(mu=0.1, **{"body.mass": 4000.0}) is None
    assert solo_b.init(mu=0.0, inflow_model=2, azimuth_step=math.radians(1.0)) is None
    assert np.array_equal(np.array(ya), run(solo_a))
    assert np.array_equal(np.array(yb), run(solo_b, size=-0.5))
    assert not np.allclose(ya, yb)
    for x in (a, b, solo_a, solo_b):
        x.fmu.terminate()
        x.fmu.freeInstance()
