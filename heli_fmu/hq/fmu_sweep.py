"""The non-linear frequency sweep flown through the FMU with fmpy.

``run_fmu_sweep`` is ``nonlinear_sweep.run_sweep`` with the FMU in place of the native
``Simulator``: the same loop code runs, and only the three calls it makes to the
simulator go to the FMU instead (``FMUSimulator``):

* ``output_list()``: ``fmi2GetReal`` of every output (``conventions.OUTPUT_NAMES``);
* ``set_controls(u)``: ``fmi2SetReal`` of the four control inputs as absolute angles
  (the FMU is instantiated with ``inputs_are_offsets = false``);
* ``advance(dt)``: ``fmi2DoStep(t, dt)``.

The FMU's parameters are the model's: ``inflow_model``, ``mu``, ``turn_rate``,
``azimuth_step``, ``integrator`` and every helicopter parameter by its dotted name
(``fmu.interface``). The FMU trims itself from them, with the same trim code as the
native model, and sub-steps each communication step at the azimuth step exactly as
``Simulator.advance`` does (the slave's ``do_step`` calls it), so with the loop's
communication step ``update_steps * h`` the two runs are the same computation; they
agree to round-off (tests/hq/test_fmu_sweep.py: 1e-9 of each output's scale).
"""

from __future__ import annotations

import math
from pathlib import Path

from ..physics import conventions as C
from ..fmu import interface as I
from .nonlinear_sweep import SweepRecord, run_sweep
from .sweep import Chirp


def shipped_base(heli) -> str:
    """The shipped helicopter (config.helicopter_names()) that, with its FMU parameters
    replaced by heli's, is heli: what the FMU's ``helicopter`` parameter must name so
    that the data the FMU does not expose (fuselage tables, set angles, ...) are heli's
    too. ValueError if there is none."""
    from ..data.config import helicopter_names, load_helicopter
    for name in helicopter_names():
        if load_helicopter(name).replace(heli.parameters()) == heli:
            return name
    raise ValueError(f"{heli.name!r} is no shipped helicopter ({', '.join(helicopter_names())})"
                     " with other FMU parameters: the FMU cannot carry its other data")


class FMUSweepError(RuntimeError):
    """The FMU refused a call; the message names the call and the time."""


class FMUSimulator:
    """One FMU instance (fmu.host.FMUHost) behind the part of the ``Simulator`` interface
    the sweep uses."""

    def __init__(self, fmu_path, model, op, azimuth_step_deg: float, integrator: str):
        from ..fmu.host import FMUHost
        path = Path(fmu_path)
        if not path.is_file():
            raise FileNotFoundError(f"FMU not found: {path}")
        self.host = FMUHost(path, instance_name="hq_sweep")
        self.h = model.simulator(op, azimuth_step_deg, integrator).h
        self._out_vrs = [self.host.vr[n] for n in C.OUTPUT_NAMES]
        self._in_vrs = [self.host.vr[n] for n in C.CONTROLS]
        try:
            self.host.initialize(*self._parameters(model, op, azimuth_step_deg, integrator))
        except Exception:
            self.close()
            raise

    @staticmethod
    def _parameters(model, op, azimuth_step_deg, integrator) -> tuple[dict, dict]:
        """The FMU's helicopter: the shipped one it is based on (``helicopter``, set
        first), then every FMU parameter set to the model's value."""
        first = {"inflow_model": I.enum_value("InflowModel", model.inflow),
                 "integrator": I.enum_value("Integrator", integrator),
                 "inputs_are_offsets": False, "helicopter": shipped_base(model.helicopter)}
        params = model.helicopter.parameters()
        then = {"mu": op.condition.mu, "turn_rate": op.condition.turn_rate,
                "azimuth_step": math.radians(azimuth_step_deg),
                **{name: params[name] for name in I.HELICOPTER_PARAMETERS}}
        return first, then

    def output_list(self) -> list:
        return self.host.call("getReal", self._out_vrs)

    def set_controls(self, controls) -> None:
        self.host.call("setReal", self._in_vrs, [float(c) for c in controls])

    def advance(self, dt: float) -> None:
        from ..fmu.host import FMUCallError
        t = self.host.time
        try:
            self.host.step(t, dt)
        except FMUCallError as exc:
            raise FMUSweepError(f"the FMU refused doStep at t = {t:.6g} s "
                                f"(status {exc.status})") from None

    def close(self) -> None:
        self.host.close()


class _FMUModel:
    """The model as run_sweep sees it, with ``simulator`` building the FMU instance."""

    def __init__(self, fmu_path, model):
        self.fmu_path, self.model, self.instances = fmu_path, model, []

    def linearize(self, op):
        return self.model.linearize(op)

    def simulator(self, op, azimuth_step_deg, integrator):
        sim = FMUSimulator(self.fmu_path, self.model, op, azimuth_step_deg, integrator)
        self.instances.append(sim)
        return sim


def run_fmu_sweep(fmu_path, model, op, control: str, chirp: Chirp, K=None,
                  azimuth_step_deg: float = 5.0, update_steps: int = 2,
                  integrator: str = "rk4", tail: float = 5.0, progress=None) -> SweepRecord:
    """``nonlinear_sweep.run_sweep`` through the FMU at ``fmu_path`` (same arguments).

    ``model`` (HelicopterModel) gives the parameters and, with ``op``, the trim the loop
    holds and the integration step; the FMU trims the same condition itself."""
    if control not in C.CONTROLS:
        raise ValueError(f"unknown control {control!r}; choose from {', '.join(C.CONTROLS)}")
    host = _FMUModel(fmu_path, model)
    try:
        return run_sweep(host, op, control, chirp, K, azimuth_step_deg, update_steps,
                         integrator, tail, progress)
    finally:
        for sim in host.instances:
            sim.close()
