"""The only place that assembles the parts into the state derivatives x' = f(x, U).

State and auxiliary layouts are in conventions.py. The main rotor is four individual
blades (rotor/), the tail rotor, fuselage and stabilisers add their forces (rotor/,
airframe.py) and the rigid body follows eq. (6)-(8) (rigid_body.py).

Blade-body coupling: each blade's flap equation contains the body angular acceleration,
and the body moment contains each blade's flap acceleration; both are linear, so the
seven accelerations (4 flap, 3 angular) are solved together, by eliminating the flap
accelerations into a 3x3 system. With ``frozen`` set (the trim and linearisation inner
loop) the body does not accelerate: omega' = 0 in the flap equations, and the body rates
are what the averaged loads give.
"""

from __future__ import annotations

import math

import numpy as np

from .conventions import (A_CL, A_CM, A_CT, A_LAM0, A_LAM1C, A_LAM1S, A_MU, A_MUZ, A_QMR,
                          A_TTR, DYNAMIC, IAZIMUTH, IBETA, IBETA_DOT, ILAMBDA, IP, IPHI, IPSI,
                          IQ, IR, ITHETA, IU, IV, IW, IXE, IYE, IZE, N_BLADES, UPDATED_DREES)
from .airframe import fuselage_force, stabiliser_loads
from .inflow.drees import drees_coefficients
from .inflow.momentum import momentum_inflow, wind_axes, wind_to_hub
from .inflow.pitt_peters import pitt_peters_rates
from .jit import njit
from .rigid_body import (attitude_rates, earth_velocity, gyroscopic_terms, solve3,
                         translational_rates)
from .rotor.blade_element import blade_aero
from .rotor.flapping import blade_frame, blade_inertia, element_velocity
from .rotor.tail_rotor import tail_rotor_thrust
from .vec3 import add, cross, dot, rot_y, scale

assert N_BLADES == 4, "the blade loops step a quarter turn from blade to blade"


@njit
def hub_kinematics(x, p):
    """Hub velocity and body rates in hub axes, and the inflow geometry.

    Returns (v_hub_h, omega_h, mu, mu_z, cw, sw): mu the advance ratio, mu_z the
    free-stream inflow through the disc (positive down), (cw, sw) the wind azimuth.
    """
    v_b = (x[IU], x[IV], x[IW])
    omega_b = (x[IP], x[IQ], x[IR])
    h = (p.hub_x, p.hub_y, p.hub_z)
    v_hub_b = add(v_b, cross(omega_b, h))
    v_hub_h = rot_y(p.tilt_c, -p.tilt_s, v_hub_b)
    omega_h = rot_y(p.tilt_c, -p.tilt_s, omega_b)
    tip = p.Omega * p.R
    mu, cw, sw = wind_axes(v_hub_h[0] / tip, v_hub_h[1] / tip, p.rotation)
    mu_z = -v_hub_h[2] / tip
    return v_hub_h, omega_h, mu, mu_z, cw, sw


@njit
def thrust_affine(x, controls, p, v_hub_h, omega_h, cw, sw):
    """Rotor thrust as an affine function of a Drees-shaped induced inflow:
    T = T0 + lambda_0 (T_u + k_c T_c + k_s T_s) (N), exact for this blade model."""
    T0 = 0.0
    T_u = 0.0
    T_c = 0.0
    T_s = 0.0
    ca = math.cos(x[IAZIMUTH])
    sa = math.sin(x[IAZIMUTH])
    for k in range(N_BLADES):
        if k > 0:                      # the next blade, a quarter turn on
            ca, sa = -sa, ca
        beta = x[IBETA + k]
        cb = math.cos(beta)
        e_r, e_t, e_b, e_n, n = blade_frame(ca, sa, cb, math.sin(beta), p.rotation)
        V0, V1 = element_velocity(p, e_r, e_t, e_b, e_n, cb, x[IBETA_DOT + k], omega_h,
                                  v_hub_h)
        theta_ref = controls[0] + controls[1] * ca + controls[2] * sa
        s_fn, s_ft, s_rfn, s_rft, t_lam, t_lam_r = blade_aero(
            p, e_t, e_n, cb, V0, V1, theta_ref, 0.0, 0.0, 0.0, ca, sa)
        T0 += cb * s_fn
        T_u += t_lam
        T_c += t_lam_r * (ca * cw + sa * sw)
        T_s += t_lam_r * (sa * cw - ca * sw)
    return T0, T_u, T_c, T_s


@njit
def updated_drees_inflow(T0, T_u, T_c, T_s, norm, mu, mu_z):
    """Mean induced inflow from the instantaneous thrust, eq. (2), with the thrust itself
    depending on the inflow: solved by Newton's method. Returns (lambda_0, k_c, k_s)."""
    lam0 = momentum_inflow(T0 / norm, mu, mu_z)
    k_c, k_s = drees_coefficients(mu, mu_z + lam0)
    for _ in range(60):
        k_c, k_s = drees_coefficients(mu, mu_z + lam0)
        slope = (T_u + k_c * T_c + k_s * T_s) / norm
        C_T = T0 / norm + lam0 * slope
        lam = mu_z + lam0
        V = math.sqrt(mu * mu + lam * lam) + 1e-14
        F = 2.0 * lam0 * V - C_T
        dF = 2.0 * V + 2.0 * lam0 * lam / V - slope
        step = F / dF
        lam0 -= step
        if abs(step) < 1e-15:
            break
    k_c, k_s = drees_coefficients(mu, mu_z + lam0)
    return lam0, k_c, k_s


@njit
def derivatives(x, controls, p, frozen, xdot, aux, wk):
    """x' = f(x, U) for the full state (conventions.STATE_NAMES), SI units.

    Args:
        x: state vector (N_STATES,).
        controls: (theta_0, theta_1c, theta_1s, theta_tr) in rad.
        p: KernelParams.
        frozen: if True the body is held (trim inner loop): omega' = 0 in the flap
            equations; the body entries of xdot are the accelerations the loads give.
        xdot: output, (N_STATES,).
        aux: output, (N_AUX,): C_T, C_L, C_M, inflow in use, mu, mu_z, T_tr, Q_mr.
        wk: work array (N_BLADES, 8).
    """
    v_hub_h, omega_h, mu, mu_z, cw, sw = hub_kinematics(x, p)
    norm = p.norm_force
    # --- inflow in use -----------------------------------------------------------
    if p.inflow == UPDATED_DREES:
        T0, T_u, T_c, T_s = thrust_affine(x, controls, p, v_hub_h, omega_h, cw, sw)
        lam0, k_c, k_s = updated_drees_inflow(T0, T_u, T_c, T_s, norm, mu, mu_z)
        lam1c, lam1s = wind_to_hub(lam0 * k_c, lam0 * k_s, cw, sw)
    else:
        lam0 = x[ILAMBDA]
        lam1c = x[ILAMBDA + 1]
        lam1s = x[ILAMBDA + 2]
    # --- main rotor, blade by blade (hub axes) -------------------------------------
    F_R = (0.0, 0.0, 0.0)
    M_R = (0.0, 0.0, 0.0)
    M_aero = (0.0, 0.0, 0.0)
    thrust = 0.0
    ca = math.cos(x[IAZIMUTH])
    sa = math.sin(x[IAZIMUTH])
    for k in range(N_BLADES):
        if k > 0:                      # the next blade, a quarter turn on
            ca, sa = -sa, ca
        beta = x[IBETA + k]
        beta_dot = x[IBETA_DOT + k]
        cb = math.cos(beta)
        sb = math.sin(beta)
        e_r, e_t, e_b, e_n, n = blade_frame(ca, sa, cb, sb, p.rotation)
        V0, V1 = element_velocity(p, e_r, e_t, e_b, e_n, cb, beta_dot, omega_h, v_hub_h)
        theta_ref = controls[0] + controls[1] * ca + controls[2] * sa
        s_fn, s_ft, s_rfn, s_rft, t_lam, t_lam_r = blade_aero(
            p, e_t, e_n, cb, V0, V1, theta_ref, lam0, lam1c, lam1s, ca, sa)
        F_aero = add(scale(s_fn, e_n), scale(s_ft, e_t))
        s_h = scale(p.e_R, e_r)
        M_hub = add(cross(s_h, F_aero), add(scale(s_rfn, n), scale(s_rft, cross(e_b, e_t))))
        f_inertia, c, F0, M0 = blade_inertia(p, e_r, e_t, e_b, e_n, n, cb, sb, beta_dot,
                                             omega_h)
        thrust += cb * s_fn
        M_aero = add(M_aero, M_hub)
        F_R = add(F_R, add(F_aero, F0))
        M_R = add(M_R, add(M_hub, M0))
        # flap equation I_beta beta'' + c_k . omega' = wk[k, 0]; in body axes, the blade
        # adds -q_k beta'' to the hub force and -c_k beta'' to the hub moment
        c_k = rot_y(p.tilt_c, p.tilt_s, scale(c, n))
        q_k = rot_y(p.tilt_c, p.tilt_s, scale(p.S_beta, e_n))
        wk[k, 0] = s_rfn - p.K_beta * beta + f_inertia
        wk[k, 1] = c_k[0]
        wk[k, 2] = c_k[1]
        wk[k, 3] = c_k[2]
        wk[k, 4] = q_k[0]
        wk[k, 5] = q_k[1]
        wk[k, 6] = q_k[2]
    C_T = thrust / norm
    C_L = M_aero[0] / (norm * p.R)
    C_M = M_aero[1] / (norm * p.R)
    # --- rotor loads to body axes about the CG --------------------------------------
    h = (p.hub_x, p.hub_y, p.hub_z)
    F_Rb = rot_y(p.tilt_c, p.tilt_s, F_R)
    M_Rb = add(rot_y(p.tilt_c, p.tilt_s, M_R), cross(h, F_Rb))
    v_b = (x[IU], x[IV], x[IW])
    omega_b = (x[IP], x[IQ], x[IR])
    # --- tail rotor, fuselage, stabilisers ------------------------------------------
    h_tr = (p.tr_x, p.tr_y, p.tr_z)
    v_tr = add(v_b, cross(omega_b, h_tr))
    T_tr = tail_rotor_thrust(p, v_tr, controls[3])
    F_tr = (0.0, p.rotation * T_tr, 0.0)
    F_f = fuselage_force(p, v_b)
    F_s, M_s = stabiliser_loads(p, v_b, omega_b)
    F = add(add(F_Rb, F_tr), add(F_f, F_s))
    M = add(add(M_Rb, cross(h_tr, F_tr)), M_s)
    # --- blade-body coupling and the rigid body -------------------------------------
    G = gyroscopic_terms(x[IP], x[IQ], x[IR], p.Ixx, p.Iyy, p.Izz, p.Ixz)
    J00, J01, J02 = p.Ixx, 0.0, -p.Ixz
    J10, J11, J12 = 0.0, p.Iyy, 0.0
    J20, J21, J22 = -p.Ixz, 0.0, p.Izz
    b = add(G, M)
    for k in range(N_BLADES):
        c_k = (wk[k, 1], wk[k, 2], wk[k, 3])
        q_k = (wk[k, 4], wk[k, 5], wk[k, 6])
        g_k = add(c_k, cross(h, q_k))    # body moment about the CG is -g_k beta''
        f_k = wk[k, 0] / p.I_beta
        b = add(b, scale(-f_k, g_k))
        if not frozen:
            ib = 1.0 / p.I_beta
            J00 -= g_k[0] * c_k[0] * ib
            J01 -= g_k[0] * c_k[1] * ib
            J02 -= g_k[0] * c_k[2] * ib
            J10 -= g_k[1] * c_k[0] * ib
            J11 -= g_k[1] * c_k[1] * ib
            J12 -= g_k[1] * c_k[2] * ib
            J20 -= g_k[2] * c_k[0] * ib
            J21 -= g_k[2] * c_k[1] * ib
            J22 -= g_k[2] * c_k[2] * ib
    dp, dq, dr = solve3(J00, J01, J02, J10, J11, J12, J20, J21, J22, b[0], b[1], b[2])
    omega_dot = (dp, dq, dr)
    for k in range(N_BLADES):
        c_k = (wk[k, 1], wk[k, 2], wk[k, 3])
        q_k = (wk[k, 4], wk[k, 5], wk[k, 6])
        coupling = 0.0 if frozen else dot(c_k, omega_dot)
        beta_ddot = (wk[k, 0] - coupling) / p.I_beta
        F = add(F, scale(-beta_ddot, q_k))
        xdot[IBETA + k] = x[IBETA_DOT + k]
        xdot[IBETA_DOT + k] = beta_ddot
    du, dv, dw = translational_rates(x[IU], x[IV], x[IW], x[IP], x[IQ], x[IR], x[ITHETA],
                                     x[IPHI], F[0], F[1], F[2], p.mass, p.g)
    dtheta, dphi, dpsi = attitude_rates(x[IP], x[IQ], x[IR], x[ITHETA], x[IPHI])
    xe, ye, ze = earth_velocity(x[IU], x[IV], x[IW], x[ITHETA], x[IPHI], x[IPSI])
    xdot[IU] = du
    xdot[IV] = dv
    xdot[IW] = dw
    xdot[IP] = dp
    xdot[IQ] = dq
    xdot[IR] = dr
    xdot[ITHETA] = dtheta
    xdot[IPHI] = dphi
    xdot[IPSI] = dpsi
    xdot[IXE] = xe
    xdot[IYE] = ye
    xdot[IZE] = ze
    # --- inflow states ---------------------------------------------------------------
    if p.inflow == DYNAMIC:
        d0, dc, ds = pitt_peters_rates(lam0, lam1c, lam1s, C_T, C_L, C_M, mu, mu_z, cw, sw,
                                       p.rotation)
        xdot[ILAMBDA] = p.Omega * d0
        xdot[ILAMBDA + 1] = p.Omega * dc
        xdot[ILAMBDA + 2] = p.Omega * ds
    else:
        xdot[ILAMBDA] = 0.0
        xdot[ILAMBDA + 1] = 0.0
        xdot[ILAMBDA + 2] = 0.0
    xdot[IAZIMUTH] = p.Omega
    aux[A_CT] = C_T
    aux[A_CL] = C_L
    aux[A_CM] = C_M
    aux[A_LAM0] = lam0
    aux[A_LAM1C] = lam1c
    aux[A_LAM1S] = lam1s
    aux[A_MU] = mu
    aux[A_MUZ] = mu_z
    aux[A_TTR] = T_tr
    aux[A_QMR] = p.rotation * M_aero[2]


def work_arrays():
    """Scratch arrays for derivatives(): (xdot, aux, wk)."""
    from .conventions import N_AUX, N_STATES
    return np.zeros(N_STATES), np.zeros(N_AUX), np.zeros((N_BLADES, 8))
