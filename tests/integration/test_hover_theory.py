"""Hover trim against momentum theory and closed-form blade-element theory."""

import math

import pytest

from heli_fmu.data.config import load_helicopter


@pytest.mark.parametrize("inflow", ["uniform", "dynamic", "updated_drees"])
def test_hover_thrust_and_inflow_agree_with_momentum_theory(get_trim, inflow):
    op = get_trim(inflow)
    h = load_helicopter()
    mr = h.main_rotor
    norm = h.atmosphere.density * mr.disc_area * mr.tip_speed ** 2
    C_W = h.body.mass * h.atmosphere.gravity / norm
    # in hover only the main rotor has a force along body z (the tail rotor's is along y,
    # fuselage and stabilisers see no air), so the thrust balances the weight's body-z
    # component m g cos(Theta) cos(Phi) (eq. 6c). Measured to 2e-10 (the trim's
    # convergence); bound 1e-8.
    tilt = math.cos(op.phi) * math.cos(op.theta)
    assert op.aux["C_T"] == pytest.approx(C_W * tilt, rel=1e-8)
    # momentum theory in hover (eq. 2): measured to 1.5e-10; bound 1e-8
    assert op.aux["lambda_0"] == pytest.approx(math.sqrt(op.aux["C_T"] / 2), rel=1e-8)


def test_hover_collective_matches_blade_element_momentum_theory(get_trim):
    """C_T = (sigma a / 2) int_rc^1 (theta(r) r^2 - lambda r) dr for the trimmed collective
    and inflow; coning changes it by O(beta_0^2) (cos^2 beta in the normal velocity and
    the thrust direction): bound 2 beta_0^2 = 2.7e-3 (measured 1.8e-3)."""
    op = get_trim("uniform")
    mr = load_helicopter().main_rotor
    rc, rr, tw = mr.root_cutout, mr.pitch_reference_radius, mr.twist
    th0 = op.controls[0]
    lam = op.aux["lambda_0"]
    integral = (th0 - tw * rr) * (1 - rc ** 3) / 3 + tw * (1 - rc ** 4) / 4 \
        - lam * (1 - rc ** 2) / 2
    C_T = 0.5 * mr.solidity * mr.lift_slope * integral
    beta_0 = op.x0[12:16].mean()
    assert op.aux["C_T"] == pytest.approx(C_T, rel=2 * beta_0 ** 2)


def test_untrimmable_condition_names_the_residual():
    from heli_fmu.model import HelicopterModel
    from heli_fmu.solvers.trim import TrimError
    heavy = load_helicopter().replace({"body.mass": 60000.0})
    with pytest.raises(TrimError, match=r"largest residual \w+_dot = "):
        HelicopterModel(heavy, inflow="drees").trim()


@pytest.mark.parametrize("inflow", ["uniform", "drees", "updated_drees", "dynamic"])
@pytest.mark.parametrize("mu", [0.0, 0.1])
def test_clockwise_rotor_trims_as_the_mirror_image(inflow, mu):
    """A clockwise rotor (tail rotor thrust to the left) is the mirror image in the
    x-z plane: the same controls (azimuth runs with the rotation) and pitch attitude,
    the opposite bank."""
    from heli_fmu.model import HelicopterModel
    from heli_fmu.solvers.trim import FlightCondition
    h = load_helicopter()
    ccw = HelicopterModel(h, inflow).trim(FlightCondition(mu))
    cw = HelicopterModel(h.replace({"main_rotor.rotation": -1}), inflow).trim(FlightCondition(mu))
    # mirror images solve the same equations: equal to the trim's convergence (1e-8 rad)
    assert max(abs(ccw.controls - cw.controls)) < 1e-8
    assert cw.theta == pytest.approx(ccw.theta, abs=1e-8)
    assert cw.phi == pytest.approx(-ccw.phi, abs=1e-8)
