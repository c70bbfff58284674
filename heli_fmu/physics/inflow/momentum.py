"""Momentum-theory induced inflow, eq. (2):
lambda_i = C_T / (2 sqrt(mu^2 + (mu_z + lambda_i)^2))."""

from __future__ import annotations

import math

from ..jit import njit


@njit
def wind_axes(mu_x, mu_y, rotation):
    """(mu, cos, sin) of the wind azimuth psi_w: harmonics in wind axes (az' = az - psi_w)
    take forward flight as psi_w = 0. mu_x, mu_y: in-plane hub velocity / tip speed."""
    mu = math.sqrt(mu_x * mu_x + mu_y * mu_y)
    if mu < 1e-12:
        return mu, 1.0, 0.0
    return mu, mu_x / mu, -rotation * mu_y / mu


@njit
def wind_to_hub(c_w, s_w, cw, sw):
    """First-harmonic pair from wind to hub axes (cos, sin components)."""
    return c_w * cw - s_w * sw, c_w * sw + s_w * cw


@njit
def hub_to_wind(c_h, s_h, cw, sw):
    return c_h * cw + s_h * sw, -c_h * sw + s_h * cw


@njit
def momentum_inflow(C_T, mu, mu_z):
    """Solve eq. (2) for lambda_i by Newton's method (any sign of C_T)."""
    li = math.copysign(math.sqrt(0.5 * abs(C_T) + 1e-14), C_T)
    for _ in range(100):
        lam = mu_z + li
        V = math.sqrt(mu * mu + lam * lam) + 1e-14
        F = 2.0 * li * V - C_T
        dF = 2.0 * V + 2.0 * li * lam / V
        if dF < 1e-8:
            dF = 1e-8
        step = F / dF
        li -= step
        if abs(step) < 1e-15:
            break
    return li
