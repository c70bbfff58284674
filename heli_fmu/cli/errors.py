"""The one mapping from an exception to ``heli-fmu``'s exit status.

- 2: bad input, one line ``heli-fmu: error: ...`` on stderr (CLIError, ConfigError and its
  SpecError, OutputError, OSError, SSPError, EcosUnavailable);
- 1: the model or the FMU could not do it, the same one line (TrimError,
  SimulationDiverged, LinearisationError, FMURunError, SSPRunError, and a build that
  failed: BuildError, SSPBuildError);
- 2 also for a command whose extra is not installed: one line naming the pip command
  (``heli_fmu.extras``);
- 141 (128 + SIGPIPE), nothing printed: the reader of standard output went away
  (``| head -1``), as for any Unix tool; a closed standard output (``>&-``) is refused
  with exit status 2 before the command runs;
- 130: Ctrl-C; 128 + n: SIGTERM or SIGHUP (both raise ``Terminated`` so that every
  ``finally`` runs: temporary files and folders, child processes).
"""

from __future__ import annotations

import signal
import sys

from ..extras import missing_extra_message


class CLIError(Exception):
    """A one-line user error."""


class Terminated(BaseException):
    """SIGTERM or SIGHUP, raised like KeyboardInterrupt so that every ``finally`` (temporary
    files and folders, child processes) runs before the exit."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


def error_classes() -> tuple[tuple, tuple]:
    """(exit status 2 classes, exit status 1 classes). Imported here, when a command runs,
    so that ``heli-fmu --help`` loads no numerical code."""
    from ..solvers import linearize, simulate, trim
    from ..output.atomic import OutputError
    from ..data.config import ConfigError
    from ..fmu.build import BuildError
    from ..fmu.harness import FMURunError
    from ..ssp.ecos import EcosUnavailable
    from ..ssp.build import SSPBuildError
    from ..ssp.runner import SSPError, SSPRunError
    bad_input = (CLIError, ConfigError, OutputError, EcosUnavailable, OSError)
    failed = (trim.TrimError, simulate.SimulationDiverged, FMURunError, SSPRunError,
              BuildError, SSPBuildError, linearize.LinearisationError)
    # SSPRunError is an SSPError: the failures are tested first
    return bad_input + (SSPError,), failed


#: the exit status when the reader of standard output went away (``| head -1``): what a
#: shell reports for a tool that SIGPIPE ended, 128 + 13, with nothing printed
BROKEN_PIPE = 128 + signal.SIGPIPE


def stdout_is_broken() -> bool:
    """Whether standard output is a pipe whose reader has gone (poll reports an error on
    its write end)."""
    import select
    try:
        poller = select.poll()
        poller.register(1, select.POLLOUT)
        return any(ev & (select.POLLERR | select.POLLHUP) for _, ev in poller.poll(0))
    except (OSError, ValueError):
        return False


def _quiet_stdout() -> None:
    """Standard output onto /dev/null, so that the interpreter's last flush of what is
    still buffered for the gone reader is silent."""
    import os
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.close(devnull)
    except OSError:
        pass


def run_command(func, args) -> int:
    """Run ``func(args)`` and turn what it raises into the exit status (module docstring).
    A closed standard output (``>&-``) is refused before the command runs: its output
    would be lost; a reader of standard output that went away (``| head -1``) ends the
    command quietly with BROKEN_PIPE."""
    if sys.stdout is None:
        print("heli-fmu: error: standard output is closed: the command's output would be "
              "lost (give it a file or a pipe, e.g. >/dev/null)", file=sys.stderr)
        return 2
    try:
        bad_input, failed = error_classes()
        with signals_raise():
            return _run(func, args, bad_input, failed)
    except ImportError as exc:
        message = missing_extra_message(exc, f"heli-fmu {getattr(args, 'command', '')}")
        if message is None:
            raise
        print(f"heli-fmu: error: {message}", file=sys.stderr)
        return 2


def _run(func, args, bad_input, failed) -> int:
    try:
        code = func(args)
        sys.stdout.flush()               # a reader that went away is seen here, not at exit
        return code
    except BrokenPipeError as exc:
        if stdout_is_broken():
            _quiet_stdout()
            return BROKEN_PIPE
        print(f"heli-fmu: error: {exc}", file=sys.stderr)
        return 2
    except failed as exc:
        print(f"heli-fmu: error: {exc}", file=sys.stderr)
        return 1
    except bad_input as exc:
        print(f"heli-fmu: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except Terminated as exc:
        return 128 + exc.signum


class signals_raise:
    """SIGTERM and SIGHUP raise Terminated while a command runs (the main thread only),
    so they clean up as SIGINT does; the previous handlers come back afterwards."""

    SIGNALS = (signal.SIGTERM, signal.SIGHUP)

    def __enter__(self):
        import threading
        self.saved = {}
        if threading.current_thread() is threading.main_thread():
            for sig in self.SIGNALS:
                self.saved[sig] = signal.signal(sig, _raise_terminated)
        return self

    def __exit__(self, *exc):
        for sig, handler in self.saved.items():
            signal.signal(sig, handler)
        return False


def _raise_terminated(signum, _frame):
    raise Terminated(signum)
