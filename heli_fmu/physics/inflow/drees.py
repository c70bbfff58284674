"""Drees inflow (eq. 3, physics notes), in wind axes:

    lambda_i(r, az') = lambda_0 (1 + k_c r cos az' + k_s r sin az')
    k_c = (4/3) mu [1/(V + lambda) - 1.8 V],   V = sqrt(mu^2 + lambda^2),   k_s = -2 mu

The k_c form equals (4/3)[(1 - 1.8 mu^2) csc(chi) - cot(chi)] with chi = atan(mu/lambda)
and stays finite in hover. lambda = mu_z + lambda_0 is the total inflow.
"""

from __future__ import annotations

import math

from ..jit import njit
from .momentum import wind_to_hub


@njit
def drees_coefficients(mu, lam):
    V = math.sqrt(mu * mu + lam * lam)
    k_c = (4.0 / 3.0) * mu * (1.0 / (V + lam) - 1.8 * V) if V + lam > 1e-12 else 0.0
    k_s = -2.0 * mu
    return k_c, k_s


@njit
def drees_harmonics(lam0, mu, mu_z, cw, sw):
    """(lambda_1c, lambda_1s) in hub axes for a mean induced inflow lam0."""
    k_c, k_s = drees_coefficients(mu, mu_z + lam0)
    return wind_to_hub(lam0 * k_c, lam0 * k_s, cw, sw)
