"""The argument parser and the argument types of every ``heli-fmu`` command.

A type turns one command-line word into a value or raises
``argparse.ArgumentTypeError``, which the parser prints as one line with exit status 2.
"""

from __future__ import annotations

import argparse
import math
import re

from ..physics import conventions as C
from ..physics.inflow.registry import NAMES as INFLOW_NAMES

#: what a negative number looks like on the command line (argparse's own pattern takes
#: only -1 and -1.5, so "--turn-rate -1e9" or "-inf" would be read as an option)
NEGATIVE_NUMBER = re.compile(
    r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)

#: m/s per knot (conventions.KNOT)
KNOT = C.KNOT


#: --inflow's help: every spelling inflow_model takes
INFLOW_HELP = (", ".join(INFLOW_NAMES) + " (the inflow registry's names; '-' for '_' and "
               "any case are accepted: updated-drees, Dynamic)")


class DefaultsHelpFormatter(argparse.HelpFormatter):
    """Every option's help ends with its default, ``(default: X)``, unless the help says
    it already or the option has none (None, False, an empty list)."""

    def _get_help_string(self, action):
        text = action.help or ""
        d = action.default
        if (not action.option_strings or d is None or d is False or d == []
                or d is argparse.SUPPRESS or text is argparse.SUPPRESS
                or "%(default)" in text or re.search(r"\bdefault\b", text)):
            return text
        return f"{text} (default: %(default)s)" if text else "(default: %(default)s)"


class OneLineParser(argparse.ArgumentParser):
    """argparse that reports a usage error in one line, exit status 2, and takes negative
    numbers (-1e9, -inf) as values.

    argparse has no public hook for what counts as a negative number: it decides with
    the private attribute ``_negative_number_matcher``, so this sets it. CPython's own
    pattern takes exponents and -.5 from 3.13 (python/cpython PRs 123970 and 124322) but
    never -inf, and this project runs on 3.11. Without it ``--turn-rate -1e9`` would be an
    unknown option; users would have to type ``--turn-rate=-1e9``."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", DefaultsHelpFormatter)
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def inflow_model(text: str) -> str:
    """An inflow model's registry name ('updated-drees', 'Dynamic' -> 'updated_drees',
    'dynamic'); the commands hand it to HelicopterModel, which resolves the entry."""
    from ..physics.inflow.registry import by_name
    try:
        return by_name(text).name
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def number(text: str, ok, requirement: str) -> float:
    """A finite float for which ok(value) holds, else 'must be <requirement>'."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text}") from None
    if not (math.isfinite(v) and ok(v)):
        raise argparse.ArgumentTypeError(f"must be {requirement}, got {text}")
    return v


def non_negative(text: str) -> float:
    return number(text, lambda v: v >= 0, "a finite number >= 0")


def positive(text: str) -> float:
    return number(text, lambda v: v > 0, "a positive number")


def finite(text: str) -> float:
    return number(text, lambda v: True, "finite")


def in_range(lo: float, hi: float, unit: str = "", include_lo: bool = False, why: str = ""):
    """An argument type: a number in (lo, hi] (or [lo, hi] with include_lo); ``why`` is
    added to the message."""
    rel = "<=" if include_lo else "<"
    requirement = f"{lo:g} {rel} value <= {hi:g}{' ' + unit if unit else ''}" \
        + (f" ({why})" if why else "")

    def check(text: str) -> float:
        return number(text, lambda v: (v >= lo if include_lo else v > lo) and v <= hi,
                      requirement)
    return check


def whole_number(text: str) -> int:
    """An integer >= 1 (worker counts)."""
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text}") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {text}")
    return n


def scheduler_address(text: str) -> str:
    """A dask scheduler address: tcp://HOST:PORT, PORT 1 to 65535 (a host name, an IPv4
    address or an IPv6 one in brackets)."""
    bad = argparse.ArgumentTypeError(f"expected an address like tcp://HOST:PORT (PORT 1 to "
                                     f"65535), got {text!r:.100}")
    scheme, sep, rest = text.partition("://")
    if not sep or scheme != "tcp":
        raise bad
    host, sep, port = rest.rpartition(":")
    if not sep or not host or not port.isascii() or not port.isdigit() \
            or not 1 <= int(port) <= 65535 or not host.isprintable() or " " in host \
            or "/" in host:
        raise bad
    return text


def output_path(text: str) -> str:
    """An --output value: a file name, or - for standard output (checked again, with the
    file system, before the run: atomic.check_output_path)."""
    if text == "":
        raise argparse.ArgumentTypeError("empty: give a file name, or - for standard output")
    return text
