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
