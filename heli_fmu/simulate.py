"""Non-linear time response (section 3.3).

A ``Simulator`` holds the full state (body, position, blades, inflow, azimuth) and
advances it at a fixed azimuth step with the chosen integrator; it is what the FMU
wraps. ``simulate`` runs a whole case with piecewise-constant control inputs, applied
exactly at their times.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import conventions as C
from .atomic import write_csv
from .inputs import Doublet, Multistep3211, Step, parse_step  # noqa: F401 (re-exported)
from .integrators import advance
from .outputs import N_OUTPUTS, output_vector
from .trim import OperatingPoint

MIN_AZIMUTH_STEP_DEG = 0.01
MAX_AZIMUTH_STEP_DEG = 30.0


class SimulationDiverged(RuntimeError):
    """A state left its bounds (or became non-finite); the message names it."""


def time_step(params, azimuth_step_deg: float) -> float:
    """Integration step (s) for an azimuth increment in degrees."""
    if not (isinstance(azimuth_step_deg, (int, float)) and math.isfinite(azimuth_step_deg)
            and MIN_AZIMUTH_STEP_DEG <= azimuth_step_deg <= MAX_AZIMUTH_STEP_DEG):
        raise ValueError(f"azimuth step must be between {MIN_AZIMUTH_STEP_DEG} and "
                         f"{MAX_AZIMUTH_STEP_DEG} deg, got {azimuth_step_deg!r}")
    return math.radians(azimuth_step_deg) / params.Omega


class Simulator:
    """Full non-linear state advanced at a fixed azimuth step.

    Args:
        params: KernelParams of the model.
        op: trimmed operating point (initial state and trim controls).
        azimuth_step_deg: integration step as an azimuth increment (deg).
        integrator: 'rk4' or 'euler'.
    """

    def __init__(self, params, op: OperatingPoint, azimuth_step_deg: float = 0.5,
                 integrator: str = "rk4"):
        self.params = params
        self.h = time_step(params, azimuth_step_deg)
        self.azimuth_step_deg = float(azimuth_step_deg)
        self.method = C.integrator_id(integrator)
        self.op = op
        self.trim_controls = op.controls.copy()
        self.reset()

    def reset(self) -> None:
        self.x = self.op.x0.copy()
        self.controls = self.trim_controls.copy()
        self.time = 0.0
        self._out = np.empty(N_OUTPUTS)
        self._out_valid = False

    def set_controls(self, controls) -> None:
        c = np.array(controls, dtype=float)
        if c.shape != (4,) or not (math.isfinite(c[0]) and math.isfinite(c[1])
                                   and math.isfinite(c[2]) and math.isfinite(c[3])):
            raise ValueError(f"controls must be 4 finite angles (rad), got {controls!r}")
        if not np.array_equal(c, self.controls):
            self.controls = c
            self._out_valid = False     # C_T and the inflow depend on the controls

    def advance(self, interval: float) -> None:
        """Integrate over interval (s): full steps, then one partial step."""
        if not (math.isfinite(interval) and interval >= 0):
            raise ValueError(f"interval must be finite and >= 0, got {interval!r}")
        status = advance(self.x, self.controls, self.params.record, self.h, interval,
                         self.method, self._out)
        if status:
            i = status - 1
            self._out_valid = False
            raise SimulationDiverged(
                f"state {C.STATE_NAMES[i]} left its bounds near t = {self.time:.4f} s "
                f"(value {self.x[i]:.4g} before the failing step)")
        self._out_valid = True
        self.time += interval

    def outputs(self) -> np.ndarray:
        """Outputs (conventions.OUTPUT_NAMES) for the current state and controls."""
        self._fill_outputs()
        return self._out.copy()

    def output_list(self) -> list:
        """The outputs as a list of floats."""
        self._fill_outputs()
        return self._out.tolist()

    def _fill_outputs(self) -> None:
        if not self._out_valid:
            output_vector(self.x, self.controls, self.params.record, self._out)
            self._out_valid = True

    def get_state(self) -> np.ndarray:
        """Everything that determines the future: state, controls, time."""
        return np.concatenate([self.x, self.controls, [self.time]])

    def set_state(self, s) -> None:
        s = np.asarray(s, dtype=float)
        n = C.N_STATES
        if s.shape != (n + 5,):
            raise ValueError(f"a simulator state has {n + 5} numbers, got {s.shape}")
        self.x = s[:n].copy()
        self.controls = s[n:n + 4].copy()
        self.time = float(s[n + 4])
        self._out_valid = False


@dataclass
class SimulationResult:
    time: np.ndarray
    outputs: np.ndarray          # (n, len(OUTPUT_NAMES))
    controls: np.ndarray         # (n, 4)
    names: tuple = C.OUTPUT_NAMES

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "time":
            return self.time
        if name in C.CONTROLS:
            return self.controls[:, C.CONTROLS.index(name)]
        return self.outputs[:, self.names.index(name)]

    @property
    def columns(self) -> tuple:
        return ("time", *self.names, *C.CONTROLS)

    def to_csv(self, path) -> None:
        """Write atomically: a complete file or none."""
        write_csv(path, self.columns, np.column_stack([self.time, self.outputs, self.controls]))


def simulate(params, op: OperatingPoint, duration: float, azimuth_step_deg: float = 0.5,
             integrator: str = "rk4", inputs=(), output_interval: float | None = None,
             ) -> SimulationResult:
    """Time response from trim with inputs added to the trim controls.

    Args:
        duration: simulated time (s), > 0.
        inputs: Step / Doublet / Multistep3211 objects.
        output_interval: spacing of the output points (s); None: every integration step.
            Inputs change exactly at their times; between changes they are held.
    """
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be positive, got {duration!r}")
    sim = Simulator(params, op, azimuth_step_deg, integrator)
    dt_out = sim.h if output_interval is None else float(output_interval)
    if not (math.isfinite(dt_out) and dt_out > 0):
        raise ValueError(f"output interval must be positive, got {output_interval!r}")
    n_out = int(math.floor(duration / dt_out + 1e-9))
    grid = [k * dt_out for k in range(n_out + 1)]
    if duration - grid[-1] > 1e-9 * dt_out:
        grid.append(duration)
    changes = sorted({t for inp in inputs for t in inp.change_times() if 0 < t < duration})
    # (time, is an output point), with changes within 1e-9 s of an output point merged
    points = [(t, True) for t in grid]
    for t in changes:
        k = int(round(t / dt_out))
        if not (k < len(grid) and abs(grid[k] - t) <= 1e-9):
            points.append((t, False))
    points.sort()

    def controls_at(t):
        c = sim.trim_controls.copy()
        for inp in inputs:
            c[C.CONTROLS.index(inp.control)] += inp.value(t)
        return c

    times, outs, ctrls = [], [], []
    sim.set_controls(controls_at(0.0))
    for i, (t, is_output) in enumerate(points):
        if i > 0:
            sim.advance(t - points[i - 1][0])
            sim.time = t
        sim.set_controls(controls_at(t))
        if is_output:
            times.append(t)
            outs.append(sim.outputs())
            ctrls.append(sim.controls.copy())
    return SimulationResult(np.array(times), np.array(outs), np.array(ctrls))
