"""One Newton step on the momentum equation, eq. (2), for a rotor whose thrust depends
on its own induced inflow: the updated-Drees main rotor and the tail rotor both solve
it. Here in rotor/ so that both rotor/ and inflow/ can import it (inflow/ already
imports rotor/)."""

from __future__ import annotations

import math

from ..jit import njit


@njit(inline="always")
def momentum_newton_step(lam_i, lam, C_T, mu2, slope, eps):
    """The Newton step on F(lam_i) = 2 lam_i V - C_T = 0, V = sqrt(mu2 + lam^2) + eps, for
    the induced inflow lam_i, the total inflow through the disc lam (free stream plus
    lam_i), the thrust coefficient C_T at lam_i, mu2 the squared advance ratio and
    slope = dC_T/dlam_i. The caller subtracts it from lam_i."""
    V = math.sqrt(mu2 + lam * lam) + eps
    F = 2.0 * lam_i * V - C_T
    dF = 2.0 * V + 2.0 * lam_i * lam / V - slope
    return F / dF
