"""Pilot input shapes added to the trim controls: step, doublet, 3-2-1-1.

Kept apart from ``simulate`` so that light users (the ControlInputs FMU of the SSP
package) get the one definition of each input law without importing the compiled
physics (numba). ``simulate`` re-exports these names.

Every shape has ``value(t)`` (rad, the offset from trim at time t in s) and
``change_times()`` (s, where the value jumps). A jump at time T is taken as reached at
t >= T - 1e-9 s, so a communication point computed in floating point still sees it
(input_law.py, the law the FMU runs use too).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


from ..physics import conventions as C
from .input_law import REACHED_TOLERANCE, reached


@dataclass(frozen=True)
class Step:
    """A step of size (rad) in one control at a time (s)."""

    control: str
    size: float
    time: float = 0.0

    def __post_init__(self):
        _check_input(self.control, self.size, self.time)

    def value(self, t: float) -> float:
        return self.size if reached(t, self.time) else 0.0

    def change_times(self) -> tuple:
        return (self.time,)


@dataclass(frozen=True)
class _PulseTrain:
    """Pulses of alternating sign, ``PULSES`` = (length in widths, sign) each, starting at
    time with +size."""

    control: str
    size: float
    time: float = 0.0
    width: float = 1.0
    PULSES = ()
    NAME = ""

    def __post_init__(self):
        _check_input(self.control, self.size, self.time)
        if not (math.isfinite(self.width) and self.width > 0):
            raise ValueError(f"{self.NAME} width must be positive, got {self.width!r}")

    def _edges(self) -> list:
        edges = [0.0]
        for length, _ in self.PULSES:
            edges.append(edges[-1] + length * self.width)
        return edges

    def value(self, t: float) -> float:
        tau = t - self.time + REACHED_TOLERANCE
        edges = self._edges()
        for (_, sign), lo, hi in zip(self.PULSES, edges, edges[1:]):
            if lo <= tau < hi:
                return sign * self.size
        return 0.0

    def change_times(self) -> tuple:
        return tuple(self.time + e for e in self._edges())


@dataclass(frozen=True)
class Doublet(_PulseTrain):
    """+size for width seconds from time, then -size for width seconds."""

    width: float = 1.0
    PULSES = ((1, 1.0), (1, -1.0))
    NAME = "doublet"


@dataclass(frozen=True)
class Multistep3211(_PulseTrain):
    """3-2-1-1: +size, -size, +size, -size for 3, 2, 1, 1 times width seconds."""

    width: float = 0.5
    PULSES = ((3, 1.0), (2, -1.0), (1, 1.0), (1, -1.0))
    NAME = "3-2-1-1"


def _check_input(control, size, time):
    if control not in C.CONTROLS:
        raise ValueError(f"unknown control {control!r}; choose from {', '.join(C.CONTROLS)}")
    if not math.isfinite(size) or not math.isfinite(time) or time < 0:
        raise ValueError(f"input on {control} needs a finite size and a time >= 0")


def parse_step(text: str) -> Step:
    """'theta_0=1.0@0.5' -> Step(theta_0, 1 deg in rad, at 0.5 s)."""
    try:
        name, rest = text.split("=", 1)
        size, _, at = rest.partition("@")
        size_deg = float(size)
        t = float(at) if at else 0.0
    except ValueError:
        raise ValueError(f"step {text!r} is not of the form CONTROL=DEG@SECONDS "
                         f"(for example theta_0=1.0@0.5)") from None
    return Step(name.strip(), math.radians(size_deg), t)
