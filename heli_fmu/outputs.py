"""The output vector of a simulation (conventions.OUTPUT_NAMES) from the state."""

from __future__ import annotations

import numpy as np

from . import conventions as C
from .dynamics import derivatives
from .jit import njit
from .rotor.main_rotor import N_WORK
from .rotor.mbc import to_mbc


@njit
def output_vector(x, controls, params_record, out):
    """Fill out (len(OUTPUT_NAMES),) from the state x (kernel parameter record array)."""
    fill_outputs(x, controls, params_record[0], out)


#: output index of each body and position state (conventions.STATE_NAMES[:12])
O_BODY = np.array([C.OUTPUT_NAMES.index(n) for n in C.STATE_NAMES[:C.IBETA]])
O_LAM0, O_LAM1C, O_LAM1S = (C.OUTPUT_NAMES.index(n)
                            for n in ("lambda_0", "lambda_1c", "lambda_1s"))
O_MBC = np.array([C.OUTPUT_NAMES.index(n) for n in C.MBC_NAMES])
O_BLADE = np.array([C.OUTPUT_NAMES.index(f"beta_{k}") for k in range(1, C.N_BLADES + 1)])
O_CT = C.OUTPUT_NAMES.index("C_T")
O_POWER = np.array([C.OUTPUT_NAMES.index(n) for n in C.POWER_NAMES])
A_POWER = np.array([C.AUX_NAMES.index(n) for n in C.POWER_NAMES])
N_OUTPUTS = len(C.OUTPUT_NAMES)


@njit
def fill_outputs(x, controls, p, out):
    """Fill out (len(OUTPUT_NAMES),) from the state x: body and position, the inflow in use,
    multi-blade and individual flap, thrust coefficient, shaft powers (W)."""
    xdot = np.empty(C.N_STATES)
    aux = np.empty(C.N_AUX)
    wk = np.empty((C.N_BLADES, N_WORK))
    derivatives(x, controls, p, False, xdot, aux, wk)
    outputs_from(x, aux, out)


@njit
def outputs_from(x, aux, out):
    """fill_outputs given the auxiliary values aux of derivatives at (x, the controls)."""
    for i in range(O_BODY.shape[0]):
        out[O_BODY[i]] = x[i]
    out[O_LAM0] = aux[C.A_LAM0]
    out[O_LAM1C] = aux[C.A_LAM1C]
    out[O_LAM1S] = aux[C.A_LAM1S]
    mbc = np.empty(4)
    to_mbc(x[C.IBETA:C.IBETA + C.N_BLADES], x[C.IAZIMUTH], mbc)
    for i in range(4):
        out[O_MBC[i]] = mbc[i]
    for k in range(C.N_BLADES):
        out[O_BLADE[k]] = x[C.IBETA + k]
    out[O_CT] = aux[C.A_CT]
    for i in range(O_POWER.shape[0]):
        out[O_POWER[i]] = aux[A_POWER[i]]
