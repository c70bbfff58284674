"""The variables of a sweep's Dataset: one per output, each with the grid's dimensions
(``inflow``, the axes, ``sample`` for an FMU sweep) and maybe one of its own (``mode``,
``state``, ``time``), its dtype, unit and description. Names come from
``conventions`` and ``fmu.interface`` (``trim_theta_0`` is the FMU's name too)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..physics import conventions as C
from ..fmu import interface as I
from .spec import FMUSpec, SweepSpec, axis_info, step_times

#: point status codes (CF flag_values / flag_meanings on the ``status`` variable)
STATUS = ("missing", "ok", "no_trim", "diverged", "error")
MISSING, OK, NO_TRIM, DIVERGED, ERROR = range(len(STATUS))


@dataclass(frozen=True)
class Var:
    dims: tuple = ()              # extra dimensions after the grid's
    dtype: str = "float64"
    units: str = "1"
    description: str = ""


def _fill(dtype: str):
    return {"float64": np.nan, "int32": -1, "int64": -1, "int8": 0, "object": ""}[dtype]


def fill_value(v: Var):
    return _fill(v.dtype)


def extra_coords(spec: SweepSpec) -> dict:
    """Coordinates of the variables' own dimensions."""
    out = {}
    if isinstance(spec, FMUSpec):
        n = int(round(spec.duration / spec.comm_step))
        out["time"] = (np.arange(n + 1) * spec.comm_step, "s", "time from the start of the run")
        out["sample"] = (np.arange(spec.samples), "1", "Monte Carlo sample")
        return out
    out["state"] = (np.array(C.STATE_NAMES, dtype=object), "", "full state vector")
    if spec.eigenvalues:
        out["mode"] = (np.arange(1, C.N_BODY + 1), "1",
                       "eigenvalue number, sorted by real part (most negative first)")
    if spec.step_response:
        out["time"] = (step_times(spec.step_response), "s", "time from the start of the "
                       "step response")
    return out


def _common() -> dict[str, Var]:
    return {
        "reason": Var(dtype="object", units="", description="why the point failed "
                      "(empty when ok)"),
        "run": Var(dtype="int32", description="which invocation of the command computed "
                   "the point (1 the first, 2 the first resume, ...)"),
        "wall_time": Var(units="s", description="compute time of the point on its worker"),
        "status": Var(dtype="int8", description="point status: " + ", ".join(
            f"{i} {s}" for i, s in enumerate(STATUS))),
    }


def variables(spec: SweepSpec) -> dict[str, Var]:
    """Every variable of the spec's Dataset; ``status`` last (it is written last: a
    point is done once its status is set)."""
    if isinstance(spec, FMUSpec):
        return fmu_variables(spec)
    v: dict[str, Var] = {}
    for name, desc in I.TRIM_OUTPUTS.items():
        v[name] = Var(units="rad", description=desc)
    v["trim_C_T"] = Var(description=I.BY_NAME["C_T"].description + " at trim")
    v["trim_lambda_0"] = Var(description=I.BY_NAME["lambda_0"].description + " at trim")
    v["trim_state"] = Var(("state",), units="SI", description="trimmed state at azimuth 0 "
                          "(units as conventions.STATE_NAMES: m/s, rad/s, rad, m, 1)")
    v["trim_residual"] = Var(units="SI", description="largest trim residual (m/s2, rad/s2)")
    v["trim_iterations"] = Var(dtype="int32", description="Newton-Raphson iterations")
    v["trim_start"] = Var(dtype="int64", description="flat index of the neighbouring point "
                          "whose trim started this one (-1: momentum-theory guess)")
    if spec.speed_axis != "mu":
        v["mu"] = Var(description="advance ratio V / (Omega R)")
    v["airspeed"] = Var(units="m/s", description="airspeed V = mu Omega R")
    if spec.power:
        v["trim_Q_mr"] = Var(units="N m", description="main-rotor aerodynamic torque at trim")
        v["trim_P_mr"] = Var(units="W", description="main-rotor power Q_mr Omega at trim")
    if spec.eigenvalues:
        v["eigenvalue_real"] = Var(("mode",), units="1/s", description="real part of the "
                                   "eigenvalues of A (8 rigid-body states)")
        v["eigenvalue_imag"] = Var(("mode",), units="rad/s", description="imaginary part "
                                   "of the eigenvalues of A")
    if spec.step_response:
        s = spec.step_response
        for name in C.BODY_STATES:
            v[f"step_{name}"] = Var(("time",), units=C.OUTPUT_UNITS[name], description=(
                f"{I.BY_NAME[name].description} after a {s['size_deg']:g} deg "
                f"{s['control']} step at {s['time']:g} s (non-linear, from trim)"))
    return {**v, **_common()}


def fmu_variables(spec: FMUSpec) -> dict[str, Var]:
    v: dict[str, Var] = {}
    for name in spec.parameters:
        info = axis_info(name)
        v[name] = Var(("sample",), units=info.unit, description=info.description +
                      " (drawn)")
    for i, (control, size, time) in enumerate(spec.steps):
        v[spec.step_name(i)] = Var(("sample",), units="deg", description=(
            f"size of the {control} step at {time:g} s"))
    if "mu" not in spec.axes and "mu" not in spec.parameters:
        v["mu"] = Var(description="advance ratio V / (Omega R)")
    for name in spec.outputs:
        var = I.BY_NAME[name]
        v[name] = Var(("time",), units=var.unit or "1", description=var.description)
    for name in I.CALCULATED_PARAMETERS:
        v[name] = Var(units="rad", description=I.TRIM_OUTPUTS[name] + " (from the FMU)")
    return {**v, **_common()}


def sample_only(spec: SweepSpec) -> set[str]:
    """Variables that depend on the sample only (the drawn values)."""
    if not isinstance(spec, FMUSpec):
        return set()
    return set(spec.parameters) | {spec.step_name(i) for i in range(len(spec.steps))}
