"""python bad_inputs.py FMU OUT.json: each kind of bad input against one FMU, in
this fresh process (the FMU's bundled heli_fmu runs). After each Fatal the instance is
only freed; at the end a new instance must still run."""

import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from fmu_helpers import Slave  # noqa: E402

fmu_path, out_path = sys.argv[1:3]
H = 0.01
results = {}


def steps(s, n, t0=0.0):
    """doStep n times; the statuses (None = OK)."""
    return [s.call("doStep", t0 + i * H, H) for i in range(n)]


def fatal_case(name, **values):
    s = Slave(fmu_path, name)
    status = s.init(**values)
    s.fmu.freeInstance()          # the only call allowed after fmi2Fatal
    results[name] = {"exit_init": status, "log": s.log, "freed": True}


def nonfinite_case(name, control, value):
    s = Slave(fmu_path, name)
    r = {"exit_init": s.init(), "first": steps(s, 2)}
    s.set(**{control: value})
    r["bad"] = steps(s, 2, 2 * H)
    r["held"] = s.get(control)[0]
    s.set(**{control: 0.001})
    r["recovered"] = steps(s, 2, 2 * H)
    r["u_finite"] = all(math.isfinite(x) for x in s.get("u", "w", "C_T"))
    s.fmu.terminate()
    s.fmu.freeInstance()
    r["log"] = s.log
    results[name] = r


nonfinite_case("nan_input", "theta_0", float("nan"))
nonfinite_case("inf_input", "theta_1s", float("inf"))
fatal_case("inflow_model_7", inflow_model=7)
fatal_case("azimuth_step_0", azimuth_step=0.0)
fatal_case("azimuth_step_-1", azimuth_step=-1.0)
fatal_case("body.mass_-1", **{"body.mass": -1.0})
fatal_case("untrimmable", **{"body.mass": 60000.0})

s = Slave(fmu_path, "diverge")
r = {"exit_init": s.init(mu=0.1)}
s.set(theta_1s=math.radians(45.0))
st = steps(s, 200)
r["first_discard_step"] = next((i for i, x in enumerate(st) if x is not None), None)
r["statuses_after"] = sorted(set(st[r["first_discard_step"] or 0:]), key=str)
r["outputs_finite"] = all(math.isfinite(x) for x in s.get("u", "v", "w", "beta_0"))
s.fmu.terminate()
s.fmu.freeInstance()
r["log"] = s.log
results["divergence"] = r

s = Slave(fmu_path, "reads")
r = {"before_init": s.get("body.mass", "mu", "theta_0", "u")}
s.init()
r["after_init"] = s.get("body.mass", "theta_0", "trim_theta_0")
r["wrong_type"] = s.call("getReal", [s.vr["inflow_model"]])
s.fmu.freeInstance()
r["log"] = s.log
results["reads"] = r

s = Slave(fmu_path, "after")
results["new_instance_after_fatal"] = {"exit_init": s.init(), "steps": steps(s, 10)}
s.fmu.terminate()
s.fmu.freeInstance()

Path(out_path).write_text(json.dumps(results))
