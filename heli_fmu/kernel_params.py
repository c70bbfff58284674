"""Flat parameter set built once from a Helicopter, for the kernels.

``KernelParams`` is a NamedTuple (every field SI) for the Python side; its ``record``
field holds the same numbers as a one-element numpy structured array, which is what the
compiled kernels take: numba passes an array in well under a microsecond, where unboxing
a 50-field tuple costs several. Derived quantities (flap inertia, spring,
normalisations) are computed here from config, not stored in files.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .config import Helicopter
from .jit import JIT_DISABLED

#: Gauss-Legendre points along the aerodynamic span. The blade-element integrands of this
#: model (linear lift, small angles, linear twist and inflow) are polynomials of degree 3
#: in the radius, so 4 points integrate them exactly; tests check that 16 agree.
DEFAULT_STATIONS = 4
MAX_STATIONS = 32


class KernelParams(NamedTuple):
    rho: float
    g: float
    mass: float
    Ixx: float
    Iyy: float
    Izz: float
    Ixz: float
    # main rotor
    R: float
    Omega: float
    a: float
    chord: float
    twist: float
    r_ref: float
    e_R: float          # hinge offset (m)
    m_b: float          # blade mass (kg)
    S_beta: float       # first mass moment about the hinge (kg m)
    I_beta: float       # flap inertia about the hinge (kg m^2)
    K_beta: float       # root spring (N m / rad)
    cd0: float
    hub_x: float
    hub_y: float
    hub_z: float
    shaft_tilt: float
    tilt_c: float       # cos(shaft_tilt)
    tilt_s: float       # sin(shaft_tilt)
    rotation: float     # +1 counter-clockwise, -1 clockwise (seen from above)
    norm_force: float   # rho A (Omega R)^2
    r_bar: np.ndarray   # Gauss stations, fraction of R
    dr: np.ndarray      # Gauss weights times R (m)
    # tail rotor
    tr_R: float
    tr_Omega: float
    tr_sigma: float
    tr_a: float
    tr_twist: float
    tr_r_ref: float
    tr_x: float
    tr_y: float
    tr_z: float
    # airframe
    fus_f: float
    ht_S: float
    ht_a: float
    ht_x: float
    ht_y: float
    ht_z: float
    vf_S: float
    vf_a: float
    vf_x: float
    vf_y: float
    vf_z: float
    # inflow model id (conventions.INFLOW_MODELS)
    inflow: int
    #: the same numbers as a one-element structured array, for the kernels (see record())
    record: np.ndarray = None


_SCALAR_FIELDS = [f for f in KernelParams._fields if f not in ("r_bar", "dr", "record")]
#: the one dtype object of every record: numba's dispatcher types a structured array fast
#: only for a dtype object it has seen (an equal but new dtype object costs about 2 us
#: more at every kernel call, measured)
RECORD_DTYPE = np.dtype([(f, "i8" if f == "inflow" else "f8") for f in _SCALAR_FIELDS]
                        + [("n_stations", "i8"), ("r_bar", "f8", (MAX_STATIONS,)),
                           ("dr", "f8", (MAX_STATIONS,))], align=True)


def record(p: KernelParams) -> np.ndarray:
    """One-element structured array (RECORD_DTYPE) with every field of p; the span
    stations are padded to MAX_STATIONS with n_stations giving the count. With the kernels
    running as plain Python (HELI_FMU_NO_JIT) it is a recarray, so that fields read as
    attributes there."""
    rec = np.zeros(1, dtype=RECORD_DTYPE)
    for f in _SCALAR_FIELDS:
        rec[0][f] = getattr(p, f)
    n = len(p.r_bar)
    rec[0]["n_stations"] = n
    rec[0]["r_bar"][:n] = p.r_bar
    rec[0]["dr"][:n] = p.dr
    return np.rec.array(rec) if JIT_DISABLED else rec


def with_values(p: KernelParams, **changes) -> KernelParams:
    """p with some fields changed, its record rebuilt."""
    q = p._replace(**changes)
    return q._replace(record=record(q))


def kernel_params(heli: Helicopter, inflow: int, stations: int = DEFAULT_STATIONS) -> KernelParams:
    if not 2 <= stations <= MAX_STATIONS:
        raise ValueError(f"blade stations must be between 2 and {MAX_STATIONS}, got {stations}")
    mr, tr = heli.main_rotor, heli.tail_rotor
    x, w = np.polynomial.legendre.leggauss(stations)
    lo, hi = mr.root_cutout, 1.0
    r_bar = 0.5 * (hi - lo) * x + 0.5 * (hi + lo)
    dr = 0.5 * (hi - lo) * w * mr.radius
    hs, vs = heli.horizontal_stabiliser, heli.vertical_stabiliser
    p = KernelParams(
        rho=heli.atmosphere.density, g=heli.atmosphere.gravity,
        mass=heli.body.mass, Ixx=heli.body.Ixx, Iyy=heli.body.Iyy, Izz=heli.body.Izz,
        Ixz=heli.body.Ixz,
        R=mr.radius, Omega=mr.angular_speed, a=mr.lift_slope, chord=mr.chord,
        twist=mr.twist, r_ref=mr.pitch_reference_radius,
        e_R=mr.hinge_offset * mr.radius, m_b=mr.blade_mass, S_beta=mr.flap_static_moment,
        I_beta=mr.flap_inertia, K_beta=mr.flap_spring, cd0=mr.profile_drag,
        hub_x=mr.hub_x, hub_y=mr.hub_y, hub_z=mr.hub_z, shaft_tilt=mr.shaft_tilt,
        tilt_c=math.cos(mr.shaft_tilt), tilt_s=math.sin(mr.shaft_tilt),
        rotation=float(mr.rotation),
        norm_force=heli.atmosphere.density * mr.disc_area * mr.tip_speed ** 2,
        r_bar=np.ascontiguousarray(r_bar), dr=np.ascontiguousarray(dr),
        tr_R=tr.radius, tr_Omega=tr.angular_speed, tr_sigma=tr.solidity, tr_a=tr.lift_slope,
        tr_twist=tr.twist, tr_r_ref=tr.pitch_reference_radius,
        tr_x=tr.hub_x, tr_y=tr.hub_y, tr_z=tr.hub_z,
        fus_f=heli.fuselage.flat_plate_area,
        ht_S=hs.area, ht_a=hs.lift_slope, ht_x=hs.x, ht_y=hs.y, ht_z=hs.z,
        vf_S=vs.area, vf_a=vs.lift_slope, vf_x=vs.x, vf_y=vs.y, vf_z=vs.z,
        inflow=int(inflow),
    )
    return p._replace(record=record(p))
