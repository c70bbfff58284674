"""--speed-kt (true airspeed in knots, instead of --mu) and --helicopter NAME_OR_PATH."""

import json
import re
from importlib import resources

import pytest

from cli_helpers import run_cli
from heli_fmu.data.config import load_helicopter

KNOT = 1852.0 / 3600.0          # m/s, the international knot



def one_line_error(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


def slower_rotor_file(tmp_path, factor: float):
    """The paper's helicopter with the main rotor's angular speed times factor."""
    text = resources.files("heli_fmu").joinpath("data/paper_helicopter.toml").read_text()
    main_rotor = text.index("[main_rotor]")
    m = re.compile(r"angular_speed = ([0-9.]+)").search(text, main_rotor)
    omega = float(m.group(1)) * factor
    path = tmp_path / "slow_rotor.toml"
    path.write_text(text[:m.start(1)] + repr(omega) + text[m.end(1):])
    return path


def test_speed_kt_is_mu_of_the_tip_speed(capsys):
    kt = 40.0
    code, out, _ = run_cli(capsys, "trim", "--speed-kt", str(kt), "--json")
    assert code == 0
    tip_speed = load_helicopter().main_rotor.tip_speed
    assert json.loads(out)["mu"] == pytest.approx(kt * KNOT / tip_speed, rel=1e-12)


def test_speed_kt_uses_the_given_helicopter(capsys, tmp_path):
    path = slower_rotor_file(tmp_path, 0.9)
    kt = 40.0
    code, out, _ = run_cli(capsys, "trim", "--speed-kt", str(kt), "--helicopter", str(path),
                           "--json")
    assert code == 0
    tip_speed = load_helicopter(str(path)).main_rotor.tip_speed
    assert tip_speed == pytest.approx(0.9 * load_helicopter().main_rotor.tip_speed)
    assert json.loads(out)["mu"] == pytest.approx(kt * KNOT / tip_speed, rel=1e-12)


def test_speed_kt_and_mu_exclude_each_other(capsys):
    code, _, err = run_cli(capsys, "trim", "--mu", "0.1", "--speed-kt", "40")
    assert code == 2 and "not allowed with argument" in one_line_error(err)


@pytest.mark.parametrize("command", ["trim", "linearize", "simulate"])
def test_speed_kt_out_of_range_is_one_line(capsys, tmp_path, command):
    extra = ["--output", str(tmp_path / "o.csv")] if command == "simulate" else []
    code, _, err = run_cli(capsys, command, "--speed-kt", "1000", *extra)
    line = one_line_error(err)
    assert code == 2 and "--speed-kt 1000" in line and "mu must be in [0, 0.5]" in line
    assert not (tmp_path / "o.csv").exists()


@pytest.mark.parametrize("value", ["-5", "nan", "fast"])
def test_speed_kt_bad_value(capsys, value):
    code, _, err = run_cli(capsys, "trim", "--speed-kt", value)
    assert code == 2 and "--speed-kt" in one_line_error(err)


def test_fmu_run_takes_speed_kt_not_with_mu(capsys, tmp_path):
    code, _, err = run_cli(capsys, "fmu-run", str(tmp_path / "none.fmu"), "--mu", "0",
                           "--speed-kt", "10", "--output", str(tmp_path / "o.csv"))
    assert code == 2 and "not allowed with argument" in one_line_error(err)


def test_fmu_run_checks_speed_kt_before_the_fmu(capsys, tmp_path):
    code, _, err = run_cli(capsys, "fmu-run", str(tmp_path / "none.fmu"), "--speed-kt",
                           "1000", "--output", str(tmp_path / "o.csv"))
    assert code == 2 and "--speed-kt 1000" in one_line_error(err)


@pytest.mark.parametrize("command", ["trim", "linearize", "simulate"])
def test_missing_helicopter_file_is_one_line(capsys, tmp_path, command):
    extra = ["--output", str(tmp_path / "o.csv")] if command == "simulate" else []
    missing = tmp_path / "no_such_helicopter.toml"
    code, _, err = run_cli(capsys, command, "--helicopter", str(missing), *extra)
    line = one_line_error(err)
    assert code == 2 and line.startswith("heli-fmu: error:") and str(missing) in line


def test_a_shipped_helicopter_by_name(capsys):
    """--helicopter bo105: a shipped name (config.load_helicopter), with its own tip speed."""
    kt = 40.0
    code, out, _ = run_cli(capsys, "trim", "--helicopter", "bo105", "--speed-kt", str(kt),
                           "--json")
    assert code == 0
    tip_speed = load_helicopter("bo105").main_rotor.tip_speed
    assert tip_speed != load_helicopter().main_rotor.tip_speed
    assert json.loads(out)["mu"] == pytest.approx(kt * KNOT / tip_speed, rel=1e-12)
