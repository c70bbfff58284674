"""SSP fixtures: one session build of ControlInputs.fmu and the archives.

The helicopter FMU comes from ``python build_fmu.py`` (dist/osp/Helicopter.fmu); it is
built here in a subprocess if missing. The SSP package is then built into a temporary
directory, in a fresh process (``python -m heli_fmu.ssp.build``), so these tests never
depend on stale archives in dist/. Every engine run is a fresh process too: pythonfmu
FMUs share the host's module cache, and their library can abort at interpreter exit.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def run(cmd, timeout=600, cwd=REPO, **kw):
    env = dict(os.environ)
    env.setdefault("PYTHONUNBUFFERED", "1")
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=cwd,
                          env=env, **kw)


def heli_fmu_cli(*args, timeout=600, cwd=REPO):
    return run([sys.executable, "-m", "heli_fmu.cli", *map(str, args)], timeout=timeout,
               cwd=cwd)


@pytest.fixture(scope="session")
def helicopter_fmus() -> Path:
    """dist/ with Helicopter.fmu and osp/Helicopter.fmu (built if missing)."""
    dist = REPO / "dist"
    if not (dist / "osp" / "Helicopter.fmu").is_file():
        p = run([sys.executable, "build_fmu.py"], timeout=1200)
        assert p.returncode == 0, f"python build_fmu.py failed:\n{p.stdout}\n{p.stderr}"
    assert (dist / "osp" / "Helicopter.fmu").is_file()
    return dist


@pytest.fixture(scope="session")
def ssp_dist(helicopter_fmus, tmp_path_factory) -> Path:
    """A directory with Helicopter.fmu, osp/Helicopter.fmu, ControlInputs.fmu and every
    <case>.ssp, built from the committed ssp/ sources."""
    out = tmp_path_factory.mktemp("ssp_dist")
    (out / "osp").mkdir()
    shutil.copyfile(helicopter_fmus / "Helicopter.fmu", out / "Helicopter.fmu")
    shutil.copyfile(helicopter_fmus / "osp" / "Helicopter.fmu", out / "osp" / "Helicopter.fmu")
    p = run([sys.executable, "-m", "heli_fmu.ssp.build", "--dist", str(out)], timeout=900)
    assert p.returncode == 0, f"SSP build failed:\n{p.stdout}\n{p.stderr}"
    return out
