"""python hostile.py FMU CONTROL_INPUTS_FMU OUT.json: hostile FMI call sequences against the
Helicopter FMU in this fresh process (no heli_fmu import: the FMU's bundled copy runs).
Each case records statuses (None = OK) and the log; the process must survive them all."""

import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from fmu_helpers import Slave  # noqa: E402

fmu_path, control_path, out_path = sys.argv[1:4]
H = 0.01
results = {}


def started(name="x"):
    s = Slave(fmu_path, name)
    assert s.init() is None
    assert s.call("doStep", 0.0, H) is None
    return s


def record(name, s, **r):
    r["log"] = s.log
    results[name] = r


# a '%' in a message that reaches the printf-style logger, and a state whose value is text
s = started("percent")
state = s.fmu.getFMUstate()
doc = json.loads(bytes(s.fmu.serializeFMUstate(state)).decode())
s.fmu.freeFMUstate(state)
doc["values"]["azimuth_step"] = "%s%s%n%n"
r = {"deserialize": s.call("deSerializeFMUstate", json.dumps(doc).encode())}
r["step_after"] = s.call("doStep", H, H)
record("percent_state", s, **r)
s.fmu.terminate()
s.fmu.freeInstance()

# deserialized states that are not this FMU's
control = Slave(control_path, "control")
control.fmu.setupExperiment(startTime=0.0)
control.fmu.enterInitializationMode()
control.fmu.exitInitializationMode()
cstate = control.fmu.getFMUstate()
foreign = bytes(control.fmu.serializeFMUstate(cstate))
control.fmu.freeFMUstate(cstate)
control.fmu.terminate()
control.fmu.freeInstance()
s = started("foreign")
r = {}
for label, blob in (("null", b"null"), ("list", b"[]"), ("dict", b"{}"),
                    ("not_json", b"\xff\x00garbage"), ("control_inputs", foreign),
                    ("huge", b" " * (2 << 20))):
    r[label] = s.call("deSerializeFMUstate", blob)
r["step_after"] = s.call("doStep", H, H)
record("foreign_states", s, **r)
s.fmu.terminate()
s.fmu.freeInstance()

# wrong-type calls: the first is Fatal (pythonfmu), the rest are refused by the loader
s = started("wrong_type")
r = {"calls": [s.call("setInteger", [s.vr["theta_0"]], [1]) for _ in range(6)]}
r["step_after"] = s.call("doStep", H, H)
s.fmu.freeInstance()
record("wrong_type_calls", s, **r)

# calls out of order or with inconsistent times
s = started("times")
r = {"jump": s.call("doStep", 0.5, H), "back": s.call("doStep", 0.0, H),
     "on_time": s.call("doStep", H, H), "huge_step": s.call("doStep", 2 * H, 1e9),
     "nan_step": s.call("doStep", 2 * H, float("nan"))}
s.fmu.terminate()
r["after_terminate"] = s.call("doStep", 2 * H, H)
s.fmu.freeInstance()
record("times", s, **r)

s = Slave(fmu_path, "setup_nan")
r = {"nan_start": s.call("setupExperiment", None, float("nan"), None),
     "stop_before_start": s.call("setupExperiment", None, 1.0, 0.5),
     "good": s.call("setupExperiment", None, 0.0, 1.0),
     "exit_before_enter": s.call("exitInitializationMode")}
s.fmu.freeInstance()
record("setup", s, **r)

# a wrong GUID: the loader refuses the instance
try:
    s = Slave(fmu_path, "guid", guid="{00000000-0000-0000-0000-000000000000}")
    results["wrong_guid"] = {"instantiated": True}
except Exception as exc:                     # fmpy raises when instantiate returns NULL
    results["wrong_guid"] = {"instantiated": False, "error": str(exc)}

# a new instance still works after all of that
s = started("after")
results["new_instance"] = {"steps": [s.call("doStep", (i + 1) * H, H) for i in range(5)],
                           "u_finite": math.isfinite(s.get("u")[0])}
s.fmu.terminate()
s.fmu.freeInstance()

Path(out_path).write_text(json.dumps(results))
