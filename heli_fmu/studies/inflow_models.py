"""Figures 9-10 (section 4.3.2): a 1 deg collective step at mu = 0.05 for the four inflow
models."""

from __future__ import annotations

from ..physics import conventions as C
from .report import Curve, body_panels, plot_panels
from .runner import INFLOW_STATES, Context, final_values, step_run, trim
from .settings import STEP_DEG, TABLE4_MU


def study_inflow_models(ctx: Context, paper: dict) -> dict:
    """1 deg collective step at mu = 0.05 for the four inflow models (section 4.3.2)."""
    study = "fig09_10_inflow_models"
    curves, finals = [], {}
    for inflow in C.INFLOW_MODELS:
        r = step_run(ctx, study, inflow, trim(ctx, study, inflow, TABLE4_MU), "theta_0",
                     STEP_DEG)
        if r is not None:
            curves.append(Curve(inflow.replace("_", " "), r))
            finals[inflow] = final_values(r, (*C.BODY_STATES, *INFLOW_STATES))
    plot_panels(ctx, "fig09_inflow_models.png", f"Fig. 9: 1° collective step at "
                f"μ = {TABLE4_MU}, four inflow models", body_panels(curves))
    plot_panels(ctx, "fig10_inflow_states.png", f"Fig. 10: inflow states, 1° collective "
                f"step at μ = {TABLE4_MU}", [(v, curves, None) for v in INFLOW_STATES],
                ncols=1)
    return {"mu": TABLE4_MU, "input": f"theta_0 {STEP_DEG:+g} deg",
            "duration_s": ctx.settings.duration, "final_values": finals}
