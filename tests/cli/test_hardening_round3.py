"""Hostile input to the command line, third round (issue 24 items 5, 6, 9, 13, 14, 16):
one clear line and exit status 2 instead of a traceback; streams written in place; a
reader that went away ends the command quietly; long runs bounded and interruptible.

Commands that could run away on a broken version run in a subprocess with a timeout."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from cli_helpers import run_cli

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "heli_fmu" / "data"
SHORT = ["simulate", "--duration", "0.05", "--output-interval", "0.01"]


def one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("heli-fmu") and "error:" in lines[0], err
    return lines[0]


def cli(*args, timeout=120, **kw):
    """python -m heli_fmu.cli in a child, with a timeout."""
    return subprocess.run([sys.executable, "-m", "heli_fmu.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout, **kw)


def shell(command: str, cwd, timeout=120):
    """A shell pipeline with heli-fmu as `H` (this interpreter), in cwd."""
    env = {**os.environ, "H": f"{sys.executable} -m heli_fmu.cli"}
    return subprocess.run(["bash", "-c", command], cwd=cwd, capture_output=True, text=True,
                          timeout=timeout, env=env)


def edit(text: str, section: str, key: str, value: str) -> str:
    """A helicopter file with one key of one section set to ``value`` (TOML text)."""
    out, current, done = [], None, False
    for line in text.splitlines():
        s = line.strip()
        if s.startswith("["):
            current = s.strip("[]")
        elif current == section and s.split("=")[0].strip() == key:
            line, done = f"{key} = {value}", True
        out.append(line)
    assert done, (section, key)
    return "\n".join(out) + "\n"


# --- 6. flap sets (b) and (c): the range checks before the conversion divides -------------

@pytest.mark.parametrize("base", ["bo105", "lynx"])
@pytest.mark.parametrize("key,value,needle", [
    ("hinge_offset", "1.0", "main_rotor.hinge_offset must be <= 0.5, got 1.0"),
    ("hinge_offset", "2.0", "main_rotor.hinge_offset must be <= 0.5, got 2.0"),
    ("angular_speed", "0", "main_rotor.angular_speed must be > 0.0, got 0.0"),
    ("radius", "0", "main_rotor.radius must be > 0.0, got 0.0"),
])
def test_flap_set_conversion_checks_ranges_first(capsys, tmp_path, base, key, value, needle):
    text = (DATA / f"{base}.toml").read_text()
    assert "flap_inertia" in text            # set (b): the conversion divides
    f = tmp_path / "h.toml"
    f.write_text(edit(text, "main_rotor", key, value))
    code, out, err = run_cli(capsys, "trim", "--helicopter", f)
    assert code == 2 and out == ""
    line = one_line(err)
    assert str(f) in line and needle in line


def test_flap_set_c_checks_ranges_first(capsys, tmp_path):
    """Set (c) (Lock number + flap frequency): hinge offset 1 divides by zero too."""
    text = (DATA / "bo105.toml").read_text()
    text = text.replace("flap_inertia = 231.7", "lock_number = 5.0") \
        .replace("flap_spring = 113330.0", "flap_frequency = 1.1")
    f = tmp_path / "c.toml"
    f.write_text(edit(text, "main_rotor", "hinge_offset", "1.0"))
    code, _, err = run_cli(capsys, "trim", "--helicopter", f)
    assert code == 2
    assert "main_rotor.hinge_offset must be <= 0.5" in one_line(err)


def test_flap_set_range_checks_through_a_sweep_spec(tmp_path):
    from heli_fmu.config import ConfigError
    from heli_fmu.sweep.spec import load_spec
    (tmp_path / "h.toml").write_text(edit((DATA / "lynx.toml").read_text(), "main_rotor",
                                          "hinge_offset", "1.0"))
    spec = tmp_path / "s.toml"
    spec.write_text('helicopter = "h.toml"\ninflow = ["drees"]\n[axes]\n'
                    'mu = { start = 0.0, stop = 0.1, num = 2 }\n[compute]\ntrim = true\n')
    with pytest.raises(ConfigError, match="main_rotor.hinge_offset must be <= 0.5"):
        load_spec(spec)


# --- 13. numbers too large for a float, arrays nested too deeply ---------------------------

@pytest.mark.parametrize("value,needle", [
    ("1" + "0" * 400, "body.mass must be finite, got an integer of 401 digits"),
    ("[" * 20000 + "]" * 20000, "nested too deeply"),
    ("[" * 300 + "]" * 300, "body.mass must be a number, got [[[["),    # parsed: quoted short
])
def test_absurd_toml_values_are_one_line(tmp_path, value, needle):
    f = tmp_path / "h.toml"
    f.write_text(edit((DATA / "bo105.toml").read_text(), "body", "mass", value))
    p = cli("trim", "--helicopter", f, timeout=60)
    assert p.returncode == 2, p.stderr[-2000:]
    line = one_line(p.stderr)
    assert needle in line and len(line) < 300


def test_a_long_value_is_quoted_short(capsys, tmp_path):
    f = tmp_path / "h.toml"
    f.write_text(edit((DATA / "bo105.toml").read_text(), "body", "mass",
                      '"' + "x" * 5000 + '"'))
    code, _, err = run_cli(capsys, "trim", "--helicopter", f)
    assert code == 2
    line = one_line(err)
    assert "body.mass must be a number" in line and len(line) < 300
