"""The FMU in a C host with no environment set-up (tests/fmu/c_host/c_host.c): it
dlopens the extracted FMU's binary from a process started under ``env -i`` with only
PATH=/usr/bin:/bin and HOME, steps it 500 times, and must exit 0 with nothing on stderr
(no abort at exit). The loader finds the Python that built the FMU by itself."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest
from fmu_helpers import extract_fmu as extract
from fmu_helpers import run_c_host

from heli_fmu.fmu import harness

STEPS, H = 500, 0.01
STEP_AT = 50                       # theta_1s offset of 1 deg before step 50 (t = 0.5 s)
COMPARED = ("u", "w", "q", "theta")


def values(lines) -> dict:
    """{(instance, name): value} from the host's VALUE lines."""
    out = {}
    for line in lines:
        if line.startswith("VALUE "):
            _, k, name, v = line.split()
            out[int(k), name] = float(v)
    return out


@pytest.fixture(scope="module")
def native():
    """The native run the host's run must equal: hover trim, dynamic inflow (the FMU's
    defaults), 1 deg theta_1s at 0.5 s, 5 s; {name: (final value, scale)}."""
    case = harness.Case("c host", "dynamic", 0.0, steps=(harness._step("theta_1s", 1.0,
                                                                      STEP_AT * H),),
                        duration=STEPS * H, comm_step=H)
    op, run = harness.run_native(case)
    return {n: (float(run[n][-1]), max(float(abs(run[n]).max()), harness.SCALE_FLOOR))
            for n in COMPARED}


@pytest.mark.parametrize("variant", ["main", "osp"])
@pytest.mark.parametrize("instances", [1, 2])
def test_c_host_runs_the_fmu_and_exits_cleanly(c_host, fmus, native, tmp_path, variant,
                                               instances):
    fmu = extract(fmus[variant], tmp_path / "fmu")
    step = f"--set={fmu['vr']['theta_1s']}:{math.radians(1.0)!r}@{STEP_AT}"
    code, out, err = run_c_host(c_host, fmu, instances, STEPS, H,
                                extra=[step, *(f"{n}={fmu['vr'][n]}" for n in COMPARED)])
    assert code == 0, "\n".join(out[-20:]) + err
    assert err == "", err                       # no abort text, nothing at exit
    assert not [line for line in out if line.startswith(("FAIL", "INSTANTIATE_NULL"))], out
    got = values(out)
    for k in range(instances):
        for name, (ref, scale) in native.items():
            # the FMU runs the native simulator: equal to rounding (validate-fmu's bound)
            assert abs(got[k, name] - ref) <= 1e-9 * scale, (k, name, got[k, name], ref)


def test_missing_requirement_is_one_log_line_and_a_null_instance(c_host, fmus, tmp_path):
    """HELI_FMU_PYTHON names an interpreter without numpy: instantiate returns NULL and
    logs which requirements are missing and how to install them: into a virtual
    environment named by HELI_FMU_PYTHON (PEP 668 systems refuse pip into their own
    Python), not with pip into the interpreter it found."""
    bare = tmp_path / "bare"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(bare)], check=True)
    fmu = extract(fmus["main"], tmp_path / "fmu")
    code, out, err = run_c_host(c_host, fmu, env={"HELI_FMU_PYTHON": str(bare / "bin" /
                                                                          "python")})
    assert code == 0 and err == "", err
    assert "INSTANTIATE_NULL 0" in out
    logs = [line for line in out if line.startswith("LOG 3 ")]
    assert len(logs) == 1, out
    assert "lacks the FMU's requirements (numpy scipy numba)" in logs[0]
    python = bare / "bin" / "python"
    assert f"{python} -m venv DIR && DIR/bin/python -m pip install 'numpy>=" in logs[0]
    assert "set HELI_FMU_PYTHON=DIR/bin/python" in logs[0]
    assert f"{python} -m pip install" not in logs[0]


def test_python_that_is_not_there_is_reported(c_host, fmus, tmp_path):
    fmu = extract(fmus["main"], tmp_path / "fmu")
    code, out, err = run_c_host(c_host, fmu, env={"HELI_FMU_PYTHON": str(tmp_path / "nope")})
    assert code == 0 and err == ""
    assert "INSTANTIATE_NULL 0" in out
    assert any("HELI_FMU_PYTHON" in line and "No such file" in line for line in out), out


def test_wrong_python_version_is_reported(c_host, fmus, tmp_path):
    """A Python of another version than the build's is refused before it is loaded."""
    fmu = extract(fmus["main"], tmp_path / "fmu")
    fake = tmp_path / "python"
    fake.write_text("#!/bin/sh\nprintf '3.2\\n/none\\n\\n'\n")
    fake.chmod(0o755)
    code, out, err = run_c_host(c_host, fmu, env={"HELI_FMU_PYTHON": str(fake)})
    assert code == 0 and err == ""
    assert any("is Python 3.2, the FMU needs Python 3.11" in line for line in out), out
