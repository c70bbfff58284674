"""Four-blade multi-blade coordinates (physics notes).

    beta_0 = 1/4 sum beta_k,  beta_1c = 1/2 sum beta_k cos az_k,
    beta_1s = 1/2 sum beta_k sin az_k,  beta_d = 1/4 sum beta_k (-1)^k
    beta_k = beta_0 + beta_1c cos az_k + beta_1s sin az_k + beta_d (-1)^k

with az_k = azimuth + 2 pi (k-1)/4, k = 1..4. beta_d is the paper's alternating mode.
"""

from __future__ import annotations

import math


from ..conventions import N_BLADES
from ..jit import njit


@njit
def to_mbc(beta, azimuth, out):
    """Blade flap angles beta (4,) at blade-1 azimuth -> out = [b0, b1c, b1s, bd]."""
    b0 = 0.0
    b1c = 0.0
    b1s = 0.0
    bd = 0.0
    for k in range(N_BLADES):
        az = azimuth + 2.0 * math.pi * k / N_BLADES
        sign = -1.0 if k % 2 == 0 else 1.0       # (-1)^k for k = 1..4
        b0 += beta[k]
        b1c += beta[k] * math.cos(az)
        b1s += beta[k] * math.sin(az)
        bd += beta[k] * sign
    out[0] = b0 / N_BLADES
    out[1] = 2.0 * b1c / N_BLADES
    out[2] = 2.0 * b1s / N_BLADES
    out[3] = bd / N_BLADES


@njit
def from_mbc(mbc, azimuth, out):
    """Inverse of to_mbc: out = beta (4,)."""
    for k in range(N_BLADES):
        az = azimuth + 2.0 * math.pi * k / N_BLADES
        sign = -1.0 if k % 2 == 0 else 1.0
        out[k] = mbc[0] + mbc[1] * math.cos(az) + mbc[2] * math.sin(az) + mbc[3] * sign
