"""A seeded fuzz of sweep specs, fmu-sweep specs and hq boundary files: random mutations
of valid files (types, ranges, sizes, encodings), each loaded as ``heli-fmu`` loads it.
A case passes when the file loads (and the store it would make is of a bounded size) or
is refused with a ConfigError of one line; anything else (another exception, a message
of several lines, a case running past its time bound) is a failure.

Run by tests/sweep/test_fuzz_inputs.py in a child process with a memory limit:
``python -m tests.sweep.fuzz_inputs SEED CASES`` prints the failures as JSON."""

from __future__ import annotations

import json
import math
import random
import signal
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
#: seconds one case may take (loading a valid spec of a few hundred points takes < 0.5 s)
CASE_SECONDS = 10
#: the store an accepted spec would make, at most (bytes of its arrays)
MAX_STORE_BYTES = 2 << 30

SPECS = [
    (ROOT / "docs" / "examples" / "envelope.toml").read_text(),
    """helicopter = "bo105"
inflow = ["drees", "dynamic"]
[axes]
airspeed_kt = { start = 0.0, stop = 60.0, step = 20.0 }
density_altitude_ft = [0.0, 5000.0]
cg_x = [0.0, 0.05]
"main_rotor.twist_deg" = [-8.0]
[compute]
trim = true
power = true
eigenvalues = true
perturbation_scale = 0.05
[compute.step_response]
control = "theta_1s"
size_deg = 1.0
time = 0.5
duration = 2.0
output_interval = 0.05
azimuth_step_deg = 0.5
integrator = "rk4"
""",
    """inflow = "uniform"
[axes]
mu = [0.0, 0.1]
turn_rate_deg_s = [0.0, 5.0]
mass = { start = 4000.0, stop = 4600.0, num = 3 }
""",
]
FMU_SPECS = [
    (ROOT / "docs" / "examples" / "monte_carlo.toml").read_text(),
    """inflow = ["drees"]
samples = 3
seed = 7
duration = 1.0
comm_step = 0.05
azimuth_step_deg = 1.0
integrator = "rk4"
outputs = ["u", "w"]
[axes]
density = [1.0, 1.2]
[parameters]
"main_rotor.radius" = { uniform = [7.5, 8.5] }
[inputs]
theta_0 = [{ time = 0.2, size_deg = 0.5 }, { time = 0.6, size_deg = { normal = [0.0, 0.2] } }]
""",
]
BOUNDARIES = ["""schema = 1
[[boundary]]
metric = "roll"
level = 1
x = "bandwidth_rad_s"
y = "phase_delay_s"
kind = "region"
points = [[2.0, 0.0], [10.0, 0.0], [10.0, 0.2], [2.0, 0.2]]
applies_to = "hover"
[boundary.source]
document = "test document"
section = "1.1"
figure = "1"
[[boundary]]
metric = "heave"
level = 2
x = "T_s"
kind = "max"
limit = 5.0
[boundary.source]
document = "test document"
section = "1.2"
table = "2"
note = "a note"
"""]

#: replacement values: wrong types, edges, huge and tiny numbers, non-finite, nesting
VALUES = [True, False, "abc", "", "paper", "bo105", "\u00e9\u20ac", -1, 0, 1, 2, 3, 7,
          1000001, 10 ** 9, 10 ** 400, -(10 ** 400), 2 ** 63, 0.5, -0.5, 1e-300, 1e300,
          -1e300, 1e-9, float("nan"), float("inf"), float("-inf"), [], [1.0, 1.0],
          [0.0, 0.1], ["a"], [[1.0, 2.0]], [[1.0, 2.0], [3.0]], {}, {"start": 0.0},
          {"start": 0.0, "stop": 0.3, "num": 10 ** 9}, {"start": 0.0, "stop": 0.3,
                                                        "step": 1e-12},
          {"uniform": [1.0, 0.0]}, {"normal": [1.0, -1.0]}, {"uniform": "x"}]


class CaseTimeout(Exception):
    pass


def _alarm(_signum, _frame):
    raise CaseTimeout


# --------------------------------------------------------------- TOML writing
def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{json.dumps(k)} = {_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(type(v))


def dumps(d: dict) -> str:
    """A TOML document of a table (sub-tables as [a.b], arrays of tables as [[a]])."""
    lines: list[str] = []

    def table(t: dict, prefix: str):
        subs = []
        for k, v in t.items():
            key = json.dumps(k)
            if isinstance(v, dict) and prefix is not None and _is_section(v):
                subs.append((k, v, "table"))
            elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v) \
                    and k == "boundary":
                subs.append((k, v, "array"))
            else:
                lines.append(f"{key} = {_value(v)}")
        for k, v, kind in subs:
            name = f"{prefix}.{json.dumps(k)}" if prefix else json.dumps(k)
            if kind == "table":
                lines.append(f"[{name}]")
                table(v, name)
            else:
                for x in v:
                    lines.append(f"[[{name}]]")
                    table(x, name)
    table(d, "")
    return "\n".join(lines) + "\n"


def _is_section(v: dict) -> bool:
    return not ({"start", "stop", "num", "step", "uniform", "normal", "time",
                 "size_deg"} & set(v))


# --------------------------------------------------------------- mutations
def _paths(d, prefix=()):
    """Every (path to a value) in nested dicts and lists."""
    if isinstance(d, dict):
        for k, v in d.items():
            yield (*prefix, k)
            yield from _paths(v, (*prefix, k))
    elif isinstance(d, list):
        for i, v in enumerate(d):
            yield (*prefix, i)
            yield from _paths(v, (*prefix, i))


def _set(d, path, value):
    for p in path[:-1]:
        d = d[p]
    d[path[-1]] = value


def _get(d, path):
    for p in path:
        d = d[p]
    return d


def _delete(d, path):
    for p in path[:-1]:
        d = d[p]
    del d[path[-1]]


def mutate(rng: random.Random, text: str) -> bytes:
    """One random mutation of a valid TOML file: of its values (a table's keys, types,
    ranges, deletions, unknown keys) or of its bytes (encodings, sizes, nesting)."""
    import tomllib
    kind = rng.random()
    if kind < 0.6:
        data = tomllib.loads(text)
        for _ in range(rng.choice((1, 1, 1, 2, 3))):
            paths = list(_paths(data))
            if not paths:
                break
            path = rng.choice(paths)
            r = rng.random()
            try:
                current = _get(data, path)
                if r < 0.3 and isinstance(current, (int, float)) \
                        and not isinstance(current, bool):
                    _set(data, path, current * rng.choice((-1, 0.5, 2, 10, 1000, 1e6)))
                elif r < 0.75:
                    _set(data, path, rng.choice(VALUES))
                elif r < 0.9:
                    _delete(data, path)
                else:
                    parent = data
                    for p in path[:-1]:
                        parent = parent[p]
                    if isinstance(parent, dict):
                        parent[rng.choice(["extra", "mu", "bo\ny", "body.mass", "a.b.c"])] = \
                            rng.choice(VALUES)
            except (KeyError, IndexError, TypeError):
                pass
        try:
            return dumps(data).encode()
        except TypeError:
            return text.encode()
    raw = text.encode()
    r = rng.random()
    if r < 0.1:
        return text.encode("utf-16")
    if r < 0.2:
        pos = rng.randrange(len(raw))
        return raw[:pos] + bytes([rng.choice((0x00, 0xe9, 0xff, 0xc3, 0x80))]) + raw[pos:]
    if r < 0.3:
        return raw[:rng.randrange(len(raw))]                       # truncated
    if r < 0.4:
        return b"\xef\xbb\xbf" + raw                               # a BOM
    if r < 0.5:
        return raw + b"x = " + b"[" * 30000 + b"]" * 30000 + b"\n"   # nested too deeply
    if r < 0.6:
        return raw + b"\nhuge = 1" + b"0" * rng.choice((400, 5000)) + b"\n"
    if r < 0.7:
        return raw + b"# " + b"a" * (1 << 20) + b"\n"              # over 1 MiB
    if r < 0.8:
        line = rng.choice(raw.splitlines(keepends=True) or [b""])
        return raw + line * rng.choice((2, 50))                    # repeated keys
    if r < 0.9:
        return b""
    return raw.replace(b"=", b"", 1)


# --------------------------------------------------------------- loading
def store_bytes(spec) -> int:
    from heli_fmu.sweep.variables import extra_coords, sample_only, variables
    extra = {n: len(c[0]) for n, c in extra_coords(spec).items()}
    grid = math.prod(spec.shape)
    fixed = sample_only(spec)
    total = 0
    for name, v in variables(spec).items():
        n = spec.samples if name in fixed else grid * math.prod(extra[d] for d in v.dims)
        total += 8 * n
    return total


def load(kind: str, path: Path) -> None:
    from heli_fmu.hq.boundaries import load_boundaries
    from heli_fmu.sweep.spec import load_fmu_spec, load_spec
    if kind == "boundaries":
        load_boundaries(path)
        return
    spec = load_spec(path) if kind == "sweep" else load_fmu_spec(path)
    size = store_bytes(spec)
    if size > MAX_STORE_BYTES:
        raise AssertionError(f"accepted a spec whose store is {size} bytes")


def run(seed: int, cases: int) -> dict:
    from heli_fmu.data.config import ConfigError
    # imported before the time bounds start (a slow first import is not a hang)
    import heli_fmu.hq.boundaries  # noqa: F401
    import heli_fmu.sweep.spec  # noqa: F401
    import heli_fmu.sweep.variables  # noqa: F401
    rng = random.Random(seed)
    sources = [("sweep", s) for s in SPECS] + [("fmu-sweep", s) for s in FMU_SPECS] \
        + [("boundaries", b) for b in BOUNDARIES]
    weights = [2] * len(SPECS) + [2] * len(FMU_SPECS) + [4] * len(BOUNDARIES)
    failures, counts = [], {"loaded": 0, "refused": 0}
    old = signal.signal(signal.SIGALRM, _alarm)
    slowest = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        for case in range(cases):
            kind, text = rng.choices(sources, weights)[0]
            data = mutate(rng, text)
            path = Path(tmp) / f"case{case}.toml"
            path.write_bytes(data)
            t0 = time.monotonic()
            signal.alarm(CASE_SECONDS)
            try:
                load(kind, path)
                counts["loaded"] += 1
            except ConfigError as exc:
                counts["refused"] += 1
                if "\n" in str(exc) or not str(exc):
                    failures.append({"case": case, "kind": kind, "error": "ConfigError",
                                     "message": str(exc)[:300], "file": data[:300].decode(
                                         "utf-8", "replace")})
            except CaseTimeout:
                failures.append({"case": case, "kind": kind, "error": "timeout",
                                 "file": data[:300].decode("utf-8", "replace")})
            except BaseException as exc:  # noqa: BLE001 - every other one is the finding
                failures.append({"case": case, "kind": kind, "error": type(exc).__name__,
                                 "message": str(exc)[:300],
                                 "file": data[:300].decode("utf-8", "replace")})
            finally:
                signal.alarm(0)
            slowest = max(slowest, time.monotonic() - t0)
            path.unlink()
    signal.signal(signal.SIGALRM, old)
    return {"failures": failures, "counts": counts, "slowest_s": slowest}


if __name__ == "__main__":
    print(json.dumps(run(int(sys.argv[1]), int(sys.argv[2]))))
