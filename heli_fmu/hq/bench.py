"""Timing of the handling-qualities assessment, for ``heli_fmu.bench``.

``hq_assessment_time()``: the wall time of full ``assess`` runs at hover (default
settings: three 150 s sweeps, the heave step, six pulses), after one untimed run that
compiles the kernels; the median of ``repeats``.
"""

from __future__ import annotations

import statistics
import time

from .assess import Settings, assess

TARGET_S = 60.0     # s, on 2 cores


def hq_assessment_time(repeats: int = 3, inflow: str = "dynamic",
                       settings: Settings | None = None, warm_up: bool = True) -> dict:
    """{"median_s", "runs_s", "parts_s" (the last run's sweeps, heave and quickness),
    "target_s", "inflow", "repeats"} of the hover assessment."""
    from ..model import HelicopterModel
    from ..solvers.trim import FlightCondition
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats!r}")
    model = HelicopterModel(inflow=inflow)
    if warm_up:
        model.simulate(model.trim(FlightCondition()), 0.1, 5.0)
    runs, parts = [], {}
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = assess(model, FlightCondition(mu=0.0), settings=settings)
        runs.append(time.perf_counter() - t0)
        parts = result["timing_s"]
    return {"median_s": statistics.median(runs), "runs_s": runs, "parts_s": parts,
            "target_s": TARGET_S, "inflow": inflow, "repeats": repeats}
