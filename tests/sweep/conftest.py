"""Sweep fixtures: the kernels compiled once in this process (so workers load them from
numba's cache instead of compiling), one 2-worker LocalCluster for the module's tests,
and spec files written into a temporary folder."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def compiled():
    from heli_fmu.sweep.tasks import warm
    warm(("drees", "dynamic"))


@pytest.fixture(scope="session")
def client(compiled):
    from heli_fmu.sweep.engine import client_for
    with client_for(workers=2) as c:
        c.wait_for_workers(2, timeout=120)
        yield c


@pytest.fixture
def write_spec(tmp_path):
    def write(text: str, name: str = "spec.toml") -> Path:
        path = tmp_path / name
        path.write_text(textwrap.dedent(text))
        return path
    return write


@pytest.fixture(scope="session")
def fmu(tmp_path_factory):
    """Helicopter.fmu built in a fresh process (no SSP files, no warm-up: the workers run
    the kernels this environment has compiled)."""
    out = tmp_path_factory.mktemp("sweep_dist")
    p = subprocess.run([sys.executable, str(ROOT / "build_fmu.py"), "--output-dir", str(out),
                        "--no-ssp", "--no-warm"], capture_output=True, text=True, cwd=ROOT,
                       timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    return out / "Helicopter.fmu"


def run_cli(*args, timeout=300, **kw):
    """heli-fmu in a fresh process."""
    return subprocess.run([sys.executable, "-m", "heli_fmu.cli", *map(str, args)],
                          capture_output=True, text=True, cwd=ROOT, timeout=timeout, **kw)
