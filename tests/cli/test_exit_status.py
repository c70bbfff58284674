"""The one mapping from what a command raises to heli-fmu's exit status and message."""

import signal

import pytest

from heli_fmu.output.atomic import OutputError
from heli_fmu.cli import CLIError, Terminated
from heli_fmu.cli.errors import run_command
from heli_fmu.data.config import ConfigError
from heli_fmu.fmu.build import BuildError
from heli_fmu.fmu.harness import FMURunError
from heli_fmu.solvers.simulate import SimulationDiverged
from heli_fmu.ssp.ecos import EcosUnavailable
from heli_fmu.ssp.runner import SSPError, SSPRunError
from heli_fmu.solvers.trim import TrimError

CASES = [(CLIError, 2), (ConfigError, 2), (OutputError, 2), (OSError, 2), (SSPError, 2),
         (EcosUnavailable, 2), (TrimError, 1), (SimulationDiverged, 1), (FMURunError, 1),
         (SSPRunError, 1), (BuildError, 1)]


def raising(exc):
    def command(_args):
        raise exc
    return command


@pytest.mark.parametrize("cls, status", CASES)
def test_error_is_one_line_and_its_status(capsys, cls, status):
    assert run_command(raising(cls("the reason")), None) == status
    assert capsys.readouterr().err == "heli-fmu: error: the reason\n"


def test_linearisation_error_is_a_model_failure(capsys):
    """heli_fmu.solvers.linearize.LinearisationError is a model failure (status 1)."""
    from heli_fmu.solvers.linearize import LinearisationError
    assert run_command(raising(LinearisationError("singular")), None) == 1
    assert capsys.readouterr().err == "heli-fmu: error: singular\n"


def test_interrupt_and_signals():
    assert run_command(raising(KeyboardInterrupt()), None) == 130
    assert run_command(raising(Terminated(signal.SIGTERM)), None) == 128 + signal.SIGTERM


def test_other_errors_are_not_swallowed():
    with pytest.raises(ZeroDivisionError):
        run_command(raising(ZeroDivisionError("a bug")), None)


def test_command_status_passes_through():
    assert run_command(lambda _args: 1, None) == 1
