"""``heli-fmu ssp-run``: simulate an SSP archive with libcosim (libcosimpy) and write CSV.

    heli-fmu ssp-run dist/fig04_hover_collective.ssp --output out.csv [--step-size 0.01]
                     [--duration S]

1. Pre-flight check of the archive (``inspect``): the SSD exists and parses, every
   component's FMU and parameter file exist, every parameter name is a parameter (or
   input) of that FMU with the right type, every connection joins existing variables, no
   variable libcosim would ignore (FMI Enumeration) is set. A problem raises ``SSPError``
   with one clear line: libcosim itself only logs a warning for an unknown parameter name
   and ignores it.
2. Pass 1 (the trim): the system is loaded and initialised once (one step); the
   calculated parameters of every component are read. A parameter of one component whose
   name is a calculated parameter of another (ControlInputs' ``trim_theta_*`` and the
   Helicopter's ``trim_theta_*``) is bound to it: that is how the control generator
   holds the helicopter's own trim, whatever the parameter files say.
3. Pass 2: the system is loaded again, those parameters set, and run with libcosim's
   fixed-step master. The CSV has ``time`` and every output of every component (bare names,
   as in ``heli-fmu simulate``: ``u .. C_T`` of the Helicopter, then the controls it
   receives, ``theta_0 .. theta_tr``), one row per communication point from t = 0.

Timing: libcosim steps all components from t, then copies outputs to inputs. ControlInputs
publishes the input law at the end of its step, so over [t, t + h) the Helicopter holds the
law's value at t: no delay with respect to a single-FMU run with the same input.
"""

from __future__ import annotations

import difflib
import json
import math
import os
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from .. import atomic

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
SETTABLE = ("parameter", "input")


class SSPError(Exception):
    """The archive is malformed, names something that does not exist, or the run failed."""


@dataclass
class Component:
    name: str
    source: str
    fmu: Path
    variables: dict            # name -> (type, causality) from the FMU's model description
    parameters: dict = field(default_factory=dict)   # name -> value (bindings, in order)


@dataclass
class System:
    root: Path                  # directory holding SystemStructure.ssd
    components: list
    connections: list           # (start element, start connector, end element, end connector)
    step_size: float | None
    start_time: float
    stop_time: float | None

    def component(self, name: str) -> Component:
        for c in self.components:
            if c.name == name:
                return c
        raise SSPError(f"no component {name!r}")


def _unpack(path: Path, workdir: Path) -> Path:
    """The directory of SystemStructure.ssd for an .ssp archive, an SSP folder or an .ssd."""
    if not path.exists():
        raise SSPError(f"{path}: no such file or directory")
    if path.is_dir():
        root = path
    elif path.suffix == ".ssd":
        return path.parent
    else:
        try:
            with zipfile.ZipFile(path) as z:
                z.extractall(workdir)
        except zipfile.BadZipFile:
            raise SSPError(f"{path}: not an SSP archive (not a zip file)") from None
        root = workdir
    if not (root / "SystemStructure.ssd").is_file():
        raise SSPError(f"{path}: no SystemStructure.ssd in the archive")
    return root


def _children(el) -> list:
    return [] if el is None else list(el)


def _value(param: ET.Element, where: str):
    for tag, conv in (("Real", float), ("Integer", int), ("Boolean", None), ("String", str)):
        el = param.find(f"ssv:{tag}", NS)
        if el is not None:
            raw = el.get("value")
            try:
                if conv is None:
                    if raw not in ("true", "false", "1", "0"):
                        raise ValueError(raw)
                    return tag, raw in ("true", "1")
                return tag, conv(raw)
            except (TypeError, ValueError):
                raise SSPError(f"{where}: parameter {param.get('name')!r} has a bad "
                               f"{tag} value {raw!r}") from None
    raise SSPError(f"{where}: parameter {param.get('name')!r} has no Real, Integer, "
                   f"Boolean or String value")


def _check_parameter(comp: Component, name: str, typ: str, where: str) -> None:
    if name not in comp.variables:
        close = difflib.get_close_matches(name, comp.variables, n=3)
        hint = f"; did you mean {', '.join(close)}?" if close else ""
        raise SSPError(f"{where}: {comp.name} has no variable {name!r}{hint} "
                       f"({comp.name}.fmu has {len(comp.variables)} variables)")
    vtype, causality = comp.variables[name]
    if causality not in SETTABLE:
        raise SSPError(f"{where}: {comp.name}.{name} is a {causality}, it cannot be set")
    if vtype == "Enumeration":
        raise SSPError(f"{where}: {comp.name}.{name} is an FMI Enumeration, which libcosim "
                       f"ignores; use the OSP variant of the FMU (plain Integer)")
    if vtype != typ and not (vtype == "Real" and typ == "Integer"):
        raise SSPError(f"{where}: {comp.name}.{name} is {vtype}, the parameter file gives "
                       f"{typ}")


def inspect(path: str | os.PathLike, workdir: Path) -> System:
    """Parse and check an SSP (see the module doc); raises SSPError naming the problem."""
    from fmpy import read_model_description
    path = Path(path)
    root = _unpack(path, workdir)
    ssd_path = root / "SystemStructure.ssd"
    try:
        ssd = ET.parse(ssd_path).getroot()
    except ET.ParseError as exc:
        raise SSPError(f"{path}: SystemStructure.ssd is not valid XML: {exc}") from None
    system = ssd.find("ssd:System", NS)
    if system is None:
        raise SSPError(f"{path}: SystemStructure.ssd has no ssd:System")
    components = []
    for el in _children(system.find("ssd:Elements", NS)):
        if el.tag != f"{{{NS['ssd']}}}Component":
            raise SSPError(f"{path}: only FMU components are supported, found {el.tag}")
        name, source = el.get("name"), el.get("source")
        fmu = root / source
        if not fmu.is_file():
            raise SSPError(f"{path}: component {name}: FMU {source} is missing from the "
                           f"archive")
        try:
            md = read_model_description(str(fmu))
        except Exception as exc:      # fmpy raises several types for a broken FMU
            raise SSPError(f"{path}: component {name}: {source} is not a valid FMU: "
                           f"{exc}") from None
        variables = {v.name: (v.type, v.causality) for v in md.modelVariables}
        comp = Component(name, source, fmu, variables)
        bindings = el.find("ssd:ParameterBindings", NS)
        blist = [] if bindings is None else list(bindings)
        if len(blist) > 1:
            raise SSPError(f"{path}: component {name} has {len(blist)} parameter bindings; "
                           f"libcosim applies only the first: merge them into one")
        for b in blist:
            src = b.get("source")
            if src:
                ssv_path = root / src
                if not ssv_path.is_file():
                    raise SSPError(f"{path}: component {name}: parameter file {src} is "
                                   f"missing from the archive")
                try:
                    pset = ET.parse(ssv_path).getroot()
                except ET.ParseError as exc:
                    raise SSPError(f"{path}: {src} is not valid XML: {exc}") from None
                where = f"{path.name}:{src}"
            else:
                pset = b.find("ssd:ParameterValues/ssv:ParameterSet", NS)
                where = f"{path.name}: inline parameters of {name}"
                if pset is None:
                    continue
            for p in _children(pset.find("ssv:Parameters", NS)):
                typ, value = _value(p, where)
                _check_parameter(comp, p.get("name"), typ, where)
                comp.parameters[p.get("name")] = value
        components.append(comp)
    by_name = {c.name: c for c in components}
    connections = []
    for c in _children(system.find("ssd:Connections", NS)):
        ends = (c.get("startElement"), c.get("startConnector"), c.get("endElement"),
                c.get("endConnector"))
        for elem, conn in (ends[:2], ends[2:]):
            if elem not in by_name:
                raise SSPError(f"{path}: connection {'.'.join(ends[:2])} -> "
                               f"{'.'.join(ends[2:])}: no component {elem!r}")
            if conn not in by_name[elem].variables:
                raise SSPError(f"{path}: connection {'.'.join(ends[:2])} -> "
                               f"{'.'.join(ends[2:])}: {elem} has no variable {conn!r}")
        connections.append(ends)
    step = None
    de = ssd.find("ssd:DefaultExperiment", NS)
    start, stop = 0.0, None
    if de is not None:
        start = float(de.get("startTime", 0.0))
        stop = float(de.get("stopTime")) if de.get("stopTime") else None
        alg = de.find(".//{http://opensimulationplatform.com/SSP/OSPAnnotations}"
                      "FixedStepAlgorithm")
        if alg is not None:
            step = float(alg.get("baseStepSize"))
    return System(root, components, connections, step, start, stop)


# --- libcosim ------------------------------------------------------------------------------

def _quiet() -> None:
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    log_output_level(CosimLogLevel.WARNING)


def _execution(system: System, step_size: float):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy._internal import get_last_error_message
    try:
        ex = CosimExecution.from_ssp_file(str(system.root), step_size=int(round(step_size * 1e9)))
    except AssertionError:
        raise SSPError(f"libcosim could not load the system: {get_last_error_message()}") \
            from None
    index = {i.name.decode(): i.index for i in ex.slave_infos()}
    refs = {}
    for name, idx in index.items():
        refs[name] = {v.name.decode(): v.reference for v in ex.slave_variables(idx)}
    return ex, index, refs


def _step(ex, t: float) -> None:
    from libcosimpy._internal import get_last_error_message
    if not ex.step(1):
        raise SSPError(f"libcosim step at t = {t:.6g} s failed: {get_last_error_message()} "
                       f"(the FMU's reason is in the log above)")


def calculated_parameters(system: System, step_size: float) -> dict:
    """Pass 1: {component: {calculated parameter: value}} after initialisation."""
    from libcosimpy.CosimObserver import CosimObserver
    ex, index, refs = _execution(system, step_size)
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    _step(ex, system.start_time)
    out = {}
    for c in system.components:
        names = [n for n, (t, caus) in c.variables.items()
                 if caus == "calculatedParameter" and t == "Real"]
        vals = obs.last_real_values(index[c.name], [refs[c.name][n] for n in names]) \
            if names else []
        out[c.name] = dict(zip(names, vals))
    del ex
    return out


def calculated_bindings(system: System, calculated: dict) -> dict:
    """{component: {parameter: value}} for parameters named like another component's
    calculated parameter (ControlInputs.trim_theta_0 <- Helicopter.trim_theta_0)."""
    out = {}
    for c in system.components:
        for other, values in calculated.items():
            if other == c.name:
                continue
            for n, v in values.items():
                if c.variables.get(n, (None, None))[1] == "parameter":
                    out.setdefault(c.name, {})[n] = v
    return out


@dataclass
class RunResult:
    columns: list
    rows: list
    trims: dict

    def column(self, name: str) -> list:
        i = self.columns.index(name)
        return [r[i] for r in self.rows]


def run(path: str | os.PathLike, step_size: float | None = None,
        duration: float | None = None) -> RunResult:
    """Check, trim (pass 1) and simulate (pass 2) an SSP; the rows start at t = 0."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimObserver import CosimObserver
    _quiet()
    with tempfile.TemporaryDirectory(prefix="heli_fmu_ssp_") as tmp:
        system = inspect(path, Path(tmp))
        h = step_size if step_size is not None else system.step_size
        if h is None:
            raise SSPError(f"{path}: no OSP fixed-step annotation; give --step-size")
        stop = duration if duration is not None else \
            (None if system.stop_time is None else system.stop_time - system.start_time)
        if stop is None:
            raise SSPError(f"{path}: no stop time in the default experiment; give --duration")
        if not (math.isfinite(h) and h > 0 and math.isfinite(stop) and stop > 0):
            raise SSPError(f"step size and duration must be positive, got {h} and {stop}")
        n_steps = int(round(stop / h))
        if abs(n_steps * h - stop) > 1e-9 * max(1.0, stop):
            raise SSPError(f"duration {stop} s is not a whole number of {h} s steps")
        bound = calculated_bindings(system, calculated_parameters(system, h))

        ex, index, refs = _execution(system, h)
        for comp, values in bound.items():
            for n, v in values.items():
                if not ex.real_initial_value(index[comp], refs[comp][n], float(v)):
                    raise SSPError(f"libcosim refused {comp}.{n} = {v}")
        outputs = []      # (component, name) of every Real output
        for c in system.components:
            outputs += [(c.name, n) for n, (t, caus) in c.variables.items()
                        if caus == "output" and t == "Real"]
        bare = [n for _, n in outputs]
        columns = ["time"] + (bare if len(set(bare)) == len(bare)
                              else [f"{c}.{n}" for c, n in outputs])
        # Helicopter (the one with calculated parameters) first, as in `heli-fmu simulate`
        order = sorted(range(len(outputs)), key=lambda i: outputs[i][0] in bound)
        columns = ["time"] + [columns[1 + i] for i in order]
        outputs = [outputs[i] for i in order]
        per_comp = {}
        for c, n in outputs:
            per_comp.setdefault(c, []).append(n)
        last = CosimObserver.create_last_value()
        ex.add_observer(last)
        first = CosimObserver.create_time_series()
        ex.add_observer(first)
        for c, n in outputs:
            first.start_time_series(index[c], refs[c][n], CosimVariableType.REAL)

        def sample() -> dict:
            vals = {}
            for c, names in per_comp.items():
                got = last.last_real_values(index[c], [refs[c][n] for n in names])
                vals.update({(c, n): v for n, v in zip(names, got)})
            return vals

        rows = []
        _step(ex, system.start_time)
        # the t = start row: step 0 of the time-series observer (after initialisation)
        row0 = [system.start_time]
        for c, n in outputs:
            _, steps, vals = first.time_series_real_samples(index[c], refs[c][n], 0, 2)
            row0.append(vals[0])
        rows.append(row0)
        for k in range(1, n_steps + 1):
            if k > 1:
                _step(ex, system.start_time + (k - 1) * h)
            t = ex.status().current_time / 1e9
            vals = sample()
            rows.append([t] + [vals[o] for o in outputs])
        for c, n in outputs:
            first.stop_time_series(index[c], refs[c][n], CosimVariableType.REAL)
        del ex
    return RunResult(columns, rows, bound)


def write_csv(result: RunResult, path: str | os.PathLike) -> None:
    """Atomic CSV: header names, repr floats."""
    atomic.write_csv(path, result.columns, result.rows)


# --- CLI ---------------------------------------------------------------------------------

def cmd_ssp_run(args) -> int:
    try:
        result = run(args.archive, args.step_size, args.duration)
        write_csv(result, args.output)
    except SSPError as exc:
        print(f"heli-fmu: error: {exc}", file=sys.stderr)
        code = 2
    else:
        trims = ", ".join(f"{c}.{n} = {math.degrees(v):.4f} deg"
                          for c, d in result.trims.items() for n, v in d.items())
        print(f"wrote {args.output}: {len(result.rows)} rows, {len(result.columns)} columns"
              + (f" (pass 1 trim: {trims})" if trims else ""))
        code = 0
    return code


def add_commands(sub) -> None:
    """Register ``ssp-run`` on the CLI's subparsers."""
    from ..cli import _positive
    p = sub.add_parser("ssp-run", help="simulate an SSP archive with libcosim, to CSV")
    p.add_argument("archive", help="dist/<case>.ssp (or an SSP folder, or its .ssd)")
    p.add_argument("--output", required=True, help="CSV file")
    p.add_argument("--step-size", type=_positive, default=None,
                   help="communication step, s (default: the archive's, 0.01)")
    p.add_argument("--duration", type=_positive, default=None,
                   help="simulated time, s (default: the archive's stop time)")
    p.set_defaults(func=cmd_ssp_run)


def _print_trims(archives: list[str]) -> None:
    """For the build: one JSON line {archive: {trim_theta_0: ..}} (pass 1 of each)."""
    _quiet()
    out = {}
    for a in archives:
        with tempfile.TemporaryDirectory(prefix="heli_fmu_ssp_") as tmp:
            system = inspect(a, Path(tmp))
            bound = calculated_bindings(system, calculated_parameters(
                system, system.step_size or 0.01))
            out[a] = {n: v for d in bound.values() for n, v in d.items()}
    print(json.dumps(out))


if __name__ == "__main__":
    code = 0
    if len(sys.argv) > 1 and sys.argv[1] == "--print-trims":
        try:
            _print_trims(sys.argv[2:])
        except SSPError as exc:
            print(f"error: {exc}", file=sys.stderr)
            code = 2
    sys.exit(code)
