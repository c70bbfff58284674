"""The documented C host command (docs/fmu.md, README): ``python tools/c_host.py FMU``
builds tests/fmu/c_host/c_host.c, runs the FMU in it from a bare environment and exits 0
with the outputs after the last step."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
COMMAND = "python tools/c_host.py dist/Helicopter.fmu"


def test_the_command_is_documented():
    for page in ("README.md", "docs/fmu.md"):
        assert COMMAND in (REPO / page).read_text(), page


def test_the_documented_command_runs_the_fmu(fmus, tmp_path):
    dist = tmp_path / "dist"
    dist.mkdir()
    (dist / "Helicopter.fmu").symlink_to(fmus["main"])
    args = COMMAND.split()[1:] + ["--steps", "50"]
    p = subprocess.run([sys.executable, *args[:1]], capture_output=True, text=True)
    assert "usage" in (p.stdout + p.stderr).lower()          # a missing FMU: the usage
    p = subprocess.run([sys.executable, str(REPO / args[0]), *args[1:]], cwd=tmp_path,
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    assert p.stderr == "", p.stderr
    lines = p.stdout.splitlines()
    assert not [x for x in lines if x.startswith(("FAIL", "INSTANTIATE_NULL"))], lines
    values = {x.split()[2]: float(x.split()[3]) for x in lines if x.startswith("VALUE 0 ")}
    assert set(values) == {"u", "w", "q", "theta"}
    assert all(math.isfinite(v) for v in values.values())
    assert list(tmp_path.iterdir()) == [dist]                # its build folder is removed
