"""Shared fixtures: models and trims are computed once per session (they are cheap once
the kernels are compiled, but the compile itself takes several seconds)."""

from __future__ import annotations

import functools

import pytest

from heli_fmu.model import HelicopterModel
from heli_fmu.trim import FlightCondition


@functools.lru_cache(maxsize=None)
def model(inflow: str) -> HelicopterModel:
    return HelicopterModel(inflow=inflow)


@functools.lru_cache(maxsize=None)
def trimmed(inflow: str, mu: float = 0.0, turn_rate: float = 0.0):
    return model(inflow).trim(FlightCondition(mu=mu, turn_rate=turn_rate))


@pytest.fixture(scope="session")
def get_model():
    return model


@pytest.fixture(scope="session")
def get_trim():
    return trimmed


# --- exit-time abort workaround (FMU tests) ----------------------------------------
# pythonfmu 0.7.0's library destructor (finalizePythonInterpreter) can read freed memory
# when a process that loaded a pythonfmu FMU exits ("corrupted double-linked list",
# exit status 134, after every test passed). Leave pytest without running the C exit
# handlers, keeping pytest's exit status. HELI_FMU_NO_HARD_EXIT=1 turns this off.
def pytest_sessionfinish(session, exitstatus):
    session.config._heli_fmu_exitstatus = exitstatus


def pytest_unconfigure(config):
    import os
    import sys
    status = getattr(config, "_heli_fmu_exitstatus", None)
    if status is not None and os.environ.get("HELI_FMU_NO_HARD_EXIT", "") in ("", "0"):
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(int(status))
