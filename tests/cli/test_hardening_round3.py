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


# --- 16. a name ending in / that is no directory -------------------------------------------

def test_output_with_a_trailing_slash_is_no_directory(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli(capsys, *SHORT, "--output", "trailing/")
    assert code == 2
    assert "cannot write trailing/: no such directory" in one_line(err)
    assert list(tmp_path.iterdir()) == []


def test_output_with_a_trailing_slash_on_a_file(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("a.csv").write_text("keep\n")
    code, _, err = run_cli(capsys, *SHORT, "--output", "a.csv/")
    assert code == 2 and "no such directory" in one_line(err)
    assert Path("a.csv").read_text() == "keep\n"


# --- 5. /dev/stdout and /dev/stderr: the open stream, written in place ----------------------

@pytest.mark.parametrize("device,redirect", [("/dev/stdout", ">>"), ("/dev/stderr", "2>>")])
def test_dev_stdout_appends_to_a_log(tmp_path, device, redirect):
    log = tmp_path / "log.txt"
    log.write_text("earlier line\n")
    p = shell(f"$H {' '.join(SHORT)} --output {device} {redirect} log.txt", tmp_path)
    assert p.returncode == 0, p.stderr[-2000:]
    text = log.read_text()
    assert text.startswith("earlier line\ntime,u,"), text[:200]
    assert text.count("time,u,") == 1 and len(text.splitlines()) == 1 + 7
    assert sorted(x.name for x in tmp_path.iterdir()) == ["log.txt"]


def test_dev_stdout_into_a_pipe(tmp_path):
    p = shell(f"$H {' '.join(SHORT)} --output /dev/stdout | cat", tmp_path)
    assert p.returncode == 0, p.stderr[-2000:]
    assert p.stdout.startswith("time,u,") and len(p.stdout.splitlines()) == 7
    assert "wrote /dev/stdout: 6 rows" in p.stderr        # the summary is not in the CSV
    assert list(tmp_path.iterdir()) == []


def test_dev_stderr_into_a_pipe(tmp_path):
    p = shell(f"$H {' '.join(SHORT)} --output /dev/stderr 2>&1 >/dev/null | cat", tmp_path)
    assert p.returncode == 0, p.stderr[-2000:]
    assert p.stdout.startswith("time,u,") and len(p.stdout.splitlines()) == 7


def test_dev_fd_symlink_is_the_descriptor(tmp_path):
    (tmp_path / "out").symlink_to("/dev/fd/1")
    (tmp_path / "log.txt").write_text("earlier line\n")
    p = shell(f"$H {' '.join(SHORT)} --output out >> log.txt", tmp_path)
    assert p.returncode == 0, p.stderr[-2000:]
    assert (tmp_path / "out").is_symlink()
    assert (tmp_path / "log.txt").read_text().startswith("earlier line\ntime,u,")


def test_closed_descriptor_is_an_error(tmp_path):
    p = shell(f"$H {' '.join(SHORT)} --output /dev/fd/7", tmp_path)
    assert p.returncode == 2
    assert "cannot write /dev/fd/7: descriptor 7 is not open" in one_line(p.stderr)


# --- 14. a reader that went away; a closed stdout ------------------------------------------

@pytest.mark.parametrize("command", [
    "$H simulate --duration 2 --output - | head -1",
    "$H trim --json | head -c 5",
])
def test_reader_gone_is_a_quiet_exit(tmp_path, command):
    p = shell(f"{command}; echo \"status ${{PIPESTATUS[0]}}\" >&2", tmp_path)
    assert "Broken pipe" not in p.stderr and "Traceback" not in p.stderr, p.stderr
    assert p.stderr.strip().splitlines()[-1] == "status 141", p.stderr
    assert list(tmp_path.iterdir()) == []


def test_fmu_run_reader_gone_is_quiet(tmp_path):
    """fmu-run and ssp-run share simulate's run_command path; here with a fake harness (no
    FMU is built): the rows written into a pipe whose reader has gone."""
    script = (
        "import sys, numpy as np\n"
        "from heli_fmu.cli import errors, main\n"
        "from heli_fmu.atomic import open_output, CSVWriter\n"
        "def func(args):\n"
        "    with open_output('-') as f:\n"
        "        CSVWriter(f, ['a', 'b']).write_all(np.ones((200000, 2)))\n"
        "    return 0\n"
        "sys.exit(errors.run_command(func, None))\n")
    p = shell(f"{sys.executable} -c \"{script}\" | head -1; "
              f"echo \"status ${{PIPESTATUS[0]}}\" >&2", tmp_path)
    assert "Broken pipe" not in p.stderr and "Traceback" not in p.stderr, p.stderr
    assert p.stderr.strip().splitlines()[-1] == "status 141", p.stderr


def test_closed_stdout_is_an_error(tmp_path):
    p = shell("$H trim >&-", tmp_path)
    assert p.returncode == 2
    assert "standard output is closed" in one_line(p.stderr)
