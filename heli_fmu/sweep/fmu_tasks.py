"""FMU runs in the workers of an ``fmu-sweep``: each worker extracts the FMU once (a
worker plugin carries its bytes, so workers on other machines need no shared folder),
keeps one fmpy instance and resets it (fmi2Reset) between runs. After a run that ends
in fmi2Fatal (parameters the FMU refuses, an untrimmable condition) the instance is
freed and the next run instantiates a new one.

A run is ``fmpy.simulate_fmu`` on that instance with the run's start values and the
input table of ``fmu.fmu_worker.input_signal`` (the step inputs are offsets from the
trim, the FMU's default), exactly as ``heli-fmu fmu-run`` runs one case.

In a worker that has imported ``heli_fmu`` (this module does), the FMU's script uses
that copy of the package, as in any Python host that also runs the native model.
"""

from __future__ import annotations

import hashlib
import math
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

from ..fmu import fmu_worker
from ..fmu import interface as I
from ..fmu.host import FMUHost
from .variables import DIVERGED, ERROR, NO_TRIM, OK

PLUGIN_PREFIX = "heli-fmu-sweep-fmu-"

try:
    from distributed.diagnostics.plugin import WorkerPlugin
except ImportError:  # pragma: no cover - distributed is a dependency
    WorkerPlugin = object


class FMUSession(WorkerPlugin):
    """One FMU per worker: extracted at setup, one instance (fmu.host.FMUHost) kept
    across runs."""

    def __init__(self, data: bytes, name: str):
        self.data = data
        self.name = name
        self.dir = None
        self.md = None
        self.host = None
        self.instantiations = 0
        self.runs = 0
        self.fatal_runs = 0           # runs that ended in fmi2Fatal (instance freed)
        self.last_fatal = False

    def setup(self, worker=None):
        from fmpy import extract, read_model_description
        self.dir = Path(tempfile.mkdtemp(prefix="heli_fmu_sweep_"))
        path = self.dir / "model.fmu"
        path.write_bytes(self.data)
        self.unzipdir = extract(str(path), unzipdir=str(self.dir / "x"))
        self.md = read_model_description(self.unzipdir)

    def teardown(self, worker=None):
        self._free()
        if self.dir is not None:
            shutil.rmtree(self.dir, ignore_errors=True)
            self.dir = None

    @property
    def log(self) -> list:
        return self.host.log if self.host is not None else []

    def _free(self):
        if self.host is not None:
            try:
                self.host.close()
            finally:
                self.host = None

    def instance(self) -> FMUHost:
        """The kept instance, reset; a new one the first time and after a fatal run."""
        if self.host is None:
            self.host = FMUHost(self.unzipdir, instance_name="heli_fmu_sweep",
                                model_description=self.md)
            self.instantiations += 1
        else:
            self.host.reset()
        return self.host

    def simulate(self, case: dict) -> dict:
        """One run; {"result", "error", "stop_time"} as fmu_worker.run_case."""
        self.runs += 1
        host = self.instance()
        try:
            result, error = host.simulate(
                float(case["duration"]), float(case["comm_step"]),
                start_values=case["start_values"],
                input=fmu_worker.input_signal(case["steps"], float(case["duration"])),
                outputs=case["outputs"])
        except Exception:
            self._free()
            raise
        if host.state == "fatal":
            self._free()              # after fmi2Fatal only freeing is allowed
            self.fatal_runs += 1
        self.last_fatal = self.host is None
        reached = float(result["time"][-1]) if result is not None else 0.0
        return {"result": result, "error": error, "stop_time": reached}


def run_fmu_point(task: dict) -> dict:
    """One run of the FMU of this worker's plugin; the store's record."""
    from distributed import get_worker
    t0 = time.perf_counter()
    out = {"index": task["index"], "status": OK, "reason": "", "values": {}}
    session = get_worker().plugins[task["plugin"]]
    try:
        run = session.simulate(task["case"])
        res = run["result"]
        if res is not None:
            n = task["n_times"]
            for name in task["series"]:
                col = np.full(n, np.nan)
                vals = np.asarray(res[name], dtype=float)[:n]
                col[:len(vals)] = vals
                out["values"][name] = col.tolist()
            for name in I.CALCULATED_PARAMETERS:
                out["values"][name] = float(res[name][0])
        if run["error"]:
            out["reason"] = " ".join(run["error"].split())
            if res is not None:
                out["status"] = DIVERGED          # stopped early: a Discard
            elif "cannot trim" in out["reason"]:
                out["status"] = NO_TRIM           # the FMU's initialisation refused to trim
            else:
                out["status"] = ERROR
    except Exception as exc:  # noqa: BLE001 - a failing run is a result
        out["status"] = ERROR
        out["reason"] = f"{type(exc).__name__}: {' '.join(str(exc).split())}"
    out["values"]["mu"] = task["case"]["start_values"]["mu"]     # (when not a coordinate)
    out["wall_time"] = time.perf_counter() - t0
    return out


def start_values(spec, point) -> dict:
    """FMU start values of a point (SI; enumerations as integers): inflow model,
    integrator, azimuth step, flight condition, and every helicopter parameter that
    differs from the FMU's default."""
    heli = spec.helicopter.replace(point.parameters) if point.parameters else spec.helicopter
    sv = {"inflow_model": I.enum_value("InflowModel", point.inflow),
          "integrator": I.enum_value("Integrator", spec.integrator),
          "azimuth_step": math.radians(spec.azimuth_step_deg),
          "mu": float(point.mu), "turn_rate": float(point.turn_rate)}
    for name, value in heli.parameters().items():
        if value != I.BY_NAME[name].start:
            sv[name] = value
    return sv


def submit_fmu(client, spec, fmu):
    """The submitter of engine._drive for an FMU spec: registers the FMU plugin on every
    worker (named by the FMU's content hash) and submits one run per point."""
    data = Path(fmu).read_bytes()
    name = PLUGIN_PREFIX + hashlib.sha256(data).hexdigest()[:16]
    client.register_plugin(FMUSession(data, name), name=name)
    points = spec.points()
    n_times = int(round(spec.duration / spec.comm_step)) + 1
    outputs = list(dict.fromkeys([*spec.outputs, *I.CALCULATED_PARAMETERS]))

    def submit(flat: int):
        p = points[flat]
        case = {"duration": spec.duration, "comm_step": spec.comm_step,
                "start_values": start_values(spec, p),
                "steps": spec.step_sizes(p.index[-1]), "outputs": outputs}
        task = {"index": flat, "plugin": name, "case": case, "n_times": n_times,
                "series": list(spec.outputs)}
        return client.submit(run_fmu_point, task, pure=False,
                             key=f"fmu-run-{flat}-{time.monotonic_ns()}")

    return submit
