"""Helicopter data: the paper's values load in SI, derived quantities, clear errors."""

import math

import pytest

from heli_fmu.config import ConfigError, load_helicopter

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
