"""Uniform inflow: lambda_0 from the mean thrust by momentum theory (eq. 1-2,
momentum.momentum_inflow), no first harmonics."""

from __future__ import annotations

from ..jit import njit


@njit
def uniform_harmonics(lam0, mu, mu_z, cw, sw):
    """(lambda_1c, lambda_1s) of uniform inflow: none."""
    return 0.0, 0.0
