"""The paper's time-response cases as SSP systems: the ONE list.

Every ``ssp/cases/<name>.ssv`` file and every ``dist/<name>.ssp`` archive is generated
from ``CASES``; the tests run the same list. The numbers (step size and time, advance
ratios, turn rate, durations, azimuth step) are those of ``heli_fmu.studies``, which
``heli_fmu.studies.run`` uses to draw the paper's figures natively; nothing is typed twice.

A case is one helicopter configuration (the paper's, Tables 1-2, ``ssp/helicopters/paper.ssv``)
plus a flight condition (inflow model, advance ratio, turn rate) and one pilot input
(kind, control, size, time) produced by the ControlInputs FMU.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..physics import conventions as C
from ..fmu.harness import Case as RunCase
from ..solvers.inputs import Step
from ..studies import (AZIMUTH_STEP_DEG, COMPARED_INFLOWS, CYCLIC_MUS, DURATION, STEP_DEG,
                       STEP_TIME, TABLE4_MU, TURN_MU, TURN_RATE_DEG_S, TURN_STEP_DEG)
from .control_inputs_interface import INPUT_KINDS  # ControlInputs input_kind values


@dataclass(frozen=True)
class Case(RunCase):
    """One paper case: the harness's Case (flight condition, integration, the step as
    ``steps``, duration; what ``fmu-run`` and the FMU-against-native runs take) with what
    the SSP system adds. SI units: rad, rad/s, s.

    Attributes (besides the harness Case's):
        figure: the paper's figure the case belongs to.
        description: one line for humans.
        control: the control that gets the input (conventions.CONTROLS).
        kind: 'step', 'doublet', '3211' or 'none' (the ControlInputs FMU's input_kind).
        size: input size (rad).
        time: input start (s).
    The name is the file stem of ``ssp/cases/<name>.ssv`` and ``dist/<name>.ssp``.
    """

    figure: str = ""
    description: str = ""
    control: str = "theta_0"
    size: float = 0.0
    time: float = STEP_TIME
    kind: str = "step"

    def __post_init__(self):
        C.inflow_id(self.inflow)
        C.integrator_id(self.integrator)
        if self.control not in C.CONTROLS:
            raise ValueError(f"{self.name}: unknown control {self.control!r}")
        if self.kind not in INPUT_KINDS:
            raise ValueError(f"{self.name}: unknown input kind {self.kind!r}")
        if self.kind == "step" and not self.steps:
            object.__setattr__(self, "steps", (Step(self.control, self.size, self.time),))

    @property
    def helicopter_parameters(self) -> dict:
        """The flight-condition parameters of the Helicopter FMU (besides Tables 1-2): the
        harness's start values, in the order of the .ssv files, and inputs_are_offsets."""
        sv = self.start_values()
        return {**{k: sv[k] for k in ("inflow_model", "mu", "turn_rate", "azimuth_step",
                                      "integrator")},
                "inputs_are_offsets": False}

    @property
    def input_parameters(self) -> dict:
        """The input-law parameters of the ControlInputs FMU (trim values come separately)."""
        return {"input_kind": INPUT_KINDS.index(self.kind),
                "input_control": C.CONTROLS.index(self.control) + 1,  # FMU: 1..4
                "input_time": float(self.time), "input_size": float(self.size)}


def _mu_tag(mu: float) -> str:
    return f"mu{round(mu * 100):03d}"          # 0.05 -> mu005, 0.3 -> mu030


def _paper_case(name, figure, description, inflow, mu, turn_rate, control, size) -> Case:
    return Case(name=name, figure=figure, description=description, inflow=inflow, mu=mu,
                turn_rate=turn_rate, control=control, size=size, duration=DURATION,
                azimuth_step_deg=AZIMUTH_STEP_DEG)


def _cases() -> tuple:
    step = math.radians(STEP_DEG)
    out = [_paper_case("fig04_hover_collective", "Fig. 4",
                       f"hover, dynamic inflow, {STEP_DEG:g} deg collective step",
                       "dynamic", 0.0, 0.0, "theta_0", step)]
    for inflow in C.INFLOW_MODELS:
        out.append(_paper_case(
            f"fig09_collective_{_mu_tag(TABLE4_MU)}_{inflow}", "Fig. 9",
            f"mu = {TABLE4_MU}, {inflow} inflow, {STEP_DEG:g} deg collective step",
            inflow, TABLE4_MU, 0.0, "theta_0", step))
    for fig, control, what in (("fig11", "theta_1c", "lateral"),
                               ("fig12", "theta_1s", "longitudinal")):
        for mu in CYCLIC_MUS:
            for inflow in COMPARED_INFLOWS:
                out.append(_paper_case(
                    f"{fig}_{what}_cyclic_{_mu_tag(mu)}_{inflow}", f"Fig. {fig[3:]}",
                    f"mu = {mu}, {inflow} inflow, {STEP_DEG:g} deg {what} cyclic step",
                    inflow, mu, 0.0, control, step))
    # The paper's text: +5 deg lateral cyclic in the right turn, -5 deg in the left turn
    # (its captions say +5 deg for both; heli-fmu reproduce follows the text too).
    for fig, direction, sign in (("fig13", "left", -1.0), ("fig14", "right", 1.0)):
        for inflow in COMPARED_INFLOWS:
            out.append(_paper_case(
                f"{fig}_{direction}_turn_recovery_{inflow}", f"Fig. {fig[3:]}",
                f"recovery from a steady {direction} {TURN_RATE_DEG_S} deg/s turn at "
                f"mu = {TURN_MU}, {inflow} inflow, {sign * TURN_STEP_DEG:+g} deg lateral "
                f"cyclic step", inflow, TURN_MU, math.radians(sign * TURN_RATE_DEG_S),
                "theta_1c", math.radians(sign * TURN_STEP_DEG)))
    return tuple(out)


CASES: tuple = _cases()
BY_NAME: dict = {c.name: c for c in CASES}


def case(name: str) -> Case:
    """The case of that name; the error lists the valid names."""
    try:
        return BY_NAME[name]
    except KeyError:
        raise KeyError(f"unknown case {name!r}; valid: {', '.join(BY_NAME)}") from None
