"""The seeded fuzz of sweep specs, fmu-sweep specs and hq boundary files
(tests/sweep/fuzz_inputs.py): a few hundred random mutations of valid files, loaded in a
child process with 3 GB of address space and a time bound per case, give no traceback,
no message of several lines, no hang and no memory blow-up."""

from __future__ import annotations

import json
import resource
import subprocess
import sys

import pytest

from .conftest import ROOT

CASES = 400


def _limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))


@pytest.mark.parametrize("seed", [24, 2024])
def test_fuzzed_specs_and_boundary_files_are_loaded_or_refused_in_one_line(seed):
    p = subprocess.run([sys.executable, "-m", "tests.sweep.fuzz_inputs", str(seed),
                        str(CASES)], capture_output=True, text=True, cwd=ROOT, timeout=120,
                       preexec_fn=_limit_memory)
    assert p.returncode == 0, p.stderr[-3000:]
    result = json.loads(p.stdout)
    assert result["failures"] == [], json.dumps(result["failures"][:5], indent=1)
    counts = result["counts"]
    assert counts["loaded"] + counts["refused"] == CASES
    assert counts["loaded"] >= 10 and counts["refused"] >= 10     # both sides exercised
