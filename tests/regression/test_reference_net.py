"""The reference net: every inflow model's trims (hover, mu 0.1 and 0.3, a 23.4 deg/s
turn at mu 0.2), 8-state A and B, and 1 s responses (RK4 and Euler, 0.5 deg azimuth step,
1 deg steps in theta_0 and theta_1s at 0.2 s) equal the stored ones
(data/reference_net.npz, written by make_reference.py from the code before the
restructure of the kernel).

Tolerance: 1e-12 relative to each quantity's scale, the largest magnitude of its column
(trim variables, a column of A or B, a response channel); a column that is zero in the
reference is compared with the scale of its whole array.
"""

from __future__ import annotations

import numpy as np
import pytest

from heli_fmu.physics.inflow.registry import PAPER_MODELS

from tests.regression.make_reference import DATA, compute

RTOL = 1e-12


@pytest.fixture(scope="module")
def reference():
    with np.load(DATA) as z:
        return {k: z[k] for k in z.files}


def column_scale(ref: np.ndarray) -> np.ndarray:
    """Largest magnitude of each column (of the whole array for a zero column)."""
    a = np.abs(np.atleast_2d(ref.T).T)
    col = a.max(axis=0)
    return np.where(col > 0, col, a.max())


def assert_close(key: str, got: np.ndarray, ref: np.ndarray) -> None:
    assert got.shape == ref.shape, key
    scale = column_scale(ref)
    err = np.abs(np.atleast_2d(got.T).T - np.atleast_2d(ref.T).T) / scale
    worst = float(err.max())
    assert worst <= RTOL, f"{key}: largest difference {worst:.3g} of its scale"


@pytest.mark.parametrize("inflow", PAPER_MODELS)
def test_reference_net(reference, inflow):
    got = compute(inflow)
    expected = sorted(k for k in reference if k.startswith(inflow + "/"))
    assert sorted(got) == expected
    for key in expected:
        assert_close(key, got[key], reference[key])
