"""Helicopter data: the paper's values load in SI, derived quantities, clear errors."""

import copy
import math
import tomllib

import numpy as np
import pytest

from heli_fmu.data.config import ConfigError, helicopter_from_dict, load_helicopter
from heli_fmu.physics.kernel_params import kernel_params

PAPER_TOML = load_helicopter.__globals__["resources"].files("heli_fmu").joinpath(
    "data/paper_helicopter.toml").read_text()


def test_tables_1_and_2_load_in_si():
    h = load_helicopter()
    assert h.main_rotor.radius == 6.6 and h.main_rotor.angular_speed == 32.88
    assert h.main_rotor.twist == pytest.approx(math.radians(-12.0))
    assert h.body.mass == 4500.0 and h.body.Ixz == 3700.0
    assert (h.tail_rotor.hub_x, h.tail_rotor.hub_z) == (-7.9, -2.0)
    assert h.main_rotor.tip_speed == pytest.approx(217.0, abs=0.1)
    assert h.main_rotor.solidity == pytest.approx(0.0965, abs=1e-4)


def test_lock_number_and_spring_follow_from_the_chosen_blade():
    mr = load_helicopter().main_rotor
    # notes: the 5.23 Hz collective mode gives zeta ~ 0.40 and gamma ~ 7
    assert mr.lock_number(1.225) == pytest.approx(7.0, abs=0.05)
    e = mr.hinge_offset
    nu2 = 1 + 1.5 * e / (1 - e) + mr.flap_spring / (mr.flap_inertia * mr.angular_speed ** 2)
    assert math.sqrt(nu2) == pytest.approx(1.09, rel=1e-12)
    assert mr.flap_spring > 0


def _write(tmp_path, text):
    f = tmp_path / "h.toml"
    f.write_text(text)
    return f


def test_unknown_key_lists_the_valid_ones(tmp_path):
    f = _write(tmp_path, PAPER_TOML.replace("chord = 0.5", "chord = 0.5\ncord = 1.0"))
    with pytest.raises(ConfigError, match=r"unknown key main_rotor.cord; valid: radius"):
        load_helicopter(f)


def test_negative_mass_is_rejected(tmp_path):
    f = _write(tmp_path, PAPER_TOML.replace("mass = 4500.0", "mass = -4500.0"))
    with pytest.raises(ConfigError, match=r"body.mass must be > 0"):
        load_helicopter(f)


def test_malformed_toml_and_missing_section(tmp_path):
    with pytest.raises(ConfigError, match="not valid TOML"):
        load_helicopter(_write(tmp_path, "[body\nmass = 1"))
    with pytest.raises(ConfigError, match=r"missing section \[atmosphere\]"):
        load_helicopter(_write(tmp_path, "[body]\nmass = 1.0\n"))
    with pytest.raises(ConfigError, match=r"^h.toml: body must be a section \[body\], got 5$"):
        helicopter_from_dict(tomllib.loads(PAPER_TOML) | {"body": 5}, "h.toml")


def test_flap_frequency_below_the_hinge_offset_alone(tmp_path):
    f = _write(tmp_path, PAPER_TOML.replace("flap_frequency = 1.09", "flap_frequency = 1.02"))
    with pytest.raises(ConfigError, match="below 1.0801"):
        load_helicopter(f)


def test_replace_validates_dotted_names():
    h = load_helicopter()
    h2 = h.replace({"body.mass": 4000.0})
    assert h2.body.mass == 4000.0 and h.body.mass == 4500.0
    with pytest.raises(ConfigError, match="unknown parameter 'body.weight'"):
        h.replace({"body.weight": 1.0})
    with pytest.raises(ConfigError, match="main_rotor.blades must be 4"):
        h.replace({"main_rotor.blades": 3})


# --- the flap sets -----------------------------------------------------------------------

PAPER = tomllib.loads(PAPER_TOML)
FLAP_A = ("blade_mass", "hinge_offset", "flap_frequency")
KERNEL_FLAP = ("I_beta", "K_beta", "S_beta", "m_b", "e_R")


def _with(main_rotor=None, drop=(), source="h.toml", **sections):
    """The paper's file as a dict, main_rotor keys replaced or dropped, sections merged."""
    data = copy.deepcopy(PAPER)
    for k in drop:
        del data["main_rotor"][k]
    data["main_rotor"].update(main_rotor or {})
    for s, values in sections.items():
        data.setdefault(s, {}).update(values)
    return helicopter_from_dict(data, source)


def _kernel_flap(heli):
    p = kernel_params(heli, 1)
    return [getattr(p, f) for f in KERNEL_FLAP]


def test_flap_set_a_to_b_gives_the_same_kernel_values():
    paper = load_helicopter()
    mr = paper.main_rotor
    b = _with({"flap_inertia": mr.flap_inertia, "flap_spring": mr.flap_spring,
               "hinge_offset": mr.hinge_offset}, drop=FLAP_A)
    assert _kernel_flap(b) == pytest.approx(_kernel_flap(paper), rel=1e-12)


def test_flap_sets_c_and_b_agree():
    c = _with({"lock_number": 6.0, "flap_frequency": 1.12}, drop=FLAP_A)
    mr = c.main_rotor
    assert mr.hinge_offset == 0.0                    # the centre-spring blade by default
    assert mr.lock_number(PAPER["atmosphere"]["density"]) == pytest.approx(6.0, rel=1e-12)
    b = _with({"flap_inertia": mr.flap_inertia, "flap_spring": mr.flap_spring}, drop=FLAP_A)
    assert b.main_rotor.flap_frequency == pytest.approx(1.12, rel=1e-12)
    assert _kernel_flap(b) == pytest.approx(_kernel_flap(c), rel=1e-12)
    p = kernel_params(c, 1)                          # the uniform blade over the span
    assert p.m_b == pytest.approx(3 * p.I_beta / (p.R - p.e_R) ** 2, rel=1e-12)
    assert p.S_beta == pytest.approx(p.m_b * (p.R - p.e_R) / 2, rel=1e-12)


@pytest.mark.parametrize("R,omega,c,a,inertia,spring,nu,gamma", [
    (4.91, 44.4, 0.27, 6.113, 231.7, 113330.0, 1.117, 5.07),      # Bo105
    (6.4, 35.63, 0.391, 6.0, 678.14, 166352.0, 1.092, 7.11),       # Lynx
])
def test_padfield_flap_data_give_their_published_frequency_and_lock_number(
        R, omega, c, a, inertia, spring, nu, gamma):
    """Padfield's configuration table (Helisim; rho 1.225)."""
    mr = _with({"radius": R, "angular_speed": omega, "chord": c, "lift_slope": a,
                "flap_inertia": inertia, "flap_spring": spring}, drop=FLAP_A).main_rotor
    assert mr.flap_frequency == pytest.approx(nu, abs=5e-4)
    assert mr.lock_number(1.225) == pytest.approx(gamma, abs=5e-3)


@pytest.mark.parametrize("extra,drop", [
    ({"flap_inertia": 900.0}, ()),                            # (a) + part of (b)
    ({"lock_number": 7.0}, ("blade_mass",)),                  # (c) + a hinge offset: fine
    ({"flap_inertia": 900.0, "lock_number": 7.0}, FLAP_A),    # (b) + (c)
    ({}, ("blade_mass",)),                                    # an incomplete (a)
])
def test_a_mixture_of_flap_sets_is_one_line_naming_the_sets(extra, drop):
    if extra == {"lock_number": 7.0}:
        assert _with(extra, drop=drop).main_rotor.hinge_offset == 0.1
        return
    with pytest.raises(ConfigError) as err:
        _with(extra, drop=drop)
    msg = str(err.value)
    assert msg.startswith("h.toml: main_rotor flap properties") and "\n" not in msg
    assert "(a) blade_mass + hinge_offset + flap_frequency" in msg
    assert "(b) flap_inertia + flap_spring [+ hinge_offset]" in msg


# --- units, ranges and file names in the messages -------------------------------------------

@pytest.mark.parametrize("section,bare", [("main_rotor", "twist"), ("main_rotor", "shaft_tilt"),
                                          ("tail_rotor", "twist"), ("tail_rotor", "delta3"),
                                          ("horizontal_stabiliser", "incidence")])
def test_a_bare_angle_key_names_the_right_one(section, bare):
    data = copy.deepcopy(PAPER)
    data[section].pop(bare + "_deg", None)
    data[section][bare] = -8.0
    with pytest.raises(ConfigError, match=rf"^h.toml: {section}.{bare}: angles are given in "
                                          rf"degrees: use {bare}_deg$"):
        helicopter_from_dict(data, "h.toml")


@pytest.mark.parametrize("key,value,needle", [
    ("shaft_tilt_deg", 30.0, "main_rotor.shaft_tilt_deg = 30 is outside the plausible range "
                             "-15..15 deg"),
    ("twist_deg", -31.0, "main_rotor.twist_deg = -31 is outside the plausible range -30..30 deg"),
    ("hub_z", 1.48, "main_rotor.hub_z = 1.48 puts the hub below the CG"),
    ("angular_speed", 60.0, "main_rotor tip speed angular_speed * radius = 396 m/s is outside"),
    ("induced_power_factor", 1.7, "main_rotor.induced_power_factor = 1.7 is outside the "
                                  "plausible range 1..1.5"),
    ("chord", "0.5", "main_rotor.chord must be a number, got '0.5'"),
])
def test_range_and_type_errors_name_file_key_value_and_range(key, value, needle):
    with pytest.raises(ConfigError) as err:
        _with({key: value}, source="bo105.toml")
    assert str(err.value).startswith("bo105.toml: ") and needle in str(err.value)


def test_the_lock_number_of_any_set_is_checked():
    with pytest.raises(ConfigError, match=r"Lock number .* = 0.499\d* is outside .* 1..20"):
        _with({"blade_mass": 81.0 * 7.0 / 0.5})
    with pytest.raises(ConfigError, match=r"main_rotor.lock_number = 25.0 is outside"):
        _with({"lock_number": 25.0, "flap_frequency": 1.1}, drop=FLAP_A)


def test_a_stabiliser_incidence_in_degrees_becomes_radians_and_defaults_to_zero():
    h = _with(horizontal_stabiliser={"incidence_deg": 2.0})
    assert h.horizontal_stabiliser.incidence == pytest.approx(math.radians(2.0))
    p = kernel_params(h, 1)
    assert p.ht_incidence == h.horizontal_stabiliser.incidence and p.vf_incidence == 0.0


def test_the_new_airframe_keys_default_to_the_papers_model():
    p = kernel_params(load_helicopter(), 1)
    assert (p.kappa, p.tr_delta3, p.tr_lock, p.tr_cd0, p.tr_nu_beta) == (1.0, 0.0, 0.0, 0.0, 1.0)
    assert (p.wake_ht, p.wake_fus, len(p.fus_alpha), len(p.fus_beta)) == (0.0, 0.0, 0, 0)
    assert p.record[0]["fus_n_alpha"] == 0 and p.record[0]["fus_n_beta"] == 0


# --- fuselage tables and the wake --------------------------------------------------------------

TABLES = {"reference_area": 10.0, "reference_length": 8.0, "alpha_deg": [-10.0, 0.0, 10.0],
          "drag_coefficient": [0.05, 0.04, 0.05], "lift_coefficient": [-0.1, 0.0, 0.1]}


def test_fuselage_tables_reach_the_kernel_record_padded():
    h = _with(fuselage=TABLES)
    p = kernel_params(h, 1)
    assert p.fus_alpha == pytest.approx(np.radians(TABLES["alpha_deg"]))
    assert list(p.fus_cm) == [0.0, 0.0, 0.0]          # a coefficient not given is zero
    rec = p.record[0]
    assert rec["fus_n_alpha"] == 3 and list(rec["fus_cd"][:4]) == [0.05, 0.04, 0.05, 0.0]
    assert (rec["fus_S_ref"], rec["fus_l_ref"]) == (10.0, 8.0)


@pytest.mark.parametrize("change,needle", [
    ({"alpha_deg": [0.0, -10.0, 10.0]}, "fuselage.alpha_deg must be strictly increasing"),
    ({"lift_coefficient": [0.0, 0.1]}, "fuselage.lift_coefficient has 2 values, "
                                       "fuselage.alpha_deg 3"),
    ({"alpha_deg": [float(i) for i in range(-20, 13)], "drag_coefficient": [0.0] * 33,
      "lift_coefficient": [0.0] * 33}, "has 33 points; at most 32"),
    ({"reference_area": 0.0}, "fuselage.reference_area must be > 0 with the fuselage tables"),
    ({"side_force_coefficient": [0.1]}, "fuselage.side_force_coefficient needs the grid "
                                        "fuselage.beta_deg"),
    ({"alpha": [0.0, 1.0, 2.0]}, "fuselage.alpha: angles are given in degrees: use alpha_deg"),
    ({"drag_coefficient": 0.05}, "fuselage.drag_coefficient must be a list of numbers"),
])
def test_bad_fuselage_tables_are_one_line(change, needle):
    with pytest.raises(ConfigError) as err:
        _with(fuselage=TABLES | change)
    assert needle in str(err.value) and "\n" not in str(err.value)


def test_wake_factors_are_checked_and_optional():
    assert _with(wake={"fuselage_factor": 1.0}).wake.fuselage_factor == 1.0
    with pytest.raises(ConfigError, match=r"wake.horizontal_stabiliser_factor = 3.0 is outside"):
        _with(wake={"horizontal_stabiliser_factor": 3.0})


# --- shipped helicopters by name -----------------------------------------------------------------

def test_shipped_names_and_paths():
    assert load_helicopter("paper") == load_helicopter()
    with pytest.raises(ConfigError, match=r"unknown helicopter 'bo106': give a file or one of "
                                          r"paper"):
        load_helicopter("bo106")


@pytest.mark.parametrize("name", ["bo105", "lynx"])
def test_the_shipped_helicopters_load(name):
    from heli_fmu.data.config import helicopter_names
    assert name in helicopter_names()
    assert load_helicopter(name).main_rotor.blades == 4
