"""SSP fixtures: the session's one build (tests/conftest.py ``fmus``: ``build_fmu.py
--output-dir`` into a temporary directory, in a fresh process) holds both helicopter
FMUs, ControlInputs.fmu and every archive, built from the committed ssp/ sources, so
these tests never depend on stale archives in dist/ and nothing is built twice. Both
FMUs' resources/heli_fmu_bundle.json "hash" must equal heli_fmu.fmu.build.content_hash of
a fresh stage of this checkout. Every engine run is a fresh process: pythonfmu FMUs share
the host's module cache, and their library can abort at interpreter exit.
"""

from __future__ import annotations

import os
import json
import subprocess
import sys
import tempfile
import zipfile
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


def fresh_bundle_hash() -> str:
    """The bundle hash a build of this checkout would write (a fresh stage)."""
    from heli_fmu.fmu.build import stage
    with tempfile.TemporaryDirectory(prefix="heli_fmu_stage_") as tmp:
        return stage(Path(tmp))["hash"]


def bundle_hash(fmu: Path) -> str | None:
    """The "hash" of an FMU's resources/heli_fmu_bundle.json, None if it has none."""
    if not fmu.is_file():
        return None
    try:
        with zipfile.ZipFile(fmu) as z:
            return json.loads(z.read("resources/heli_fmu_bundle.json"))["hash"]
    except (KeyError, ValueError, zipfile.BadZipFile):
        return None


def stale_fmus(dist: Path, expected: str) -> list[str]:
    return [name for name in ("Helicopter.fmu", "osp/Helicopter.fmu")
            if bundle_hash(dist / name) != expected]


@pytest.fixture(scope="session")
def helicopter_fmus(fmus) -> Path:
    """The session build's folder with Helicopter.fmu and osp/Helicopter.fmu, checked to
    carry this checkout's bundle hash."""
    dist = fmus["dir"]
    expected = fresh_bundle_hash()
    stale = stale_fmus(dist, expected)
    assert not stale, f"{stale} in {dist} do not carry bundle {expected} after the build"
    return dist


@pytest.fixture(scope="session")
def ssp_dist(helicopter_fmus) -> Path:
    """A directory with Helicopter.fmu, osp/Helicopter.fmu, ControlInputs.fmu and every
    <case>.ssp (the session build's; read only: tests write their edits elsewhere)."""
    archives = sorted(helicopter_fmus.glob("*.ssp"))
    assert archives and (helicopter_fmus / "ControlInputs.fmu").is_file(), \
        f"the session build wrote no SSP archives into {helicopter_fmus}"
    return helicopter_fmus
