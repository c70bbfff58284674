"""Flat, numba-friendly parameter record built once from a Helicopter.

The compiled kernels take this NamedTuple; every field is SI. Derived quantities
(flap inertia, spring, normalisations) are computed here from config, not stored in files.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .config import Helicopter

#: Gauss-Legendre points along the aerodynamic span. The blade-element integrands of this
#: model (linear lift, small angles, linear twist and inflow) are polynomials of degree 3
#: in the radius, so 4 points integrate them exactly; tests check that 16 agree.
DEFAULT_STATIONS = 4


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


def kernel_params(heli: Helicopter, inflow: int, stations: int = DEFAULT_STATIONS) -> KernelParams:
    mr, tr = heli.main_rotor, heli.tail_rotor
    x, w = np.polynomial.legendre.leggauss(stations)
    lo, hi = mr.root_cutout, 1.0
    r_bar = 0.5 * (hi - lo) * x + 0.5 * (hi + lo)
    dr = 0.5 * (hi - lo) * w * mr.radius
    hs, vs = heli.horizontal_stabiliser, heli.vertical_stabiliser
    return KernelParams(
        rho=heli.atmosphere.density, g=heli.atmosphere.gravity,
        mass=heli.body.mass, Ixx=heli.body.Ixx, Iyy=heli.body.Iyy, Izz=heli.body.Izz,
        Ixz=heli.body.Ixz,
        R=mr.radius, Omega=mr.angular_speed, a=mr.lift_slope, chord=mr.chord,
        twist=mr.twist, r_ref=mr.pitch_reference_radius,
        e_R=mr.hinge_offset * mr.radius, m_b=mr.blade_mass, S_beta=mr.flap_static_moment,
        I_beta=mr.flap_inertia, K_beta=mr.flap_spring, cd0=mr.profile_drag,
        hub_x=mr.hub_x, hub_y=mr.hub_y, hub_z=mr.hub_z, shaft_tilt=mr.shaft_tilt,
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


def tip_speed(p: KernelParams) -> float:
    return p.Omega * p.R


def revolution_time(p: KernelParams) -> float:
    return 2.0 * math.pi / p.Omega
