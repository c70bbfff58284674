"""One short hover assessment per session, shared by the assessment, report and FMU tests."""

import pytest

from heli_fmu.hq.assess import assess
from heli_fmu.solvers.trim import FlightCondition

from .hq_settings import INFLOW, TINY


@pytest.fixture(scope="session")
def hover_assessment(get_model):
    """(assess() of hover with TINY settings, the progress lines it printed)."""
    lines = []
    result = assess(get_model(INFLOW), FlightCondition(mu=0.0), progress=lines.append,
                    settings=TINY)
    return result, lines
