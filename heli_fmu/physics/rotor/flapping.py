"""Kinematics and inertial loads of one rigid flapping blade (hinge offset, root spring).

Blade k is a uniform rigid beam from the hinge (at e R on the span axis) to the tip, flap
angle beta positive up. Unit vectors in hub axes, for azimuth az and rotation sign s
(+1 counter-clockwise seen from above, hub z down):

    e_r = (-cos az, s sin az, 0)    span axis of the unflapped blade (az = 0 over the tail)
    e_t = (sin az, s cos az, 0)     direction of motion, d e_r / d az
    e_b = cos(beta) e_r + sin(beta) e_up,  e_n = -sin(beta) e_r + cos(beta) e_up,
    n   = e_r x e_up                flap hinge axis,   e_up = (0, 0, -1).

The acceleration of a blade element at distance d from the hinge is A0 + d A1, with
the hub's linear acceleration and gravity neglected in the blade equation (blade weight
is small against the centrifugal load). The flap equation is the moment of the inertial
forces about the hinge axis n:

    I_beta beta'' + c (n . omega_dot) = M_aero - K_beta beta + f_inertia(beta, beta', omega)

with c = I_beta + S_beta e R cos(beta). With omega = 0 it reduces to
beta'' + (K/I + Omega^2 (1 + 3e/(2(1-e)))) beta = ... for small beta, the in-vacuo
frequency nu_beta of the notes.

The loads the blade puts on the hub are those of its relative motion (Coriolis and
acceleration relative to the body); the rigid-body part is in the helicopter's mass and
inertia (eq. 6-7).
"""

from __future__ import annotations


from ..jit import njit
from ..vec3 import add, axpy, cross, dot, rot_y, scale


@njit
def blade_frame(ca, sa, cb, sb, rotation):
    """Unit vectors (e_r, e_t, e_b, e_n, n) of a blade, hub axes, from the cosine and
    sine of its azimuth (ca, sa) and flap angle (cb, sb)."""
    e_r = (-ca, rotation * sa, 0.0)
    e_t = (sa, rotation * ca, 0.0)
    e_b = (cb * e_r[0], cb * e_r[1], -sb)
    e_n = (-sb * e_r[0], -sb * e_r[1], -cb)
    n = (-e_r[1], e_r[0], 0.0)
    return e_r, e_t, e_b, e_n, n


@njit
def element_velocity(p, e_r, e_t, e_b, e_n, cb, beta_dot, omega_h, v_hub_h):
    """Velocity of the element at distance d from the hinge is V0 + d V1 (m/s, hub axes);
    cb = cos(beta)."""
    s_h = scale(p.e_R, e_r)
    V0 = add(add(v_hub_h, cross(omega_h, s_h)), scale(p.e_R * p.Omega, e_t))
    rel1 = axpy(p.Omega * cb, e_t, scale(beta_dot, e_n))
    V1 = add(cross(omega_h, e_b), rel1)
    return V0, V1


@njit
def blade_inertia(p, e_r, e_t, e_b, e_n, n, cb, sb, beta_dot, omega_h):
    """Inertial terms of one blade.

    Returns:
        f_inertia: inertial flap moment about the hinge, without the omega_dot and
            beta'' terms (N m).
        c: coefficient of (n . omega_dot) and of beta'' in the hub moment (kg m^2).
        F0, M0: hub force and moment about the hub centre of the relative motion,
            without the beta'' term (N, N m, hub axes). The beta'' term adds
            -S_beta e_n beta'' to the force and -c n beta'' to the moment.
    """
    Om = p.Omega
    s_h = scale(p.e_R, e_r)
    v_rel0 = scale(p.e_R * Om, e_t)
    v_rel1 = axpy(Om * cb, e_t, scale(beta_dot, e_n))
    # second derivative of e_b in the hub frame, without the beta'' e_n term
    ebdd = add(scale(-beta_dot * beta_dot, e_b),
               add(scale(-2.0 * Om * beta_dot * sb, e_t), scale(-Om * Om * cb, e_r)))
    D0 = add(scale(2.0, cross(omega_h, v_rel0)), scale(-p.e_R * Om * Om, e_r))
    D1 = add(scale(2.0, cross(omega_h, v_rel1)), ebdd)
    A0 = add(D0, cross(omega_h, cross(omega_h, s_h)))
    A1 = add(D1, cross(omega_h, cross(omega_h, e_b)))
    f_inertia = -p.S_beta * dot(cross(e_b, A0), n) - p.I_beta * dot(cross(e_b, A1), n)
    c = p.I_beta + p.S_beta * p.e_R * cb
    F0 = add(scale(-p.m_b, D0), scale(-p.S_beta, D1))
    M0 = add(scale(-p.m_b, cross(s_h, D0)),
             add(scale(-p.S_beta, add(cross(s_h, D1), cross(e_b, D0))),
                 scale(-p.I_beta, cross(e_b, D1))))
    return f_inertia, c, F0, M0


@njit(inline="always")
def flap_equation(p, beta, s_rfn, f_inertia, c, n, e_n):
    """Terms of the flap equation of one blade, I_beta beta'' + c_k . omega' = rhs.

    Args:
        beta: flap angle (rad).
        s_rfn: aerodynamic flap moment about the hinge (N m, blade_element.blade_aero).
        f_inertia, c: inertial flap moment and coupling coefficient (blade_inertia).
        n, e_n: hinge axis and blade normal (hub axes).

    Returns:
        (rhs, c_k, q_k): rhs = M_aero - K_beta beta + f_inertia (N m); c_k the coupling
        vector and q_k = S_beta e_n, both in body axes; the blade adds -q_k beta'' to
        the hub force and -c_k beta'' to the hub moment.
    """
    c_k = rot_y(p.tilt_c, p.tilt_s, scale(c, n))
    q_k = rot_y(p.tilt_c, p.tilt_s, scale(p.S_beta, e_n))
    return s_rfn - p.K_beta * beta + f_inertia, c_k, q_k
