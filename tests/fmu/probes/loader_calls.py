"""python loader_calls.py FMU OUT.json: FMI calls the loader guards, against the Helicopter
FMU in this fresh process (no heli_fmu import: the FMU's bundled copy runs). Each case
records statuses (None = OK) and the log as [status, category, message]; the process
must survive them all."""

import ctypes
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from fmu_helpers import Slave  # noqa: E402

fmu_path, out_path = sys.argv[1:3]
H = 0.01
results = {}


def slave(name):
    return Slave(fmu_path, name)


def record(name, s, **r):
    r["log"] = [[st, cat, m] for (st, m), (_, cat) in zip(s.log, s.categories)]
    results[name] = r


# a state serialized into a buffer shorter than fmi2SerializedFMUstateSize
s = slave("serialize")
assert s.init() is None and s.call("doStep", 0.0, H) is None
state = s.fmu.getFMUstate()
size = ctypes.c_size_t()
s.fmu.fmi2SerializedFMUstateSize(s.fmu.component, state, ctypes.byref(size))
r = {"size": size.value}
for label, n in (("half", size.value // 2), ("one_short", size.value - 1),
                 ("exact", size.value), ("larger", size.value + 100)):
    buf = (ctypes.c_char * (n or 1))(*([b"\x00"] * (n or 1)))
    try:
        s.fmu.fmi2SerializeFMUstate(s.fmu.component, state, buf, n)
        r[label] = None
    except Exception as exc:          # fmpy's FMICallException: the status
        r[label] = getattr(exc, "status", repr(exc))
    if label in ("exact", "larger"):
        r[label + "_bytes"] = bytes(buf)[:size.value].decode("utf-8", "replace")
        r[label + "_tail"] = list(bytes(buf)[size.value:])
s.fmu.freeFMUstate(state)
r["step_after"] = s.call("doStep", H, H)
record("serialize", s, **r)
s.fmu.terminate()
s.fmu.freeInstance()

# strings that are not UTF-8, and a NULL one
s = slave("strings")
vr = s.vr["helicopter"]
arr = (ctypes.c_uint * 1)(vr)
r = {}
for label, raw in (("latin1", b"bo\xe9105"), ("lone_continuation", b"\x80"),
                   ("surrogate", b"\xed\xa0\x80"), ("overlong", b"\xc0\xaf"),
                   ("null", None)):
    vals = (ctypes.c_char_p * 1)(raw)
    try:
        s.fmu.fmi2SetString(s.fmu.component, arr, 1, vals)
        r[label] = None
    except Exception as exc:
        r[label] = getattr(exc, "status", repr(exc))
r["utf8"] = s.call("setString", [vr], ["bo105"])
try:
    got = s.fmu.getString([vr])[0]
    r["read_back"] = got.decode() if isinstance(got, bytes) else got
except Exception as exc:
    r["read_back"] = getattr(exc, "status", repr(exc))
record("strings", s, **r)
s.fmu.freeInstance()

# '#' in a message: an unknown helicopter named with one (logged when set, Fatal at
# fmi2ExitInitializationMode)
s = slave("hash")
r = {"set": s.call("setString", [s.vr["helicopter"]], ["bo#106"])}
s.fmu.setupExperiment(startTime=0.0)
s.fmu.enterInitializationMode()
r["exit_init"] = s.call("exitInitializationMode")
record("hash", s, **r)
s.fmu.freeInstance()

# a Fatal from pythonfmu (a wrong-type call), then a call the loader refuses
s = slave("fatal")
assert s.init() is None
r = {"fatal": s.call("setInteger", [s.vr["theta_0"]], [1]),
     "after": s.call("doStep", 0.0, H)}
record("fatal", s, **r)
s.fmu.freeInstance()

Path(out_path).write_text(json.dumps(results, indent=1))
