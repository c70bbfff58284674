"""Sweep specifications: a TOML file read, checked and expanded into grid points before any
work starts. A bad key, an empty axis or a value out of range is a ``SpecError`` (one
line, naming the key; ``heli-fmu`` exits with status 2).

    helicopter = "paper"              # the shipped helicopter, or a TOML file (relative
                                      # to the spec's folder)
    inflow = ["drees", "dynamic"]
    [axes]                            # one dimension each, in this order
    mu = [0.0, 0.1, 0.2, 0.3]         # or { start = 0.0, stop = 0.3, num = 4 }
    turn_rate_deg_s = [0.0, 10.0]
    "body.mass" = [2000.0, 2200.0]    # any helicopter parameter by its dotted name (SI),
                                      # an angle as "<name>_deg"
    [compute]
    trim = true
    power = true
    eigenvalues = true
    [compute.step_response]           # optional: a non-linear step from trim
    control = "theta_0"
    size_deg = 1.0

Axis names (the value's unit is the axis' unit; SI inside):

* ``mu`` advance ratio, or ``airspeed_kt`` (knots, converted with the point's Omega R);
* ``turn_rate_deg_s`` steady coordinated turn rate (+ right);
* ``mass`` (kg, ``body.mass``);
* ``cg_x`` (m): the CG moved forward by this distance from the file's CG; every position
  measured from the CG (main and tail rotor hubs, stabilisers) moves aft by it; the
  inertias are kept;
* ``density`` (kg/m3, ``atmosphere.density``), or ``density_altitude`` (m) /
  ``density_altitude_ft`` (ft), through the ISA troposphere;
* any dotted helicopter parameter (``config.PARAMETER_INFO``).

``fmu-sweep`` specs use the same axes and add a Monte Carlo set (see ``FMUSpec``).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..physics import conventions as C
from ..physics.conventions import KNOT
from ..physics.inflow.registry import by_name
from ..data.config import (PARAMETER_INFO, SHIPPED, ConfigError, Helicopter, helicopter_names,
                           load_helicopter, one_line, parse_toml, read_text_file)
from ..solvers.trim import FlightCondition

FOOT = 0.3048                     # m
#: ISA troposphere (ICAO Doc 7488): sea-level density, lapse rate, exponent g/(R L) - 1
ISA_RHO0, ISA_T0, ISA_LAPSE, ISA_EXPONENT = 1.225, 288.15, 0.0065, 4.25588
DENSITY_ALTITUDE_RANGE = (-1000.0, 11000.0)   # m
MAX_POINTS = 1_000_000


class SpecError(ConfigError):
    """A sweep specification is malformed; the message names the key. It is one line:
    a character that is not printable (a newline in a quoted TOML key) is escaped."""

    def __init__(self, message: str):
        super().__init__(one_line(message))


@dataclass(frozen=True)
class AxisInfo:
    unit: str
    description: str
    parameter: str | None = None       # the dotted parameter it sets, if any


AXES: dict[str, AxisInfo] = {
    "mu": AxisInfo("1", "advance ratio V / (Omega R)"),
    "airspeed_kt": AxisInfo("kt", "airspeed, level flight, no sideslip"),
    "turn_rate_deg_s": AxisInfo("deg/s", "steady coordinated turn rate (+ right)"),
    "mass": AxisInfo("kg", "helicopter mass", "body.mass"),
    "cg_x": AxisInfo("m", "CG moved forward from the helicopter file's CG"),
    "density": AxisInfo("kg/m3", "air density", "atmosphere.density"),
    "density_altitude": AxisInfo("m", "density altitude (ISA troposphere)",
                                 "atmosphere.density"),
    "density_altitude_ft": AxisInfo("ft", "density altitude (ISA troposphere)",
                                    "atmosphere.density"),
}
SPEED_AXES = ("mu", "airspeed_kt")
#: positions from the CG that a CG shift moves (x components)
CG_X_PARAMETERS = ("main_rotor.hub_x", "tail_rotor.hub_x", "horizontal_stabiliser.x",
                   "vertical_stabiliser.x")


def isa_density(altitude: float) -> float:
    """Air density (kg/m3) at a density altitude (m), ISA troposphere."""
    return ISA_RHO0 * (1.0 - ISA_LAPSE * altitude / ISA_T0) ** ISA_EXPONENT


def parameter_of(name: str) -> tuple[str, bool] | None:
    """(dotted parameter, value in degrees) for a parameter axis name, else None."""
    if name in PARAMETER_INFO:
        return name, False
    if name.endswith("_deg") and name[:-4] in PARAMETER_INFO \
            and PARAMETER_INFO[name[:-4]]["angle"]:
        return name[:-4], True
    return None


def axis_info(name: str) -> AxisInfo:
    if name in AXES:
        return AXES[name]
    p = parameter_of(name)
    if p is None:
        raise KeyError(name)
    info = PARAMETER_INFO[p[0]]
    return AxisInfo("deg" if p[1] else info["unit"], info["description"], p[0])


def valid_axis_names() -> str:
    angles = [f"{k}_deg" for k, v in PARAMETER_INFO.items() if v["angle"]]
    return ", ".join([*AXES, "or a helicopter parameter (" + ", ".join(
        [*PARAMETER_INFO, *angles]) + ")"])


# ----------------------------------------------------------------- reading
def _flatten(table: dict, prefix: str = "") -> dict[str, Any]:
    """TOML [axes] with unquoted dotted keys arrive nested: main_rotor.radius = [...]."""
    out = {}
    for k, v in table.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict) and not ({"start", "stop"} & set(v)) \
                and not ({"uniform", "normal"} & set(v)):
            out.update(_flatten(v, key + "."))
        else:
            out[key] = v
    return out


def _number(key: str, v) -> float:
    try:
        ok = not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(v)
    except OverflowError:         # an integer beyond the float range (1 and 400 zeros)
        ok = False
    if not ok:
        raise SpecError(f"{key}: expected a finite number, got {_shown(v)}")
    return float(v)


def _shown(v) -> str:
    """A value for a message: at most 60 characters of its repr."""
    text = repr(v) if not isinstance(v, int) or v.bit_length() < 200 else "a huge integer"
    return text if len(text) <= 60 else text[:57] + "..."


def _axis_values(key: str, raw) -> tuple[float, ...]:
    if isinstance(raw, dict):
        unknown = set(raw) - {"start", "stop", "num", "step"}
        if unknown:
            raise SpecError(f"{key}: unknown key(s) {sorted(unknown)}; a range has start, "
                            f"stop and num or step")
        if "start" not in raw or "stop" not in raw or ("num" in raw) == ("step" in raw):
            raise SpecError(f"{key}: a range needs start, stop and one of num, step")
        a, b = _number(f"{key}.start", raw["start"]), _number(f"{key}.stop", raw["stop"])
        if "num" in raw:
            n = raw["num"]
            if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_POINTS:
                raise SpecError(f"{key}.num: expected a whole number from 1 to {MAX_POINTS}, "
                                f"got {_shown(n)}")
            values = np.linspace(a, b, n)
        else:
            h = _number(f"{key}.step", raw["step"])
            if h <= 0:
                raise SpecError(f"{key}.step: expected a positive step, got {h!r}")
            count = (b - a) / h + 1
            if not count <= MAX_POINTS:            # also inf: a step below the float range
                raise SpecError(f"{key}.step: {h!r} from {a!r} to {b!r} is {count:.3g} "
                                f"points, more than the limit of {MAX_POINTS}")
            values = a + h * np.arange(int(math.floor((b - a) / h + 1e-9)) + 1)
        values = [float(x) for x in values]
    elif isinstance(raw, list):
        values = [_number(f"{key}[{i}]", x) for i, x in enumerate(raw)]
    else:
        values = [_number(key, raw)]
    if not values:
        raise SpecError(f"{key}: empty axis")
    if len(set(values)) != len(values):
        raise SpecError(f"{key}: repeated value(s) {sorted({x for x in values if values.count(x) > 1})}")
    return tuple(values)


def _check_keys(table: dict, valid, where: str) -> None:
    unknown = [k for k in table if k not in valid]
    if unknown:
        raise SpecError(f"{where}{unknown[0]}: unknown key; valid: {', '.join(valid)}")


def _bool(key: str, v) -> bool:
    if not isinstance(v, bool):
        raise SpecError(f"{key}: expected true or false, got {v!r}")
    return v


def _load_toml(path: str | Path) -> tuple[dict, str]:
    """The spec's table and text; read as helicopter files are (config.read_text_file:
    a regular file of at most 1 MiB, UTF-8)."""
    text = read_text_file(path, "spec", SpecError)
    return parse_toml(text, path, SpecError), text


def _helicopter(raw, base_dir: Path) -> tuple[str, Helicopter]:
    names = ", ".join(helicopter_names())
    if not isinstance(raw, str) or not raw or "\0" in raw:
        raise SpecError(f"helicopter: expected a shipped helicopter ({names}) or a file "
                        f"name, got {_shown(raw)}")
    if raw in SHIPPED:
        try:
            return raw, load_helicopter(raw)
        except ConfigError as exc:
            raise SpecError(f"helicopter: {exc}") from None
    path = Path(raw) if Path(raw).is_absolute() else base_dir / raw
    if not path.exists():
        raise SpecError(f"helicopter: {raw!r:.80} is not a shipped helicopter ({names}) and "
                        f"there is no file {str(path)!r:.200}")
    try:
        return raw, load_helicopter(path)
    except ConfigError as exc:
        raise SpecError(f"helicopter: {exc}") from None


def _inflows(raw) -> tuple[str, ...]:
    names = [raw] if isinstance(raw, str) else raw
    if not isinstance(names, list) or not names:
        raise SpecError("inflow: expected an inflow model name or a non-empty list")
    out = []
    for i, n in enumerate(names):
        try:
            out.append(by_name(str(n)).name)
        except ValueError as exc:
            raise SpecError(f"inflow[{i}]: {exc}") from None
    if len(set(out)) != len(out):
        raise SpecError(f"inflow: repeated model in {out}")
    return tuple(out)


# --------------------------------------------------------------- points
@dataclass(frozen=True)
class Point:
    """One grid point resolved to SI: flight condition and helicopter parameters."""

    index: tuple[int, ...]           # (inflow index, axis indices...)
    inflow: str
    mu: float
    turn_rate: float                 # rad/s
    parameters: dict                 # dotted name -> SI value (only those changed)


def _resolve(names, values, heli: Helicopter, where: str = "axes.") -> dict:
    """Flight condition and parameters of one combination of axis values (SI); raises
    SpecError naming the axis whose value is out of range."""
    params: dict[str, float] = {}
    airspeed = mu = None
    turn_rate = 0.0
    for name, v in zip(names, values):
        key = f"{where}{name}"
        if name == "mu":
            _condition(key, mu=v)
            mu = v
        elif name == "airspeed_kt":
            if v < 0:
                raise SpecError(f"{key}: airspeed must be >= 0 kt, got {v!r}")
            airspeed = v * KNOT
        elif name == "turn_rate_deg_s":
            turn_rate = math.radians(v)
            _condition(key, turn_rate=turn_rate)
        elif name in ("density_altitude", "density_altitude_ft"):
            h = v * (FOOT if name.endswith("_ft") else 1.0)
            lo, hi = DENSITY_ALTITUDE_RANGE
            if not lo <= h <= hi:
                raise SpecError(f"{key}: density altitude must be within {lo:g} to {hi:g} m "
                                f"(ISA troposphere), got {v!r}")
            params["atmosphere.density"] = isa_density(h)
        elif name == "cg_x":
            continue                 # applied after the parameters, below
        else:
            pname, deg = parameter_of(name) or (AXES[name].parameter, False)
            params[pname] = math.radians(v) if deg else v
    for name, v in zip(names, values):
        if name == "cg_x":
            for p in CG_X_PARAMETERS:
                params[p] = params.get(p, getattr_dotted(heli, p)) - v
    try:
        h = heli.replace(params) if params else heli
    except ConfigError as exc:
        bad = [n for n in names if _sets(n, str(exc))]
        raise SpecError(f"{where}{bad[0] if bad else ','.join(names)}: {exc}") from None
    tip_speed = h.main_rotor.tip_speed
    if airspeed is not None:
        mu = airspeed / tip_speed
        _condition(f"{where}airspeed_kt", f"{airspeed / KNOT:g} kt: ", mu=mu)
    return {"mu": 0.0 if mu is None else mu, "turn_rate": turn_rate, "parameters": params}


def _condition(key: str, prefix: str = "", **kw) -> None:
    """The flight condition's own range check (trim.FlightCondition), naming the key."""
    try:
        FlightCondition(**kw)
    except ValueError as exc:
        raise SpecError(f"{key}: {prefix}{exc}") from None


def getattr_dotted(heli: Helicopter, name: str) -> float:
    section, field_name = name.split(".", 1)
    return getattr(getattr(heli, section), field_name)


def _sets(axis: str, message: str) -> bool:
    """Does the parameter error message concern what this axis sets?"""
    p = parameter_of(axis)
    targets = [p[0]] if p else ([AXES[axis].parameter] if axis in AXES and AXES[axis].parameter
                                else list(CG_X_PARAMETERS) if axis == "cg_x" else [])
    return any(t and t in message for t in targets)


def _check_axis_names(axes: dict, where: str = "axes.") -> None:
    sets: dict[str, str] = {}
    for name in axes:
        try:
            info = axis_info(name)
        except KeyError:
            raise SpecError(f"{where}{name}: unknown axis or parameter name; valid: "
                            f"{valid_axis_names()}") from None
        target = info.parameter or ("speed" if name in SPEED_AXES else name)
        if target in sets:
            raise SpecError(f"{where}{name}: sets the same quantity ({target}) as "
                            f"{where}{sets[target]}")
        sets[target] = name


# --------------------------------------------------------------- the spec
@dataclass
class SweepSpec:
    """A native sweep: helicopter, inflow models, axes (in order) and what to compute."""

    helicopter_name: str
    helicopter: Helicopter
    inflows: tuple[str, ...]
    axes: dict[str, tuple[float, ...]]
    trim: bool = True
    power: bool = True
    eigenvalues: bool = False
    perturbation_scale: float = 0.1
    step_response: dict | None = None
    text: str = ""
    kind: str = "sweep"
    resolved: dict = field(default_factory=dict, repr=False)   # axis index tuple -> dict
    point_list: list | None = field(default=None, repr=False)   # FMU runs, once resolved

    @property
    def dims(self) -> tuple[str, ...]:
        return ("inflow", *self.axes)

    @property
    def shape(self) -> tuple[int, ...]:
        return (len(self.inflows), *(len(v) for v in self.axes.values()))

    @property
    def size(self) -> int:
        return int(np.prod(self.shape))

    @property
    def speed_axis(self) -> str | None:
        return next((a for a in self.axes if a in SPEED_AXES), None)

    def digest(self) -> str:
        """What identifies the sweep for resuming: everything but comments and layout."""
        return hashlib.sha256(json.dumps(self.canonical(), sort_keys=True).encode()).hexdigest()

    def canonical(self) -> dict:
        return {"kind": self.kind, "helicopter": self.helicopter.parameters(),
                "inflow": list(self.inflows), "axes": {k: list(v) for k, v in self.axes.items()},
                "trim": self.trim, "power": self.power, "eigenvalues": self.eigenvalues,
                "perturbation_scale": self.perturbation_scale,
                "step_response": self.step_response}

    def points(self) -> list[Point]:
        """Every grid point, in the order of the flat index (C order over dims)."""
        out = []
        for idx in itertools.product(*(range(n) for n in self.shape)):
            r = self.resolved[idx[1:]]
            out.append(Point(idx, self.inflows[idx[0]], r["mu"], r["turn_rate"],
                             r["parameters"]))
        return out

    def resolve_all(self) -> None:
        names = list(self.axes)
        if self.size > MAX_POINTS:
            raise SpecError(f"axes: {self.size} points is more than {MAX_POINTS}")
        for idx in itertools.product(*(range(len(v)) for v in self.axes.values())):
            values = [self.axes[n][i] for n, i in zip(names, idx)]
            self.resolved[idx] = _resolve(names, values, self.helicopter)


STEP_DEFAULTS = {"control": "theta_0", "size_deg": 1.0, "time": 0.5, "duration": 2.0,
                 "output_interval": 0.05, "azimuth_step_deg": 0.5, "integrator": "rk4"}


def _step_response(raw) -> dict:
    where = "compute.step_response."
    if not isinstance(raw, dict):
        raise SpecError("compute.step_response: expected a table")
    _check_keys(raw, STEP_DEFAULTS, where)
    s = dict(STEP_DEFAULTS, **raw)
    if s["control"] not in C.CONTROLS:
        raise SpecError(f"{where}control: expected one of {', '.join(C.CONTROLS)}, "
                        f"got {s['control']!r}")
    if s["integrator"] not in C.INTEGRATORS:
        raise SpecError(f"{where}integrator: expected one of {', '.join(C.INTEGRATORS)}")
    for k in ("size_deg", "time", "duration", "output_interval", "azimuth_step_deg"):
        s[k] = _number(where + k, s[k])
    if abs(s["size_deg"]) > 20.0:
        raise SpecError(f"{where}size_deg: expected at most 20 deg, got {s['size_deg']!r}")
    if s["duration"] <= 0 or s["duration"] > 600:
        raise SpecError(f"{where}duration: expected 0 < duration <= 600 s")
    if not 0 <= s["time"] < s["duration"]:
        raise SpecError(f"{where}time: expected 0 <= time < duration")
    if not 0 < s["output_interval"] <= s["duration"]:
        raise SpecError(f"{where}output_interval: expected 0 < interval <= duration")
    _run_size(where + "output_interval", s["duration"], s["output_interval"])
    _azimuth_step(s["azimuth_step_deg"], where)
    return s


def _run_size(key: str, duration: float, interval: float) -> None:
    """simulate.check_run_size (the row limit of simulate and fmu-run) for one run."""
    from ..solvers.simulate import check_run_size
    try:
        check_run_size(duration, interval, key.rsplit(".", 1)[-1])
    except ValueError as exc:
        raise SpecError(f"{key}: {exc}") from None


def _store_rows(key: str, points: int, rows: int, what: str) -> None:
    """The rows of the time series of a whole sweep (points x rows per point), against
    the same limit as one run's (simulate.MAX_OUTPUT_ROWS): they are held in memory."""
    from ..solvers.simulate import MAX_OUTPUT_ROWS
    if points * rows > MAX_OUTPUT_ROWS:
        raise SpecError(f"{key}: {points} {what} x {rows} rows is {points * rows:.3g} rows, "
                        f"more than the limit of {MAX_OUTPUT_ROWS} rows: give fewer points, "
                        f"a shorter duration or a longer interval")


def _azimuth_step(value, where: str = "") -> float:
    """simulate.check_azimuth_step, as a SpecError naming the key."""
    from ..solvers.simulate import MAX_AZIMUTH_STEP_DEG, MIN_AZIMUTH_STEP_DEG, check_azimuth_step
    try:
        return check_azimuth_step(value)
    except ValueError:
        raise SpecError(f"{where}azimuth_step_deg: expected {MIN_AZIMUTH_STEP_DEG} to "
                        f"{MAX_AZIMUTH_STEP_DEG} deg, got {value!r}") from None


def step_times(step: dict) -> np.ndarray:
    """Output times of the step response (s), as simulate() records them."""
    n = int(round(step["duration"] / step["output_interval"]))
    return np.arange(n + 1) * step["output_interval"]


TOP_KEYS = ("helicopter", "inflow", "axes", "compute")
COMPUTE_KEYS = ("trim", "power", "eigenvalues", "perturbation_scale", "step_response")


def load_spec(path: str | Path) -> SweepSpec:
    """Read and check a sweep spec; every grid point is resolved (and its parameters
    validated) here, before any work."""
    data, text = _load_toml(path)
    _check_keys(data, TOP_KEYS, "")
    spec = _common(data, Path(path).resolve().parent, text)
    comp = data.get("compute", {})
    if not isinstance(comp, dict):
        raise SpecError("compute: expected a table")
    _check_keys(comp, COMPUTE_KEYS, "compute.")
    spec.trim = _bool("compute.trim", comp.get("trim", True))
    spec.power = _bool("compute.power", comp.get("power", True))
    spec.eigenvalues = _bool("compute.eigenvalues", comp.get("eigenvalues", False))
    ps = _number("compute.perturbation_scale", comp.get("perturbation_scale", 0.1))
    from ..solvers.linearize import check_perturbation_scale
    try:
        check_perturbation_scale(ps)
    except ValueError as exc:
        raise SpecError(f"compute.perturbation_scale: {exc}") from None
    spec.perturbation_scale = ps
    if "step_response" in comp:
        spec.step_response = _step_response(comp["step_response"])
        _store_rows("compute.step_response.duration", spec.size,
                    len(step_times(spec.step_response)), "points")
    if not spec.trim:
        raise SpecError("compute.trim: every output starts from the trim; it must be true")
    _check_each_value(spec)
    spec.resolve_all()
    return spec


def _common(data: dict, base_dir: Path, text: str) -> SweepSpec:
    name, heli = _helicopter(data.get("helicopter", "paper"), base_dir)
    if "inflow" not in data:
        raise SpecError("inflow: missing (e.g. inflow = [\"drees\", \"dynamic\"])")
    inflows = _inflows(data["inflow"])
    raw_axes = data.get("axes", {})
    if not isinstance(raw_axes, dict):
        raise SpecError("axes: expected a table")
    axes = _flatten(raw_axes)
    _check_axis_names(axes)
    values = {k: _axis_values(f"axes.{k}", v) for k, v in axes.items()}
    size = len(inflows) * math.prod(len(v) for v in values.values())
    if size > MAX_POINTS:
        raise SpecError(f"axes: {size} points is more than the limit of {MAX_POINTS}")
    return SweepSpec(name, heli, inflows, values, text=text)


def _check_each_value(spec: SweepSpec) -> None:
    """Each axis value alone (before the combinations): the error names its axis."""
    for k, values in spec.axes.items():
        for v in values:
            _resolve([k], [v], spec.helicopter)


# ------------------------------------------------------------ FMU sweeps
@dataclass(frozen=True)
class Distribution:
    kind: str                     # "uniform" (low, high) or "normal" (mean, sd)
    a: float
    b: float

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        if self.kind == "uniform":
            return rng.uniform(self.a, self.b, n)
        return rng.normal(self.a, self.b, n)


def _distribution(key: str, raw) -> Distribution | float:
    if not isinstance(raw, dict):
        return _number(key, raw)
    if len(raw) != 1 or next(iter(raw)) not in ("uniform", "normal"):
        raise SpecError(f"{key}: expected a number, {{ uniform = [low, high] }} or "
                        f"{{ normal = [mean, standard deviation] }}")
    kind, pair = next(iter(raw.items()))
    if not isinstance(pair, list) or len(pair) != 2:
        raise SpecError(f"{key}.{kind}: expected two numbers")
    a, b = (_number(f"{key}.{kind}", x) for x in pair)
    if kind == "uniform" and not a < b:
        raise SpecError(f"{key}.uniform: expected low < high, got {pair}")
    if kind == "normal" and not b > 0:
        raise SpecError(f"{key}.normal: expected a positive standard deviation, got {b!r}")
    return Distribution(kind, a, b)


@dataclass
class FMUSpec(SweepSpec):
    """An FMU sweep: the grid of ``SweepSpec`` times ``samples`` Monte Carlo draws of the
    [parameters] (same names as the axes) and of the [inputs] step sizes, from ``seed``.

    Draw order (fixed, so a seed gives the same set on any cluster): for each
    [parameters] key and then each random input step size, in the file's order, all
    ``samples`` values at once from ``numpy.random.default_rng(seed)``. Sample k has the
    same draws at every grid point and inflow model (common random numbers)."""

    samples: int = 1
    seed: int = 0
    duration: float = 2.0
    comm_step: float = 0.01
    azimuth_step_deg: float = 0.5
    integrator: str = "rk4"
    outputs: tuple[str, ...] = C.BODY_STATES
    parameters: dict = field(default_factory=dict)    # axis name -> Distribution | float
    steps: list = field(default_factory=list)          # [control, size (rad) | Distribution, time]
    draws: dict = field(default_factory=dict)          # name -> (samples,) values, spec units
    kind: str = "fmu-sweep"

    @property
    def dims(self) -> tuple[str, ...]:
        return ("inflow", *self.axes, "sample")

    @property
    def shape(self) -> tuple[int, ...]:
        return (len(self.inflows), *(len(v) for v in self.axes.values()), self.samples)

    def canonical(self) -> dict:
        return {"kind": self.kind, "helicopter": self.helicopter.parameters(),
                "inflow": list(self.inflows), "axes": {k: list(v) for k, v in self.axes.items()},
                "samples": self.samples, "seed": self.seed, "duration": self.duration,
                "comm_step": self.comm_step, "azimuth_step_deg": self.azimuth_step_deg,
                "integrator": self.integrator, "outputs": list(self.outputs),
                "parameters": {k: repr(v) for k, v in self.parameters.items()},
                "steps": [[c, repr(s), t] for c, s, t in self.steps]}

    def step_name(self, i: int) -> str:
        control = self.steps[i][0]
        same = [j for j, s in enumerate(self.steps) if s[0] == control]
        return f"step_{control}" if len(same) == 1 else f"step_{control}_{same.index(i) + 1}"

    def points(self) -> list[Point]:
        """Every run (grid point and sample), in the order of the flat index; resolved
        (and so checked) once, when the spec is loaded."""
        if self.point_list is not None:
            return self.point_list
        out = []
        names = list(self.axes) + list(self.parameters)
        for idx in itertools.product(*(range(n) for n in self.shape)):
            k = idx[-1]
            values = [self.axes[n][i] for n, i in zip(self.axes, idx[1:-1])]
            values += [float(self.draws[n][k]) for n in self.parameters]
            r = _resolve(names, values, self.helicopter, where="parameters.")
            out.append(Point(idx, self.inflows[idx[0]], r["mu"], r["turn_rate"],
                             r["parameters"]))
        self.point_list = out
        return out

    def step_sizes(self, k: int) -> list[list]:
        """[[control, size rad, time s], ...] of sample k."""
        return [[c, math.radians(self.draws[self.step_name(i)][k]
                                 if isinstance(s, Distribution) else s), t]
                for i, (c, s, t) in enumerate(self.steps)]


FMU_TOP_KEYS = ("helicopter", "inflow", "axes", "parameters", "inputs", "samples", "seed",
                "duration", "comm_step", "azimuth_step_deg", "integrator", "outputs")


def load_fmu_spec(path: str | Path) -> FMUSpec:
    """Read and check an fmu-sweep spec, draw its Monte Carlo set and check the drawn
    grid (helicopter parameters in range) before any work."""
    from ..fmu import interface as I
    data, text = _load_toml(path)
    _check_keys(data, FMU_TOP_KEYS, "")
    base = _common(data, Path(path).resolve().parent, text)
    spec = FMUSpec(**{k: getattr(base, k) for k in ("helicopter_name", "helicopter",
                                                    "inflows", "axes", "text")})
    n = data.get("samples", 1)
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_POINTS:
        raise SpecError(f"samples: expected a whole number from 1 to {MAX_POINTS}, "
                        f"got {_shown(n)}")
    seed = data.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2 ** 64:
        raise SpecError(f"seed: expected a whole number from 0 to 2**64 - 1, got "
                        f"{_shown(seed)}")
    spec.samples, spec.seed = n, seed
    if spec.size > MAX_POINTS:
        raise SpecError(f"samples: {spec.size} runs is more than {MAX_POINTS}")
    spec.duration = _number("duration", data.get("duration", 2.0))
    spec.comm_step = _number("comm_step", data.get("comm_step", 0.01))
    if not 0 < spec.duration <= 3600:
        raise SpecError(f"duration: expected 0 < duration <= 3600 s, got {spec.duration!r}")
    if not I.MIN_COMMUNICATION_STEP <= spec.comm_step <= I.MAX_COMMUNICATION_STEP:
        raise SpecError(f"comm_step: expected {I.MIN_COMMUNICATION_STEP:g} to "
                        f"{I.MAX_COMMUNICATION_STEP:g} s, got {spec.comm_step!r}")
    if not spec.comm_step <= spec.duration:
        raise SpecError(f"comm_step: expected 0 < comm_step <= duration, got {spec.comm_step!r}")
    _run_size("comm_step", spec.duration, spec.comm_step)
    _store_rows("duration", spec.size, int(round(spec.duration / spec.comm_step)) + 1, "runs")
    spec.azimuth_step_deg = _number("azimuth_step_deg", data.get("azimuth_step_deg", 0.5))
    _azimuth_step(spec.azimuth_step_deg)
    spec.integrator = data.get("integrator", "rk4")
    if spec.integrator not in C.INTEGRATORS:
        raise SpecError(f"integrator: expected one of {', '.join(C.INTEGRATORS)}, "
                        f"got {spec.integrator!r}")
    outputs = data.get("outputs", list(C.BODY_STATES))
    if not isinstance(outputs, list) or not outputs:
        raise SpecError("outputs: expected a non-empty list of FMU output names")
    for i, o in enumerate(outputs):
        if o not in I.OUTPUTS:
            raise SpecError(f"outputs[{i}]: {o!r} is not an FMU output; valid: "
                            f"{', '.join(I.OUTPUTS)}")
    spec.outputs = tuple(outputs)
    if not isinstance(data.get("parameters", {}), dict):
        raise SpecError("parameters: expected a table")
    params = _flatten(data.get("parameters", {}))
    _check_axis_names(params, "parameters.")
    both = set(params) & set(spec.axes)
    if both:
        raise SpecError(f"parameters.{sorted(both)[0]}: also an axis")
    _check_axis_names({**spec.axes, **params}, "parameters.")
    spec.parameters = {k: _distribution(f"parameters.{k}", v) for k, v in params.items()}
    spec.steps = _fmu_steps(data.get("inputs", {}))
    _check_each_value(spec)
    _draw(spec)
    spec.resolve_all()
    for k in range(spec.samples):            # the drawn set, alone (its errors name it)
        values = [float(spec.draws[p][k]) for p in spec.parameters]
        _resolve(list(spec.parameters), values, spec.helicopter, where="parameters.")
    spec.points()                            # every run, with the axes
    return spec


def _fmu_steps(raw) -> list:
    if not isinstance(raw, dict):
        raise SpecError("inputs: expected a table of control = { time, size_deg }")
    steps = []
    for control, tables in raw.items():
        if control not in C.CONTROLS:
            raise SpecError(f"inputs.{control}: unknown control; valid: {', '.join(C.CONTROLS)}")
        for j, t in enumerate(tables if isinstance(tables, list) else [tables]):
            key = f"inputs.{control}" + (f"[{j}]" if isinstance(tables, list) else "")
            if not isinstance(t, dict):
                raise SpecError(f"{key}: expected {{ time = S, size_deg = DEG }}")
            _check_keys(t, ("time", "size_deg"), key + ".")
            if "size_deg" not in t:
                raise SpecError(f"{key}.size_deg: missing")
            time = _number(f"{key}.time", t.get("time", 0.5))
            if time < 0:
                raise SpecError(f"{key}.time: expected >= 0 s, got {time!r}")
            size = _distribution(f"{key}.size_deg", t["size_deg"])
            steps.append([control, size, time])
    return steps


def _draw(spec: FMUSpec) -> None:
    rng = np.random.default_rng(spec.seed)
    for name, d in spec.parameters.items():
        spec.draws[name] = d.draw(rng, spec.samples) if isinstance(d, Distribution) \
            else np.full(spec.samples, d)
    for i, (_, size, _) in enumerate(spec.steps):
        if isinstance(size, Distribution):
            spec.draws[spec.step_name(i)] = size.draw(rng, spec.samples)
