"""The inflow models, one line each: name, id, label, whether it has states of its own,
whether it is held (lambda_0 a trim unknown, kept at its trim value in a time
response), and the functions that implement it ("module:function" under heli_fmu.physics.inflow).

This module imports nothing of the package and sits outside heli_fmu/physics/inflow/, so
conventions.py can read the names from it without importing the models (which use
conventions' state layout). The kernel cannot call a function from this list at run time (numba), so the models'
functions are called from one place, inflow/dispatch.py, by the ``id`` given here.

Adding an inflow model: a new module in inflow/, one line here, and its branch in
inflow/dispatch.py.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass


@dataclass(frozen=True)
class InflowModel:
    """One inflow model of the registry."""

    name: str             # the one spelling: CLI, FMU enumeration item, CSV, SSP
    id: int               # the kernel's model id (KernelParams.inflow); FMU item id + 1
    label: str            # one line for the FMU enumeration and the docs
    has_states: bool      # lambda_0, lambda_1c, lambda_1s are integrated (x' != 0)
    held: bool            # lambda_0 is a trim unknown and is held in a time response
    functions: tuple      # ("module:function", ...) that implement it, in inflow/

    def function(self, index: int = 0):
        """The Python (or numba) function ``functions[index]``."""
        module, name = self.functions[index].split(":")
        return getattr(importlib.import_module(f"heli_fmu.physics.inflow.{module}"), name)


REGISTRY: tuple[InflowModel, ...] = (
    InflowModel("uniform", 0, "uniform momentum inflow, held at its trim value",
                False, True, ("uniform:uniform_harmonics", "momentum:momentum_inflow")),
    InflowModel("drees", 1, "Drees linear inflow, held at its trim value",
                False, True, ("drees:drees_harmonics", "momentum:momentum_inflow")),
    InflowModel("updated_drees", 2, "Drees inflow updated from the instantaneous thrust",
                False, False, ("updated_drees:updated_drees_in_use",
                               "updated_drees:thrust_affine",
                               "updated_drees:updated_drees_inflow")),
    InflowModel("dynamic", 3, "Pitt-Peters dynamic inflow (three states)",
                True, False, ("pitt_peters:pitt_peters_rates",)),
)
assert [m.id for m in REGISTRY] == list(range(len(REGISTRY)))

NAMES: tuple[str, ...] = tuple(m.name for m in REGISTRY)


def by_name(name: str) -> InflowModel:
    """The model of a name; accepts 'updated-drees' as well as 'updated_drees'."""
    key = name.strip().lower().replace("-", "_")
    for m in REGISTRY:
        if m.name == key:
            return m
    raise ValueError(f"unknown inflow model {name!r}; choose from {', '.join(NAMES)}")


def by_id(model_id: int) -> InflowModel:
    if not 0 <= model_id < len(REGISTRY):
        raise ValueError(f"unknown inflow model id {model_id!r}")
    return REGISTRY[model_id]
