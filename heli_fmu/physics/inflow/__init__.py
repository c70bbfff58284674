"""Inflow models, chosen by name from one registry (inflow_registry.py).

* ``uniform``: lambda_i from the mean thrust by momentum theory (eq. 1-2), no harmonics.
* ``drees``: the same mean, with the Drees first harmonics (eq. 3, physics notes).
* ``updated_drees``: Drees, with lambda_i from the instantaneous thrust at every instant.
* ``dynamic``: three-state Pitt-Peters dynamic inflow (eq. 4-5, notes' corrected matrix).

In trim, uniform and Drees take lambda_0 as an outer-loop unknown; in a time response
they keep their trim values (section 3.3). Updated Drees is algebraic; dynamic inflow is
integrated with the flap. The kernel calls the models from inflow/dispatch.py.
"""

from .registry import NAMES, REGISTRY, InflowModel, by_id, by_name

__all__ = ["NAMES", "REGISTRY", "InflowModel", "by_id", "by_name"]
