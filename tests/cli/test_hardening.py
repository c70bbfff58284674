"""Hostile input to the command line: output paths, sizes, signals, numbers.

Each test names the item it covers. Commands that could run away on a broken version
(memory, time) run in a subprocess with a memory limit and a timeout."""

from __future__ import annotations

import os
import resource
import signal
import stat
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from cli_helpers import SHORT, one_line, run_cli
from tests.fakes import other_fmu, zip_of
from heli_fmu.cli import build_parser

REPO = Path(__file__).resolve().parents[2]
PAPER = (REPO / "heli_fmu" / "data" / "paper_helicopter.toml").read_text()



def _limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))


def cli_subprocess(*args, timeout=120, **kw):
    """python -m heli_fmu.cli in a child with 3 GB of address space and a timeout."""
    return subprocess.run([sys.executable, "-m", "heli_fmu.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout,
                          preexec_fn=_limit_memory, **kw)


# --- 1. --output: streams in place, symlinks followed, - is stdout -------------------------

def test_output_fifo_is_written_in_place(capsys, tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(Path(fifo).read_text()), daemon=True)
    reader.start()
    code, _, err = run_cli(capsys, *SHORT, "--output", fifo)
    reader.join(10)
    assert code == 0, err
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode), "the FIFO was replaced"
    assert got and got[0].startswith("time,u,") and len(got[0].splitlines()) == 7
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe"]


def test_output_symlink_target_is_replaced(capsys, tmp_path):
    target = tmp_path / "real.csv"
    target.write_text("old\n")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    code, _, err = run_cli(capsys, *SHORT, "--output", link)
    assert code == 0, err
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert target.read_text().startswith("time,u,")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.csv", "real.csv"]


def test_output_device_behind_a_path_is_written_in_place(capsys, tmp_path):
    """A device path under the temporary folder (a symlink to /dev/null: no root needed)
    is written as a stream; neither the link nor the device is replaced."""
    dev = tmp_path / "null"
    dev.symlink_to("/dev/null")
    code, _, err = run_cli(capsys, *SHORT, "--output", dev)
    assert code == 0, err
    assert dev.is_symlink() and os.readlink(dev) == "/dev/null"
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["null"]


def test_output_dash_is_stdout(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run_cli(capsys, *SHORT, "--output", "-")
    assert code == 0, err
    assert out.startswith("time,u,") and len(out.splitlines()) == 7
    assert "wrote -" in err                # the summary goes to stderr
    assert list(tmp_path.iterdir()) == []


# --- 5. memory: refused up front, and a capped helicopter file -------------------------------

@pytest.mark.parametrize("args,needle", [
    (["simulate", "--duration", "1e9"], "3600"),
    (["simulate", "--duration", "1", "--output-interval", "1e-12"], "limit of 1000000 rows"),
    (["simulate", "--duration", "3600"], "limit of 1000000 rows"),   # every step: 13.6e6
])
def test_huge_runs_are_refused_up_front(tmp_path, args, needle):
    t0 = time.monotonic()
    p = cli_subprocess(*args, "--output", tmp_path / "d.csv", timeout=120)
    assert p.returncode == 2, p.stderr[-2000:]
    assert needle in one_line(p.stderr)
    assert time.monotonic() - t0 < 60
    assert list(tmp_path.iterdir()) == []


def test_helicopter_file_read_is_capped():
    p = cli_subprocess("trim", "--helicopter", "/dev/zero", timeout=60)
    assert p.returncode == 2, p.stderr[-2000:]
    assert "larger than the limit" in one_line(p.stderr)


# --- 6. SIGTERM / SIGHUP during a CSV write ---------------------------------------------------

@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP])
def test_signal_during_csv_write_leaves_nothing(tmp_path, sig):
    out = tmp_path / "run.csv"
    # long enough (600 s of flight, tens of seconds of compute) that the signal, sent a
    # second after the temporary file appears, finds the run still writing
    child = subprocess.Popen([sys.executable, "-m", "heli_fmu.cli", "simulate", "--duration",
                              "600", "--output-interval", "0.01", "--output", str(out)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and child.poll() is None:
            if any(p.name.endswith(".tmp") for p in tmp_path.iterdir()):
                break
            time.sleep(0.05)
        time.sleep(1.0)
        child.send_signal(sig)
        code = child.wait(60)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert code == 128 + sig, child.stderr.read()
    assert list(tmp_path.iterdir()) == []


# --- 7. one line instead of a traceback ---------------------------------------------------------

def test_non_utf8_helicopter_file(capsys, tmp_path):
    bad = tmp_path / "h.toml"
    bad.write_bytes(PAPER.encode().replace(b"# The 4-blade", b"# \xff\xfe 4-blade"))
    code, _, err = run_cli(capsys, "trim", "--helicopter", bad)
    assert code == 2
    line = one_line(err)
    assert str(bad) in line and "not UTF-8" in line


def test_linearize_huge_perturbation_is_refused(capsys):
    code, _, err = run_cli(capsys, "linearize", "--perturbation-scale", "1e300")
    assert code == 2 and "--perturbation-scale" in one_line(err)


@pytest.mark.parametrize("kind,needle", [
    ("text", "not a zip file"),
    ("zip", "no modelDescription.xml"),
    ("other", "is not the Helicopter FMU"),
])
def test_fmu_run_on_something_else(capsys, tmp_path, kind, needle):
    fmu = tmp_path / "x.fmu"
    if kind == "text":
        fmu.write_text("not an FMU\n")
    elif kind == "zip":
        zip_of(fmu, {"readme.txt": "hello"})
    else:
        other_fmu(fmu)
    code, _, err = run_cli(capsys, "fmu-run", fmu, "--output", tmp_path / "o.csv")
    assert code == 2
    assert needle in one_line(err)
    assert not (tmp_path / "o.csv").exists()


# --- 8. perturbation below the noise floor -----------------------------------------------------

def test_linearize_tiny_perturbation_is_refused(capsys):
    code, out, err = run_cli(capsys, "linearize", "--perturbation-scale", "1e-300", "--json")
    assert code == 2 and out == ""
    assert "noise" in one_line(err)


def test_linearize_smallest_allowed_perturbation_is_not_zero(capsys):
    from heli_fmu.solvers.linearize import MIN_PERTURBATION_SCALE
    import json
    code, out, err = run_cli(capsys, "linearize", "--inflow", "drees", "--perturbation-scale",
                             MIN_PERTURBATION_SCALE, "--json")
    assert code == 0, err
    a = json.loads(out)["A"]
    assert any(abs(x) > 1e-3 for row in a for x in row)


# --- 9. fmu-run communication step and duration limits -------------------------------------------

@pytest.mark.parametrize("args,needle", [
    (["--duration", "1e9", "--comm-step", "1e9"], "--duration"),
    (["--comm-step", "1e-9"], "--comm-step"),
    (["--comm-step", "10.5", "--duration", "20"], "--comm-step"),
    (["--duration", "100", "--comm-step", "1e-5"], "limit of 1000000 rows"),
])
def test_fmu_run_step_limits(tmp_path, args, needle):
    from heli_fmu.fmu import interface as I
    assert (I.MIN_COMMUNICATION_STEP, I.MAX_COMMUNICATION_STEP) == (1e-6, 10.0)
    p = cli_subprocess("fmu-run", tmp_path / "never-opened.fmu", *args,
                       "--output", tmp_path / "o.csv", timeout=60)
    assert p.returncode == 2, p.stderr[-2000:]
    assert needle in one_line(p.stderr)
    assert list(tmp_path.iterdir()) == []


def test_fmu_run_accepts_the_documented_limits():
    ap = build_parser()
    a = ap.parse_args(["fmu-run", "x.fmu", "--comm-step", "10", "--duration", "20",
                       "--output", "o.csv"])
    assert a.comm_step == 10.0
    a = ap.parse_args(["fmu-run", "x.fmu", "--comm-step", "1e-6", "--output", "o.csv"])
    assert a.comm_step == 1e-6


# --- 13. negative numbers as separate arguments ---------------------------------------------------

def test_negative_numbers_are_values(capsys):
    ap = build_parser()
    assert ap.parse_args(["trim", "--turn-rate", "-5e0"]).turn_rate == -5.0
    assert ap.parse_args(["trim", "--turn-rate", "-.5"]).turn_rate == -0.5
    code, _, err = run_cli(capsys, "trim", "--turn-rate", "-1e9")
    assert code == 2 and "turn rate must be within" in one_line(err)
    code, _, err = run_cli(capsys, "trim", "--turn-rate", "-inf")
    assert code == 2 and "must be finite, got -inf" in one_line(err)
    assert "expected one argument" not in err


# --- 14. output interval longer than the duration --------------------------------------------------

def test_output_interval_longer_than_duration_is_an_error(capsys, tmp_path):
    out = tmp_path / "o.csv"
    code, _, err = run_cli(capsys, "simulate", "--duration", "1", "--output-interval", "2",
                           "--output", out)
    assert code == 2 and "longer than the duration" in one_line(err)
    assert not out.exists()


# --- 15. bad output paths ----------------------------------------------------------------------

def test_empty_output_is_an_error(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli(capsys, *SHORT, "--output", "")
    assert code == 2 and "--output" in one_line(err) and "empty" in err
    assert list(tmp_path.iterdir()) == []


def test_long_file_name_works(capsys, tmp_path):
    out = tmp_path / ("a" * 246 + ".csv")          # 250 characters, NAME_MAX is 255
    code, _, err = run_cli(capsys, *SHORT, "--output", out)
    assert code == 0, err
    assert out.read_text().startswith("time,")
    assert [p.name for p in tmp_path.iterdir()] == [out.name]


@pytest.mark.parametrize("where", ["missing/x.csv", "file.txt/x.csv", "adir"])
def test_unwritable_output_is_reported_before_the_simulation(capsys, tmp_path, monkeypatch,
                                                             where):
    from heli_fmu.model import HelicopterModel
    (tmp_path / "file.txt").write_text("a file\n")
    (tmp_path / "adir").mkdir()
    trims = []
    monkeypatch.setattr(HelicopterModel, "trim", lambda *a, **k: trims.append(a) or 1 / 0)
    code, _, err = run_cli(capsys, *SHORT, "--output", tmp_path / where)
    assert code == 2
    assert "cannot write" in one_line(err)
    assert trims == [], "the model ran before the output path was checked"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["adir", "file.txt"]
    assert list((tmp_path / "adir").iterdir()) == []


# --- 16. absurd helicopter values ----------------------------------------------------------------

def _edit(section: str, key: str, value: str) -> str:
    out, current = [], None
    for line in PAPER.splitlines():
        s = line.strip()
        if s.startswith("["):
            current = s.strip("[]")
        elif current == section and s.split("=")[0].strip() == key:
            line = f"{key} = {value}"
        out.append(line)
    return "\n".join(out) + "\n"


@pytest.mark.parametrize("section,key,value,needle", [
    ("main_rotor", "blade_mass", "1e9", "plausible range"),
    ("main_rotor", "radius", "1e-6", "plausible range"),
    ("body", "mass", "1e308", "plausible range"),
    ("main_rotor", "flap_frequency", "1e9", "plausible range"),
    ("main_rotor", "angular_speed", "1e-9", "plausible range"),
    ("body", "Ixz", "1e12", "impossible inertia"),
    ("body", "Ixz", "9200.0", "impossible inertia"),       # sqrt(5000 16700) = 9138
    ("body", "Ixx", "1e-300", "plausible range"),
])
def test_absurd_helicopter_values_are_rejected(capsys, tmp_path, section, key, value, needle):
    f = tmp_path / "h.toml"
    f.write_text(_edit(section, key, value))
    code, _, err = run_cli(capsys, "trim", "--helicopter", f)
    assert code == 2
    line = one_line(err)
    assert str(f) in line and f"{section}.{key}" in line and needle in line
    assert repr(float(value)) in line


def test_paper_helicopter_is_plausible(capsys, tmp_path):
    from heli_fmu.data.config import load_helicopter
    load_helicopter()
    f = tmp_path / "h.toml"
    f.write_text(PAPER)
    assert load_helicopter(f) == load_helicopter()
