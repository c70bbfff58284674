"""The loader (heli_fmu/fmu/loader/fmi2_loader.c) under hostile hosts and environments:
a Python probe that never answers, a NULL GUID, short serialisation buffers, strings that
are not UTF-8, a non-ASCII extraction path under the C locale, and what every log message
looks like when it reaches the host ('#' escaped, a declared category)."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest
from fmu_helpers import extract_fmu, run_c_host

from heli_fmu.fmu.loader import SOURCE

PROBES = Path(__file__).resolve().parent / "probes"
ERROR, FATAL = 3, 4
#: the loader's bound on the Python probe, seconds (its documented constant)
PROBE_TIMEOUT_S = int(re.search(r"#define PROBE_TIMEOUT_S (\d+)", SOURCE.read_text())[1])


@pytest.fixture(scope="module")
def calls(fmus, tmp_path_factory):
    """tests/fmu/probes/loader_calls.py against the FMU, in a fresh process."""
    out = tmp_path_factory.mktemp("loader_calls") / "r.json"
    p = subprocess.run([sys.executable, str(PROBES / "loader_calls.py"), str(fmus["main"]),
                        str(out)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, (p.returncode, p.stderr[-3000:])      # the host survived
    return json.loads(out.read_text())


def messages(case, status=None):
    return [m for s, _, m in case["log"] if status is None or s == status]


def run_held(host, fmu, env, timeout):
    """run_c_host with stdin a pipe that stays open (a probe that read the host's stdin
    would wait for it); (exit status, stdout lines, stderr, seconds)."""
    base = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/tmp")}
    args = [str(host), str(fmu["dir"]), fmu["id"], fmu["guid"], "1", "1", "0.01"]
    rfd, wfd = os.pipe()
    t0 = time.monotonic()
    try:
        p = subprocess.run(["env", "-i", *(f"{k}={v}" for k, v in {**base, **env}.items()),
                            *args], stdin=rfd, capture_output=True, text=True,
                           timeout=timeout)
    finally:
        os.close(rfd)
        os.close(wfd)
    return p.returncode, p.stdout.splitlines(), p.stderr, time.monotonic() - t0


def gone(pid: int, within: float = 3.0) -> bool:
    """The process is gone (or a zombie) within `within` seconds."""
    end = time.monotonic() + within
    while time.monotonic() < end:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except (FileNotFoundError, ProcessLookupError):
            return True
        if state in ("Z", "X"):
            return True
        time.sleep(0.05)
    return False


def test_serializing_into_a_short_buffer_is_an_error(calls):
    """pythonfmu copies as many bytes as the host says its buffer has: a short buffer
    got a truncated state and fmi2OK. Now fmi2Error with a log line; a buffer of the
    right size or larger gets the whole state and nothing past it."""
    r = calls["serialize"]
    assert r["half"] == ERROR and r["one_short"] == ERROR
    assert r["exact"] is None and r["larger"] is None and r["step_after"] is None
    errors = messages(r, "ERROR")
    assert len(errors) == 2, r["log"]
    assert (f"fmi2SerializeFMUstate: the buffer holds {r['size'] // 2} bytes, the state "
            f"needs {r['size']}") in errors[0]
    for label in ("exact", "larger"):
        assert json.loads(r[f"{label}_bytes"])["sim"] is not None      # a whole state
    assert r["larger_tail"] == [0] * 100                    # nothing written past it


def test_a_string_that_is_not_utf8_is_an_error_and_the_instance_lives(calls):
    """pythonfmu cannot decode it and made the call Fatal (the instance lost); now each
    is fmi2Error with the offending byte, and a good value afterwards is set."""
    r = calls["strings"]
    for label in ("latin1", "lone_continuation", "surrogate", "overlong", "null"):
        assert r[label] == ERROR, (label, r["log"])
    assert r["utf8"] is None and r["read_back"] == "bo105"
    errors = messages(r, "ERROR")
    assert "fmi2SetString: the value for value reference" in errors[0]
    assert "is not UTF-8 text (byte 0xe9 at offset 2); nothing was set" in errors[0]
    assert "is NULL; nothing was set" in errors[4]
    assert not messages(r, "FATAL")


def test_hash_signs_reach_the_host_as_double_hashes(calls):
    """FMI 2.0 reserves '#' in messages for value references (#r12#); a literal '#' is
    written '##'. The helicopter name 'bo#106' is logged twice (when set, and in the
    Fatal at initialisation)."""
    r = calls["hash"]
    assert r["set"] is None and r["exit_init"] == FATAL
    named = [m for m in messages(r) if "bo##106" in m]
    assert len(named) == 2, r["log"]
    for m in messages(r):
        assert "#" not in m.replace("##", ""), m


def test_every_message_carries_a_declared_category(calls, fmus):
    """pythonfmu logs its Fatal messages with no category; the loader gives each message
    one of the FMU's LogCategories, the status's own where the message had none."""
    with zipfile.ZipFile(fmus["main"]) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    declared = {c.get("name") for c in root.iter("Category")}
    assert {"logStatusError", "logStatusFatal", "logAll"} <= declared
    seen = [(s, cat) for case in calls.values() for s, cat, _ in case["log"]]
    assert {cat for _, cat in seen} <= declared, seen
    fatal = [cat for s, cat in seen if s == "FATAL"]
    assert len(fatal) >= 2 and set(fatal) == {"logStatusFatal"}, seen


def test_null_guid_without_a_model_description_is_a_null_instance(c_host, fmus, tmp_path):
    """A NULL GUID, and modelDescription.xml unreadable: the loader used to strdup(NULL)
    (a segfault of the host)."""
    fmu = extract_fmu(fmus["main"], tmp_path / "fmu")
    (fmu["dir"] / "modelDescription.xml").unlink()
    code, out, err = run_c_host(c_host, {**fmu, "guid": "NULL"})
    assert code == 0 and err == "", (code, out, err)
    assert "INSTANTIATE_NULL 0" in out
    assert any(line.startswith("LOG 3 ") and "the GUID is NULL" in line for line in out), out


def test_utf8_extraction_path_under_the_c_locale(c_host, fmus, tmp_path):
    """An FMU unpacked to a folder with a non-ASCII name, a host under the C locale (no
    LANG, LC_ALL=C): the embedded Python runs in UTF-8 mode and finds its resources."""
    odd = tmp_path / "odd é ü"
    fmu = extract_fmu(fmus["main"], odd)
    code, out, err = run_c_host(c_host, fmu, steps=3, extra=[f"q={fmu['vr']['q']}"],
                                env={"LC_ALL": "C"})
    assert code == 0 and err == "", (out, err)
    assert not [line for line in out if "Error" in line or line.startswith(
        ("FAIL", "INSTANTIATE_NULL"))], out
    assert any(line.startswith("VALUE 0 q ") for line in out), out


@pytest.mark.parametrize("kind", ["sleeps", "background_child", "reads_stdin"])
def test_a_python_that_does_not_answer_is_stopped(c_host, fmus, tmp_path, kind):
    """HELI_FMU_PYTHON names a program that sleeps, that exits leaving a child holding its
    stdout, or that reads stdin (cat): fmi2Instantiate returns NULL with one log line
    within the probe's bound, and nothing the probe started is left running."""
    fmu = extract_fmu(fmus["main"], tmp_path / "fmu")
    pids = tmp_path / "pids"
    body = {"sleeps": "echo $$ > {p}\nexec sleep 600\n",
            "background_child": "(sleep 600; echo late) &\necho $! > {p}\nexit 0\n",
            "reads_stdin": "echo $$ > {p}\nexec cat\n"}[kind]
    script = tmp_path / "python"
    script.write_text("#!/bin/sh\n" + body.format(p=pids))
    script.chmod(0o755)
    code, out, err, took = run_held(c_host, fmu, {"HELI_FMU_PYTHON": str(script)},
                                    timeout=PROBE_TIMEOUT_S + 60)
    assert code == 0 and err == "", (code, out, err)
    assert "INSTANTIATE_NULL 0" in out
    logs = [line for line in out if line.startswith("LOG 3 ")]
    assert len(logs) == 1, out
    if kind == "sleeps":
        assert f"{script} did not answer within {PROBE_TIMEOUT_S} s" in logs[0]
        assert PROBE_TIMEOUT_S - 0.5 <= took <= PROBE_TIMEOUT_S + 3, took
    else:
        assert "answered the version probe with no output, no version" in logs[0]
        assert took <= 3, took
    assert gone(int(pids.read_text())), "the probe's process (group) was left running"


def test_a_program_that_prints_nothing_is_not_a_python_of_no_version(c_host, fmus, tmp_path):
    """/bin/true answered nothing: the message says so (was: `is Python , the FMU needs
    Python 3.11`)."""
    fmu = extract_fmu(fmus["main"], tmp_path / "fmu")
    true = shutil.which("true")
    code, out, err = run_c_host(c_host, fmu, env={"HELI_FMU_PYTHON": true})
    assert code == 0 and err == "" and "INSTANTIATE_NULL 0" in out
    logs = [line for line in out if line.startswith("LOG 3 ")]
    assert len(logs) == 1, out
    assert f"{true} does not run as Python 3 (it answered the version probe with no " \
           "output, no version)" in logs[0]
    assert "is Python ," not in logs[0]


@pytest.mark.parametrize("cycles", [100, pytest.param(1000, marks=pytest.mark.slow)])
def test_instance_lifecycles_do_not_grow_the_host(c_host, fmus, tmp_path, cycles):
    """Instantiate, initialise, 10 steps, terminate, free, over and over in one C host.
    pythonfmu kept every class its findClass saw in the slave script's re-execution, a
    new sys.path entry per instance and every logged text: 56 Python blocks a cycle
    stayed allocated after a full collection, and the resident size grew by about 9 kB
    a cycle over 1000 cycles. Now fewer than 35 blocks (measured: 22, falling to 15 by
    cycle 300; what pythonfmu still keeps per fmi2Instantiate, see docs/fmu.md), counted
    from the fifth of the run on; over 1000 cycles (``-m slow``) the resident size grows
    by less than 3 kB a cycle (measured: 0.8)."""
    fmu = extract_fmu(fmus["main"], tmp_path / "fmu")
    code, out, err = run_c_host(c_host, fmu, steps=10,
                                extra=[f"--cycles={cycles}", f"q={fmu['vr']['q']}"])
    assert code == 0 and err == "", (code, out[-20:], err)
    assert not [line for line in out if line.startswith(("FAIL", "INSTANTIATE_NULL"))], out
    assert len([line for line in out if line.startswith("VALUE 0 q ")]) == cycles

    def series(label):
        return {int(c): int(n) for _, c, n in (line.split() for line in out
                                                if line.startswith(label + " "))}
    blocks, rss = series("PYBLOCKS"), series("RSS")
    first, last = cycles // 5, cycles
    assert first in blocks and last in blocks and first in rss, out[-30:]
    per_cycle = (blocks[last] - blocks[first]) / (last - first)
    assert per_cycle < 35, (per_cycle, blocks)
    if cycles >= 1000:
        kb = (rss[last] - rss[first]) / (last - first)
        assert kb < 3.0, (kb, rss)
