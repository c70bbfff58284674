"""Pilot input shapes added to the trim controls: step, doublet, 3-2-1-1.

Kept apart from ``simulate`` so that light users (the ControlInputs FMU of the SSP
package) get the one definition of each input law without importing the compiled
physics (numba). ``simulate`` re-exports these names.

Every shape has ``value(t)`` (rad, the offset from trim at time t in s) and
``change_times()`` (s, where the value jumps). A jump at time T is taken as reached at
t >= T - 1e-9 s, so a communication point computed in floating point still sees it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import conventions as C


@dataclass(frozen=True)
class Step:
    """A step of size (rad) in one control at a time (s)."""

    control: str
    size: float
    time: float = 0.0

    def __post_init__(self):
        _check_input(self.control, self.size, self.time)

    def value(self, t: float) -> float:
        return self.size if t >= self.time - 1e-9 else 0.0

    def change_times(self) -> tuple:
        return (self.time,)


@dataclass(frozen=True)
class Doublet:
    """+size for width seconds from time, then -size for width seconds."""

    control: str
    size: float
    time: float = 0.0
    width: float = 1.0

    def __post_init__(self):
        _check_input(self.control, self.size, self.time)
        if not (math.isfinite(self.width) and self.width > 0):
            raise ValueError(f"doublet width must be positive, got {self.width!r}")

    def value(self, t: float) -> float:
        tau = t - self.time + 1e-9
        if tau < 0 or tau >= 2 * self.width:
            return 0.0
        return self.size if tau < self.width else -self.size

    def change_times(self) -> tuple:
        return (self.time, self.time + self.width, self.time + 2 * self.width)


@dataclass(frozen=True)
class Multistep3211:
    """3-2-1-1: +size, -size, +size, -size for 3, 2, 1, 1 times width seconds."""

    control: str
    size: float
    time: float = 0.0
    width: float = 0.5

    def __post_init__(self):
        _check_input(self.control, self.size, self.time)
        if not (math.isfinite(self.width) and self.width > 0):
            raise ValueError(f"3-2-1-1 width must be positive, got {self.width!r}")

    def value(self, t: float) -> float:
        tau = t - self.time + 1e-9
        edges = np.cumsum([0, 3, 2, 1, 1]) * self.width
        for i in range(4):
            if edges[i] <= tau < edges[i + 1]:
                return self.size if i % 2 == 0 else -self.size
        return 0.0

    def change_times(self) -> tuple:
        return tuple(self.time + e * self.width for e in (0, 3, 5, 6, 7))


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
