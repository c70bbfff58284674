"""Three-state Pitt-Peters dynamic inflow (eq. 4-5 with the notes' corrected matrices).

In wind axes, states {lambda_0, lambda_1s, lambda_1c}, ' = d/d tau (tau = Omega t):

    [M]{lambda}' + [L]^-1 {lambda} = {C_T, C_L, C_M}_aero
    M = diag(8/(3 pi), -16/(45 pi), -16/(45 pi))           (paper, eq. A.3)
    L = Lt diag(1/V_T, 1/V_m, 1/V_m),  X = tan(chi/2)
    Lt = [[1/2, 0, 15 pi X/64], [0, -4/(1+cos chi), 0], [15 pi X/64, 0, -4 cos chi/(1+cos chi)]]
    V_T = sqrt(mu^2 + lambda^2),  V_m = (mu^2 + lambda (lambda + lambda_0)) / V_T,
    chi = atan2(mu, lambda),  lambda = mu_z + lambda_0.

C_L is the roll moment (right wing down), C_M the pitch moment (nose up), both about the
hub, by rho A (Omega R)^2 R. The operator is rotated from wind to hub axes by the wind
azimuth, so sideslip turns the skew coupling with the wind.
"""

from __future__ import annotations

import math

from ..jit import njit
from .momentum import hub_to_wind, wind_to_hub

M_0 = 8.0 / (3.0 * math.pi)
M_1 = -16.0 / (45.0 * math.pi)


@njit
def pitt_peters_rates(lam0, lam1c, lam1s, C_T, C_L, C_M, mu, mu_z, cw, sw, rotation):
    """d/d tau of (lambda_0, lambda_1c, lambda_1s), hub axes."""
    lam = mu_z + lam0
    V_T = math.sqrt(mu * mu + lam * lam)
    if V_T < 1e-6:
        V_T = 1e-6
    V_m = (mu * mu + lam * (lam + lam0)) / V_T
    if V_m < 1e-6:
        V_m = 1e-6
    cos_chi = lam / V_T
    X = mu / (V_T + lam) if V_T + lam > 1e-9 else mu / 1e-9
    k = 15.0 * math.pi / 64.0 * X
    # L with columns scaled by 1/V_T (lambda_0) and 1/V_m (cyclic)
    L00 = 0.5 / V_T
    L02 = k / V_m
    L20 = k / V_T
    L22 = -4.0 * cos_chi / (1.0 + cos_chi) / V_m
    L11 = -4.0 / (1.0 + cos_chi) / V_m
    # states and forcing in wind axes; forcing pair (-C_M, -s C_L) turns like (cos, sin)
    c_w, s_w = hub_to_wind(lam1c, lam1s, cw, sw)
    fc, fs = hub_to_wind(-C_M, -rotation * C_L, cw, sw)
    C_Lw = -fs
    C_Mw = -fc
    # y = L^-1 lambda: the (0, 1c) block is 2x2, the 1s row is scalar
    det = L00 * L22 - L02 * L20
    y0 = (L22 * lam0 - L02 * c_w) / det
    y2 = (-L20 * lam0 + L00 * c_w) / det
    y1 = s_w / L11
    d0 = (C_T - y0) / M_0
    d1s = (C_Lw - y1) / M_1
    d1c = (C_Mw - y2) / M_1
    dc, ds = wind_to_hub(d1c, d1s, cw, sw)
    return d0, dc, ds
