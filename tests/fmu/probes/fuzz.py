"""python fuzz.py FMU SEED N OUT.json: N random FMI call sequences (seeded) against the
Helicopter FMU in this process, mixing valid and invalid calls, values and states. The
process must survive every one; OUT.json counts the statuses seen per call."""

import json
import math
import random
import sys
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from fmu_helpers import Slave  # noqa: E402

fmu_path, seed, n_sequences, out_path = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), \
    sys.argv[4]
rng = random.Random(seed)
seen = Counter()
REALS = [0.0, 0.01, -0.02, 1e-300, 1e300, float("nan"), float("inf"), -float("inf"), 0.3]
INTS = [0, 1, 2, 3, 4, 5, -1, 2**31 - 1]


def any_real():
    return rng.choice(REALS) if rng.random() < 0.5 else rng.uniform(-1.0, 1.0)


TRACE = bool(__import__("os").environ.get("FUZZ_TRACE"))


def sequence(k: int) -> None:
    s = Slave(fmu_path, f"fuzz{k}")
    real_vrs = [v.valueReference for v in s.md.modelVariables if v.type == "Real"]
    int_vrs = [v.valueReference for v in s.md.modelVariables
               if v.type in ("Integer", "Enumeration")]
    bool_vrs = [v.valueReference for v in s.md.modelVariables if v.type == "Boolean"]
    all_vrs = real_vrs + int_vrs + bool_vrs + [10_000]
    t, states, blobs = 0.0, [], []
    # a mostly valid start, so that stepping and states get exercised
    if rng.random() < 0.9:
        seen["setupExperiment", s.call("setupExperiment", None, 0.0, None)] += 1
        if rng.random() < 0.3:
            s.call("setInteger", [s.vr["inflow_model"]], [rng.choice([1, 2, 3, 4])])
        seen["enter", s.call("enterInitializationMode")] += 1
        seen["exit", s.call("exitInitializationMode")] += 1
    for _ in range(rng.randint(3, 25)):
        op = rng.random()
        if TRACE:
            print(k, round(op, 3), t, flush=True)
        if op < 0.30:
            h = rng.choice([0.01, 0.01, 0.01, 0.0137, 1e-7, 11.0, -0.01])
            tt = t if rng.random() < 0.9 else t + rng.choice([-0.5, 0.5, float("nan")])
            st = s.call("doStep", tt, h)
            seen["doStep", st] += 1
            if st is None:
                t = tt + h
        elif op < 0.45:
            vrs = rng.sample(all_vrs, rng.randint(1, 3))
            seen["setReal", s.call("setReal", vrs, [any_real() for _ in vrs])] += 1
        elif op < 0.52:
            vrs = rng.sample(all_vrs, rng.randint(1, 2))
            seen["setInteger", s.call("setInteger", vrs, [rng.choice(INTS) for _ in vrs])] += 1
        elif op < 0.56:
            vrs = rng.sample(all_vrs, 1)
            seen["setBoolean", s.call("setBoolean", vrs, [rng.random() < 0.5])] += 1
        elif op < 0.66:
            vrs = rng.sample(real_vrs if rng.random() < 0.9 else all_vrs, rng.randint(1, 4))
            seen["getReal", s.call("getReal", vrs)] += 1
        elif op < 0.72:
            try:
                states.append(s.fmu.getFMUstate())
                seen["getFMUstate", None] += 1
                blobs.append(bytes(s.fmu.serializeFMUstate(states[-1])))
            except Exception:           # noqa: BLE001 - an error status is fine here
                seen["getFMUstate", "error"] += 1
        elif op < 0.78 and states:
            seen["setFMUstate", s.call("setFMUstate", rng.choice(states))] += 1
        elif op < 0.84:
            if blobs and rng.random() < 0.5:
                blob = bytearray(rng.choice(blobs))
                for _ in range(rng.randint(0, 4)):      # flip a few bytes
                    if blob:
                        blob[rng.randrange(len(blob))] = rng.randrange(256)
            else:
                blob = bytearray(rng.choice([b"null", b"[]", b"{}", b"%s%n", b"\x00" * 9]))
            try:
                st = s.fmu.deSerializeFMUstate(bytes(blob))
                seen["deSerialize", None] += 1
                seen["setFMUstate", s.call("setFMUstate", st)] += 1
            except Exception:           # noqa: BLE001
                seen["deSerialize", "error"] += 1
        elif op < 0.88:
            seen["reset", s.call("reset")] += 1
            t = 0.0
        elif op < 0.92:
            seen["terminate", s.call("terminate")] += 1
        elif op < 0.96:
            seen["enter", s.call("enterInitializationMode")] += 1
            seen["exit", s.call("exitInitializationMode")] += 1
        else:
            seen["setupExperiment", s.call("setupExperiment", None,
                                           rng.choice([0.0, float("nan")]), None)] += 1
    s.fmu.freeInstance()


for k in range(n_sequences):
    sequence(k)
assert math.isfinite(sum(1 for _ in seen))
Path(out_path).write_text(json.dumps({f"{c}:{st}": n for (c, st), n in seen.items()}))
