"""The paper's Tables 3 and 4 (values in heli_fmu/data/paper_results.toml).

Tolerances are the project's acceptance bars: theta_0 within 0.5 deg, the other trim
angles within 1 deg (the paper leaves blade mass, root cut-out, profile drag, tail-surface
slopes and air density open; docs/parameters.md), and the hover eigenvalue structure with
the roll subsidence within 25 %.
"""

import tomllib
from importlib import resources

import numpy as np
import pytest

from heli_fmu import conventions as C

PAPER = tomllib.loads(resources.files("heli_fmu").joinpath("data/paper_results.toml")
                      .read_text())
T4 = PAPER["table4"]


def _trim_deg(get_trim, inflow):
    op = get_trim(inflow, T4["mu"])
    return np.degrees([*op.controls, op.theta, op.phi])


@pytest.mark.parametrize("inflow", C.INFLOW_MODELS)
def test_table4_trim_at_mu_005(get_trim, inflow):
    ours = _trim_deg(get_trim, inflow)
    paper = np.array(T4[inflow])
    assert abs(ours[0] - paper[0]) <= 0.5, f"theta_0 {ours[0]:.3f} vs {paper[0]}"
    for i in range(1, 6):
        assert abs(ours[i] - paper[i]) <= 1.0, f"{T4['rows'][i]} {ours[i]:.3f} vs {paper[i]}"


def test_table4_drees_and_updated_drees_trim_alike(get_trim):
    np.testing.assert_allclose(_trim_deg(get_trim, "drees"),
                               _trim_deg(get_trim, "updated_drees"), atol=0.01)


def test_table4_uniform_inflow_needs_less_lateral_cyclic(get_trim):
    assert _trim_deg(get_trim, "uniform")[1] < _trim_deg(get_trim, "drees")[1]


def test_table3_hover_eigenvalues_scale_01(get_model, get_trim):
    lin = get_model("drees").linearize(get_trim("drees"), perturbation_scale=0.1)
    ev = lin.eigenvalues()
    real = ev[np.abs(ev.imag) < 1e-9].real
    osc = ev[ev.imag > 1e-9]
    assert len(real) == 4 and np.all(real < 0), ev
    assert len(osc) == 2, ev
    assert np.sum(osc.real > 0) == 1, ev
    fastest = real.min()
    assert abs(fastest - (-10.77)) <= 0.25 * 10.77, fastest
