"""The output vector of a simulation (conventions.OUTPUT_NAMES) from the state."""

from __future__ import annotations

import numpy as np

from . import conventions as C
from .dynamics import derivatives
from .jit import njit
from .rotor.mbc import to_mbc


@njit
def output_vector(x, controls, params_record, out):
    """Fill out (len(OUTPUT_NAMES),) from the state x (kernel parameter record array)."""
    fill_outputs(x, controls, params_record[0], out)


@njit
def fill_outputs(x, controls, p, out):
    """Fill out (len(OUTPUT_NAMES),) from the state x: body and position, the inflow in use,
    multi-blade and individual flap, thrust coefficient."""
    xdot = np.empty(C.N_STATES)
    aux = np.empty(C.N_AUX)
    wk = np.empty((C.N_BLADES, 8))
    derivatives(x, controls, p, False, xdot, aux, wk)
    for i in range(12):
        out[i] = x[i]
    out[12] = aux[C.A_LAM0]
    out[13] = aux[C.A_LAM1C]
    out[14] = aux[C.A_LAM1S]
    mbc = np.empty(4)
    to_mbc(x[C.IBETA:C.IBETA + C.N_BLADES], x[C.IAZIMUTH], mbc)
    for i in range(4):
        out[15 + i] = mbc[i]
    for k in range(C.N_BLADES):
        out[19 + k] = x[C.IBETA + k]
    out[23] = aux[C.A_CT]


N_OUTPUTS = len(C.OUTPUT_NAMES)
assert C.OUTPUT_NAMES[12] == "lambda_0" and C.OUTPUT_NAMES[15] == "beta_0"
assert C.OUTPUT_NAMES[19] == "beta_1" and C.OUTPUT_NAMES[23] == "C_T" and N_OUTPUTS == 24
