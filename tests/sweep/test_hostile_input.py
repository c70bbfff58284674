"""Sweeps under hostile input (issue 24): two sweeps on one folder, huge grids and time
axes, --scheduler at something that is not a dask scheduler, forged journals and damaged
stores, spec files that are FIFOs, devices or not UTF-8, files that are not FMUs, and
values out of range. Each is one line and exit status 2, before any work.

What could run away on a broken version (memory, time) runs in a child process with a
memory limit and a timeout; the rest runs in this process."""

from __future__ import annotations

import json
import os
import resource
import shutil
import socket
import subprocess
import sys
import threading
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

from heli_fmu.cli import main
from tests.fakes import other_fmu
from heli_fmu.sweep import engine
from heli_fmu.sweep.spec import load_spec
from heli_fmu.sweep.store import (LOCK_NAME, OutputLock, Store, StoreError, open_results)
from heli_fmu.sweep.variables import MISSING, NO_TRIM, OK

from .conftest import ROOT

SMALL = 'inflow = "uniform"\n[axes]\nmu = [0.0, 0.05, 0.1, 0.15]\n'
FMU_SPEC = 'inflow = "dynamic"\nsamples = 2\nduration = 0.1\ncomm_step = 0.01\n'


def one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("heli-fmu") and "error:" in lines[0], err
    return lines[0]


def _limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))


def cli_child(*args, timeout=60):
    """python -m heli_fmu.cli in a child with 3 GB of address space and a timeout."""
    return subprocess.run([sys.executable, "-m", "heli_fmu.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout, cwd=ROOT,
                          preexec_fn=_limit_memory)


def refused(capsys, *args) -> str:
    """Run heli-fmu in this process; it must exit 2 with one line; the line."""
    code = main([str(a) for a in args])
    err = capsys.readouterr().err
    assert code == 2, err
    return one_line(err)


@pytest.fixture
def spec_file(tmp_path):
    def write(text: str, name: str = "spec.toml") -> Path:
        p = tmp_path / name
        p.write_text(text)
        return p
    return write


# --- 2. two sweeps on one output folder ---------------------------------------------------

def test_second_sweep_on_a_folder_is_refused_and_the_first_completes(compiled, spec_file,
                                                                      tmp_path, capsys):
    spec = spec_file(SMALL)
    out = tmp_path / "out"
    first = subprocess.Popen([sys.executable, "-m", "heli_fmu.cli", "sweep", str(spec),
                              "--output", str(out), "--workers", "1", "--quiet"],
                             cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True)
    try:
        lock = out / LOCK_NAME
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and first.poll() is None:
            if lock.exists() and lock.read_text().strip() == str(first.pid):
                break
            time.sleep(0.02)
        assert first.poll() is None, first.communicate()
        line = refused(capsys, "sweep", spec, "--output", out)
        assert f"is in use by pid {first.pid}" in line
        stdout, stderr = first.communicate(timeout=300)
    finally:
        if first.poll() is None:
            first.kill()
            first.wait()
    assert first.returncode == 0, stderr
    ds = open_results(out)
    assert int((ds["status"] == OK).sum()) == 4
    assert not (out / LOCK_NAME).exists()
    assert not (out / "sweep.zarr.partial").exists()


def test_lock_held_by_a_live_process_names_its_pid(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    holder = subprocess.Popen([sys.executable, "-c", (
        "import fcntl, os, sys, time\n"
        f"fd = os.open({str(out / LOCK_NAME)!r}, os.O_RDWR | os.O_CREAT)\n"
        "fcntl.flock(fd, fcntl.LOCK_EX)\n"
        "os.write(fd, str(os.getpid()).encode())\n"
        "print('held', flush=True)\n"
        "time.sleep(30)\n")], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(StoreError, match=f"is in use by pid {holder.pid}"):
            with OutputLock(out):
                pass
    finally:
        holder.kill()
        holder.wait()
    with OutputLock(out):                      # its holder is gone: the lock is free
        assert (out / LOCK_NAME).read_text().strip() == str(os.getpid())


def test_stale_lock_of_a_dead_sweep_is_taken_over(spec_file, tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, timeout=30)
    pid = int(dead.stdout)
    out = tmp_path / "out"
    out.mkdir()
    (out / LOCK_NAME).write_text(f"{pid}\n")
    with OutputLock(out):
        assert (out / LOCK_NAME).read_text().strip() == str(os.getpid())
    assert not (out / LOCK_NAME).exists()


# --- 3. huge grids and time axes ------------------------------------------------------------

HUGE = [
    ("sweep", 'inflow = "drees"\n[axes]\nmu = { start = 0, stop = 0.5, num = 1000000000 }\n',
     ["axes.mu.num", "from 1 to 1000000"]),
    ("sweep", 'inflow = "drees"\n[axes]\nmu = [0.1]\n[compute.step_response]\n'
              'duration = 600\noutput_interval = 1e-9\n',
     ["compute.step_response.output_interval", "limit of 1000000 rows"]),
    ("sweep", 'inflow = "drees"\n[axes]\nmu = { start = 0, stop = 0.5, num = 1000000 }\n'
              '[compute.step_response]\nduration = 600\n',
     ["compute.step_response.duration", "limit of 1000000 rows"]),
    ("sweep", 'inflow = "drees"\n[axes]\nmu = { start = 0, stop = 0.5, num = 1000 }\n'
              '"body.mass" = { start = 4000, stop = 5000, num = 1001 }\n',
     ["axes", "more than the limit of 1000000"]),
    ("fmu-sweep", 'inflow = "dynamic"\nduration = 3600\ncomm_step = 1e-6\n',
     ["comm_step", "limit of 1000000 rows"]),
    ("fmu-sweep", 'inflow = "dynamic"\nsamples = 100000\nduration = 60\ncomm_step = 0.01\n',
     ["duration", "limit of 1000000 rows"]),
]


@pytest.mark.parametrize("command,body,needles", HUGE, ids=[h[2][0] + "-" + h[0] for h in HUGE])
def test_huge_sweeps_are_refused_before_any_allocation(command, body, needles, spec_file,
                                                       tmp_path):
    spec = spec_file(body)
    fake = tmp_path / "x.fmu"
    fake.write_text("the spec is checked first")
    args = [command, *([fake] if command == "fmu-sweep" else []), spec,
            "--output", tmp_path / "out"]
    t0 = time.monotonic()
    p = cli_child(*args, timeout=60)
    assert p.returncode == 2, p.stderr[-2000:]
    line = one_line(p.stderr)
    for needle in needles:
        assert needle in line
    assert time.monotonic() - t0 < 30
    assert not (tmp_path / "out").exists()


# --- 4. --scheduler at something that is not a dask scheduler -------------------------------

class Server:
    """A TCP server on 127.0.0.1 that accepts and then does ``behaviour``; it stops
    itself after ``lifetime`` s."""

    def __init__(self, behaviour: str, lifetime: float = 20.0):
        self.sock = socket.socket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(8)
        self.sock.settimeout(0.2)
        self.port = self.sock.getsockname()[1]
        self.behaviour = behaviour
        self.until = time.monotonic() + lifetime
        self.conns = []
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.thread.start()

    def _serve(self):
        while time.monotonic() < self.until:
            try:
                conn, _ = self.sock.accept()
            except OSError:
                continue
            self.conns.append(conn)
            if self.behaviour == "http400":
                try:
                    conn.sendall(b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n"
                                 b"Connection: close\r\n\r\n")
                finally:
                    conn.close()
        for c in self.conns:
            c.close()
        self.sock.close()

    def stop(self):
        self.until = 0
        self.thread.join(5)


@pytest.mark.parametrize("behaviour,needle", [
    ("silent", "does not answer"),
    ("http400", "not a dask scheduler"),
])
def test_scheduler_that_is_not_dask_is_refused_within_the_timeout(behaviour, needle,
                                                                  monkeypatch, spec_file,
                                                                  tmp_path, capsys):
    monkeypatch.setattr(engine, "SCHEDULER_TIMEOUT", 2.0)
    server = Server(behaviour)
    try:
        t0 = time.monotonic()
        line = refused(capsys, "sweep", spec_file(SMALL), "--output", tmp_path / "out",
                       "--scheduler", f"tcp://127.0.0.1:{server.port}")
        assert time.monotonic() - t0 < 10
    finally:
        server.stop()
    assert needle in line and f"127.0.0.1:{server.port}" in line


def test_http_server_as_scheduler_in_a_child_allocates_nothing(spec_file, tmp_path):
    server = Server("http400")
    try:
        p = cli_child("sweep", spec_file(SMALL), "--output", tmp_path / "out", "--scheduler",
                      f"tcp://127.0.0.1:{server.port}", timeout=60)
    finally:
        server.stop()
    assert p.returncode == 2, p.stderr[-2000:]
    assert "not a dask scheduler" in one_line(p.stderr)


@pytest.mark.parametrize("address", ["foo://bar", "tcp://", "tcp://127.0.0.1:notaport",
                                     "tcp://127.0.0.1:0", "tcp://:8786", "tcp://h:99999"])
def test_malformed_scheduler_address_is_a_usage_error(address, spec_file, tmp_path, capsys):
    line = refused(capsys, "sweep", spec_file(SMALL), "--output", tmp_path / "out",
                   "--scheduler", address)
    assert "--scheduler" in line and "tcp://HOST:PORT" in line


# --- 7. forged journals, damaged stores -------------------------------------------------------

def _small_store(spec_file, tmp_path):
    spec = load_spec(spec_file(SMALL))
    out = tmp_path / "out"
    store = Store(out, spec).open()
    store.close()
    return spec, out


GOOD = {"index": 2, "status": NO_TRIM, "reason": "no trim here", "values": {}}
BAD_LINES = {
    "index out of range": {"index": 4, "status": NO_TRIM, "values": {}},
    "index -1": {"index": -1, "status": NO_TRIM, "values": {}},
    "index true": {"index": True, "status": NO_TRIM, "values": {}},
    "no status": {"index": 0, "values": {}},
    "string value": {"index": 0, "status": NO_TRIM, "values": {"trim_theta_0": "abc"}},
    "state of the wrong length": {"index": 0, "status": NO_TRIM,
                                  "values": {"trim_state": [1.0, 2.0]}},
    "a JSON list": [0, 1, 2],
    "status 99": {"index": 0, "status": 99, "values": {}},
    "status 0": {"index": 0, "status": MISSING, "values": {}},
    "status 1 without values": {"index": 0, "status": OK},
    "values a list": {"index": 0, "status": NO_TRIM, "values": [1]},
    "reason a number": {"index": 0, "status": NO_TRIM, "reason": 5},
    "nested too deeply": "[" * 100000 + "]" * 100000,
}


@pytest.mark.parametrize("name", BAD_LINES)
def test_bad_journal_lines_are_ignored_like_a_torn_one(name, spec_file, tmp_path):
    spec, out = _small_store(spec_file, tmp_path)
    bad = BAD_LINES[name]
    lines = [bad if isinstance(bad, str) else json.dumps(bad), json.dumps(GOOD),
             '{"index": 1, "sta']                                   # a torn last line
    (out / "points.jsonl").write_text("\n".join(lines))
    ds = open_results(out)
    assert ds["status"].values.tolist()[0] == [MISSING, MISSING, NO_TRIM, MISSING]
    store = Store(out, spec).open()
    try:
        assert store.missing() == [0, 1, 3]
        assert set(np.unique(store.status)) <= {MISSING, NO_TRIM}
    finally:
        store.close()
    assert open_results(out)["reason"].values[0, 2] == "no trim here"


def _first_chunk(array_dir: Path) -> Path:
    files = [p for p in array_dir.rglob("*") if p.is_file() and p.name != "zarr.json"]
    assert files, f"no chunk in {array_dir}"
    return files[0]


@pytest.mark.parametrize("damage", ["no status", "no trim_theta_0", "truncated chunk",
                                    "status 99", "trim_state reshaped"])
def test_damaged_store_is_not_readable(damage, spec_file, tmp_path, capsys):
    import zarr
    spec, out = _small_store(spec_file, tmp_path)
    store = Store(out, spec).open()
    store.record({"index": 0, "status": NO_TRIM, "reason": "x", "values": {
        "trim_theta_0": 0.1, "trim_state": [0.5] * 24}, "wall_time": 1.0})
    store.close()
    zpath = out / "sweep.zarr"
    if damage == "no status":
        shutil.rmtree(zpath / "status")
    elif damage == "no trim_theta_0":
        shutil.rmtree(zpath / "trim_theta_0")
    elif damage == "truncated chunk":
        chunk = _first_chunk(zpath / "trim_theta_0")
        chunk.write_bytes(chunk.read_bytes()[:len(chunk.read_bytes()) // 2])
    elif damage == "status 99":
        zarr.open_group(str(zpath), mode="r+")["status"][0, 1] = 99
    else:
        shutil.rmtree(zpath / "trim_state")
        zarr.open_group(str(zpath), mode="r+").create_array(
            "trim_state", shape=(1, 4, 3), dtype="float64",
            dimension_names=("inflow", "mu", "state"))
    line = refused(capsys, "sweep", out.parent / "spec.toml", "--output", out)
    assert "is not a readable sweep store" in line
    with pytest.raises(StoreError, match="is not a readable sweep store"):
        open_results(out)


# --- 10. spec files: FIFOs, devices, encodings; 13. numbers and nesting -------------------------

def test_fifo_as_spec_is_refused_without_waiting(tmp_path):
    fifo = tmp_path / "spec.toml"
    os.mkfifo(fifo)
    p = cli_child("sweep", fifo, "--output", tmp_path / "out", timeout=60)
    assert p.returncode == 2, p.stderr[-2000:]
    assert "not a regular file" in one_line(p.stderr)


def test_dev_zero_as_spec_is_capped(tmp_path):
    p = cli_child("sweep", "/dev/zero", "--output", tmp_path / "out", timeout=60)
    assert p.returncode == 2, p.stderr[-2000:]
    assert "larger than the limit of 1048576 bytes" in one_line(p.stderr)


def test_latin1_spec_is_not_utf8(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_bytes(('# caf\xe9\n' + SMALL).encode("latin-1"))
    line = refused(capsys, "sweep", spec, "--output", tmp_path / "out")
    assert "spec" in line and "not UTF-8" in line and "0xe9" in line


@pytest.mark.parametrize("body,needle", [
    ('inflow = "drees"\n[axes]\nmass = [1' + "0" * 400 + ']\n', "axes.mass[0]"),
    ('inflow = "drees"\n[axes]\nmass = [1' + "0" * 5000 + ']\n', "not valid TOML"),
    ('inflow = "drees"\n[axes]\nmu = ' + "[" * 20000 + "]" * 20000 + "\n", "nested too deeply"),
])
def test_huge_numbers_and_deep_nesting_in_a_spec(body, needle, spec_file, tmp_path, capsys):
    assert needle in refused(capsys, "sweep", spec_file(body), "--output", tmp_path / "o")


# --- 11. files that are not the Helicopter FMU ---------------------------------------------

def _not_helicopter(tmp_path, kind: str) -> Path:
    if kind == "text":
        return Path("/etc/passwd")
    return other_fmu(tmp_path / "ControlInputs.fmu")


@pytest.mark.parametrize("kind,needle", [("text", "is not an FMU (not a zip file)"),
                                         ("other", "is not the Helicopter FMU")])
def test_fmu_sweep_on_something_else(kind, needle, spec_file, tmp_path, capsys):
    fmu = _not_helicopter(tmp_path, kind)
    line = refused(capsys, "fmu-sweep", fmu, spec_file(FMU_SPEC), "--output", tmp_path / "o")
    assert needle in line
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("kind,needle", [("text", "is not an FMU (not a zip file)"),
                                         ("other", "is not the Helicopter FMU")])
def test_hq_fmu_on_something_else_before_the_trim(kind, needle, tmp_path, capsys,
                                                  monkeypatch):
    from heli_fmu.hq import report

    def no_work(*a, **k):
        raise AssertionError("the assessment ran")
    monkeypatch.setattr(report, "assess_and_write", no_work)
    fmu = _not_helicopter(tmp_path, kind)
    line = refused(capsys, "hq", "--fmu", fmu, "--output", tmp_path / "hq")
    assert needle in line


# --- 17. values out of range, with the real bound ----------------------------------------------

@pytest.mark.parametrize("command,body,needle", [
    pytest.param(
        "sweep", SMALL + "[compute]\nperturbation_scale = 1e-300\n",
        "compute.perturbation_scale: perturbation scale must be between",
        id='perturbation_scale-tiny'),
    pytest.param(
        "sweep", SMALL + "[compute]\nperturbation_scale = 1e300\n",
        "compute.perturbation_scale: perturbation scale must be between",
        id='perturbation_scale-huge'),
    pytest.param(
        "sweep", 'inflow = "drees"\n[axes]\nmu = { start = 0, stop = 0.3, step = 1e-9 }\n',
        "axes.mu.step: 1e-09 from 0.0 to 0.3 is 3e+08 points, more than the limit of 1000000",
        id='mu.step-tiny'),
    pytest.param(
        "sweep", 'inflow = "drees"\n[axes]\nmu = { start = 0, stop = 0.3, step = 0 }\n',
        "axes.mu.step: expected a positive step, got 0.0",
        id='mu.step-zero'),
    pytest.param(
        "fmu-sweep", FMU_SPEC.replace("samples = 2", "samples = 10000000"),
        "samples: expected a whole number from 1 to 1000000, got 10000000",
        id='samples'),
    pytest.param(
        "fmu-sweep", FMU_SPEC.replace("comm_step = 0.01", "comm_step = 1e-7"),
        "comm_step: expected 1e-06 to 10 s, got 1e-07",
        id='comm_step'),
])
def test_out_of_range_spec_values_say_the_bound(command, body, needle, spec_file, tmp_path,
                                                capsys):
    fake = tmp_path / "x.fmu"
    fake.write_text("the spec is checked first")
    args = [command, *([fake] if command == "fmu-sweep" else []), spec_file(body),
            "--output", tmp_path / "out"]
    assert needle in refused(capsys, *args)
    assert not (tmp_path / "out").exists()


def test_too_many_workers_are_refused_with_the_bound(spec_file, tmp_path, capsys):
    t0 = time.monotonic()
    line = refused(capsys, "sweep", spec_file(SMALL), "--output", tmp_path / "out",
                   "--workers", "100000")
    assert time.monotonic() - t0 < 10
    assert f"--workers 100000: at most {engine.max_workers()} local worker processes" in line
    assert not (tmp_path / "out").exists()


# --- issue 25: shipped names, help, consolidated metadata ----------------------------------

def test_spec_takes_a_shipped_helicopter_name(spec_file, tmp_path, capsys):
    from heli_fmu.data.config import load_helicopter
    spec = load_spec(spec_file('helicopter = "bo105"\n' + SMALL))
    assert spec.helicopter == load_helicopter("bo105")
    line = refused(capsys, "sweep", spec_file('helicopter = "bo106"\n' + SMALL),
                   "--output", tmp_path / "out")
    assert "helicopter: 'bo106' is not a shipped helicopter (paper, bo105, lynx)" in line


def test_help_promises_plots_only_where_they_are_written(capsys):
    for command, plots in (("sweep", True), ("fmu-sweep", False)):
        assert main([command, "--help"]) == 0
        assert ("plots/" in " ".join(capsys.readouterr().out.split())) is plots


def test_documented_open_zarr_call_is_quiet(spec_file, tmp_path):
    import xarray as xr
    spec, out = _small_store(spec_file, tmp_path)
    Store(out, spec).open().close()                     # a second run: attributes change
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ds = xr.open_zarr(str(out / "sweep.zarr"))      # as docs/sweeps.md shows it
        assert ds.attrs["runs"] == 2
        assert ds["status"].shape == (1, 4)
