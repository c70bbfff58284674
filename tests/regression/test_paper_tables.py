"""The paper's Tables 3 and 4 and its flap-mode frequencies, entry by entry. The expected
values, their sources and their tolerances are in heli_fmu/data/paper_results.toml, the
one copy of the paper's numbers.

Two kinds of bound, kept apart and named (the toml says which each is):

* AGREEMENT: the model reproduces the paper's entry to within the bar given beside it.
* DISAGREEMENT: the model does not reproduce the entry. The paper leaves blade mass, root
  cut-out, profile drag, tail-surface slopes, hinge offset and air density open
  (docs/parameters.md), and each such entry is listed, with its size and likely cause, in
  docs/validation.md. The bound is the disagreement measured when it was recorded
  times 1.25 (rounded up), so that the test fails if the model moves further from the
  paper; it is not a claim of agreement.
"""

import math
import tomllib
from importlib import resources

import numpy as np
import pytest

from heli_fmu.physics import conventions as C
from heli_fmu.solvers.linearize_rotor import mbc_derivatives
from heli_fmu.physics.rotor.mbc import to_mbc

PAPER = tomllib.loads(resources.files("heli_fmu").joinpath("data/paper_results.toml")
                      .read_text())
T4 = PAPER["table4"]
T3 = PAPER["table3"]
ROWS = T4["rows"]
FLAP = PAPER["flap"]


def test_paper_results_name_only_known_entries():
    """A named disagreement must name an entry of its table (a misspelt one would leave
    the real entry at the agreement bar and the name unused), and each value a source."""
    assert set(T4["disagreement_deg"]) <= set(C.INFLOW_MODELS)
    for rows in T4["disagreement_deg"].values():
        assert set(rows) <= set(ROWS), rows
    for a, bs in T4["difference_disagreement_deg"].items():
        for b, rows in bs.items():
            assert {a, b} <= set(C.INFLOW_MODELS) and set(rows) <= set(ROWS), (a, b, rows)
    assert T4["source"] == "Table 4" and T3["source"] == "Table 3"
    assert all(FLAP[mode]["source"] for mode in FLAP)
    assert len(T3["real_disagreement"]) == len(T3["real"][0])
    assert len(T3["oscillatory_disagreement"]) == len(T3["oscillatory"][0])


# --- Table 4 -----------------------------------------------------------------------------
#: the paper prints three decimals: agreement bar (deg) of every entry not named below
T4_AGREEMENT_DEG = T4["agreement_deg"]
#: (inflow, row): bound in deg = 1.25 x |model - paper| measured (docs/validation.md)
T4_DISAGREEMENT_DEG = {(inflow, row): bound
                       for inflow, rows in T4["disagreement_deg"].items()
                       for row, bound in rows.items()}


def _trim_deg(get_trim, inflow):
    op = get_trim(inflow, T4["mu"])
    return np.degrees([*op.controls, op.theta, op.phi])


@pytest.mark.parametrize("inflow", C.INFLOW_MODELS)
def test_table4_trim_at_mu_005(get_trim, inflow):
    ours = _trim_deg(get_trim, inflow)
    paper = np.array(T4[inflow])
    for i, row in enumerate(ROWS):
        bound = T4_DISAGREEMENT_DEG.get((inflow, row), T4_AGREEMENT_DEG)
        assert abs(ours[i] - paper[i]) <= bound, \
            f"{inflow} {row}: {ours[i]:.3f} vs paper {paper[i]} (bound {bound})"


#: named disagreements of the differences between models (deg, 1.25 x measured)
T4_DIFFERENCE_DISAGREEMENT_DEG = {(a, b, row): bound
                                  for a, bs in T4["difference_disagreement_deg"].items()
                                  for b, rows in bs.items() for row, bound in rows.items()}


@pytest.mark.parametrize("a,b", [("uniform", "drees"), ("drees", "dynamic")])
def test_table4_differences_between_inflow_models(get_trim, a, b):
    """What Table 4 is about: the change of the trim from one inflow model to another,
    which the parameters the paper leaves open move much less than the absolute values.
    Agreement bar T4_AGREEMENT_DEG; the entries that miss it are named."""
    ours = _trim_deg(get_trim, b) - _trim_deg(get_trim, a)
    paper = np.array(T4[b]) - np.array(T4[a])
    for i, row in enumerate(ROWS):
        bound = T4_DIFFERENCE_DISAGREEMENT_DEG.get((a, b, row), T4_AGREEMENT_DEG)
        assert abs(ours[i] - paper[i]) <= bound, \
            f"{b} - {a} {row}: {ours[i]:.3f} vs paper {paper[i]:.3f} (bound {bound})"
    if a == "uniform":
        assert ours[1] > 0      # Drees needs more lateral cyclic (physics notes)


def test_table4_drees_and_updated_drees_trim_alike(get_trim):
    """Identical in the paper to its three printed decimals: in steady state both use the
    mean thrust (physics notes). The model's two solve the same equations by different
    routes (Newton outer loop vs the instantaneous thrust), agreeing to 1e-6 deg
    (achieved 9e-8 deg; the trim tolerance, x10)."""
    np.testing.assert_allclose(_trim_deg(get_trim, "drees"),
                               _trim_deg(get_trim, "updated_drees"),
                               atol=T4["drees_equals_updated_drees_deg"])


# --- Table 3 -----------------------------------------------------------------------------

def _modes(lin):
    """(four real modes, most negative first; the stable pair; the unstable pair), each
    oscillatory pair as (re, |im|)."""
    ev = lin.eigenvalues()
    real = np.sort(ev[np.abs(ev.imag) < 1e-9].real)
    osc = ev[ev.imag > 1e-9]
    assert len(real) == 4 and len(osc) == 2, ev
    osc = osc[np.argsort(osc.real)]
    return real, [(z.real, z.imag) for z in osc]


#: named disagreements at the paper's baseline scale 0.1 (1/s): 1.25 x |model - paper|
T3_REAL_DISAGREEMENT = T3["real_disagreement"]
T3_OSC_DISAGREEMENT = T3["oscillatory_disagreement"]


@pytest.fixture(scope="module")
def table3_models(get_model, get_trim):
    op = get_trim("drees")
    return {s: _modes(get_model("drees").linearize(op, s)) for s in T3["scales"]}


def test_table3_every_mode_at_the_baseline_scale(table3_models):
    i = T3["scales"].index(T3["baseline_scale"])
    real, osc = table3_models[T3["baseline_scale"]]
    paper_real, paper_osc = np.array(T3["real"][i]), T3["oscillatory"][i]
    for k in range(4):
        assert real[k] < 0
        assert abs(real[k] - paper_real[k]) <= T3_REAL_DISAGREEMENT[k], (k, real[k])
    # one stable and one unstable oscillation, as in the paper
    assert osc[0][0] < 0 < osc[1][0]
    for k in range(2):
        assert abs(osc[k][0] - paper_osc[k][0]) <= T3_OSC_DISAGREEMENT[k][0], (k, osc[k])
        assert abs(osc[k][1] - paper_osc[k][1]) <= T3_OSC_DISAGREEMENT[k][1], (k, osc[k])


def _flat(modes):
    real, osc = modes
    return np.array([*real, *(v for pair in osc for v in pair)])


def test_table3_perturbation_scale_study(table3_models):
    """The paper's point: the eigenvalues hardly depend on the perturbation size from 1 to
    0.001 times the baseline. Each mode of the model may move over those scales no more
    than the paper's own does (max - min of its rows) plus 0.01 for its two printed
    decimals. The paper's 1e-4 row drifts (roll -11.23); the model's does not (forward
    differences of converged inner loops, no round-off at that size): a named
    disagreement, and the model's 1e-4 row is held to the same bound."""
    scales = T3["scales"]
    paper = np.array([[*T3["real"][i], *(v for pair in T3["oscillatory"][i] for v in pair)]
                      for i in range(len(scales))])
    ours = np.array([_flat(table3_models[s]) for s in scales])
    upto = scales.index(T3["spread_up_to_scale"]) + 1
    paper_spread = paper[:upto].max(axis=0) - paper[:upto].min(axis=0)
    our_spread = ours.max(axis=0) - ours.min(axis=0)        # all six scales, 1e-4 too
    assert np.all(our_spread <= paper_spread + T3["spread_printed_resolution"]), \
        (our_spread, paper_spread)


def test_table3_forward_differences_converge_at_first_order(table3_models):
    """Forward differences have an error proportional to the step: from scale 0.1 to 0.01
    the distance to the 1e-4 eigenvalues must shrink about tenfold (0.05-0.2; measured
    0.10). Only the modes that move by more than 1e-4 at 0.1 (the rest are at the inner
    loop's noise level)."""
    ref = _flat(table3_models[0.0001])
    d1 = np.abs(_flat(table3_models[0.1]) - ref)
    d2 = np.abs(_flat(table3_models[0.01]) - ref)
    big = d1 > 1e-4
    assert big.sum() >= 3
    assert np.all((d2[big] / d1[big] > 0.05) & (d2[big] / d1[big] < 0.2)), d2 / d1


# --- flap modes (section 4.2) -----------------------------------------------------------

def _mbc_derivatives(p, controls, x, zc, zd, frozen):
    """Body derivatives (8), then d/dt of the multi-blade flap coordinates zc and their
    rates zd, with blade 1 at azimuth 0 (linearize_rotor.mbc_derivatives, without the
    inflow rows)."""
    return mbc_derivatives(p, controls, x, zc, zd, 0.0, frozen)[:16]


def _jacobian(f, z0, h=1e-7):
    """Forward-difference Jacobian of f at z0."""
    f0 = f(z0)
    A = np.empty((len(f0), len(z0)))
    for j in range(len(z0)):
        z = z0.copy()
        z[j] += h
        A[:, j] = (f(z) - f0) / h
    return A


def test_collective_flap_mode_frequency(get_model, get_trim):
    """Collective flap mode in hover with the body held: eigenvalues of the blade
    equations linearised in multi-blade coordinates (fixed frame, time-invariant in hover
    for four blades). The paper reports 5.23 Hz; the model's 5.44 Hz (damping 10.8 1/s,
    zeta 0.30 against the 0.40 the notes infer) is a named disagreement of 0.21 Hz
    (docs/validation.md), bound 1.25 x that (paper_results.toml)."""
    model, op = get_model("drees"), get_trim("drees")
    p, x0 = model.params, op.x0
    Om = p.Omega

    def f(z):
        return _mbc_derivatives(p, op.controls, x0.copy(), z[:4], z[4:], frozen=True)[8:]

    A = _jacobian(f, np.zeros(8))
    # the collective block (beta_0, beta_0') on its own
    ev = np.linalg.eigvals(A[np.ix_([0, 4], [0, 4])])
    hz = abs(ev[0].imag) / (2 * math.pi)
    mode = FLAP["collective_mode"]
    assert abs(hz - mode["hz"]) <= mode["disagreement_hz"], hz
    # undamped frequency is nu_beta Omega raised by the aerodynamic stiffness only a little
    assert abs(ev[0]) == pytest.approx(1.09 * Om, rel=0.02)


def test_low_frequency_cyclic_flap_mode(get_model, get_trim):
    """Section 4.2: "the fixed frame low frequency cyclic flap mode is found to be 1.47 Hz
    (from beta_1s)", a time response with the body free. The model's hover rotor-body
    system in multi-blade coordinates (8 body states, 4 flap coordinates and their rates,
    Drees inflow held) has one oscillatory mode between 1 and 5 Hz, the regressing flap
    mode coupled with the body: 2.89 Hz. A named disagreement of 1.42 Hz
    (docs/validation.md), bound 1.25 x that (paper_results.toml)."""
    model, op = get_model("drees"), get_trim("drees")
    p, x0 = model.params, op.x0
    Om = p.Omega

    def f(z):
        x = x0.copy()
        x[:8] = z[:8]
        return _mbc_derivatives(p, op.controls, x, z[8:12], z[12:16], frozen=False)

    z0 = np.zeros(16)
    z0[:8] = x0[:8]
    mb, rb = np.empty(4), np.empty(4)
    to_mbc(x0[C.IBETA:C.IBETA + 4], 0.0, mb)
    to_mbc(x0[C.IBETA_DOT:C.IBETA_DOT + 4], 0.0, rb)
    z0[8:12] = mb
    z0[12:16] = [rb[0], rb[1] - Om * mb[2], rb[2] + Om * mb[1], rb[3]]
    A = _jacobian(f, z0)
    hz = np.abs(np.linalg.eigvals(A).imag) / (2 * math.pi)
    low = np.unique(np.round(hz[(hz > 1.0) & (hz < 5.0)], 6))
    assert len(low) == 1, hz
    mode = FLAP["cyclic_mode"]
    assert abs(low[0] - mode["hz"]) <= mode["disagreement_hz"], low
