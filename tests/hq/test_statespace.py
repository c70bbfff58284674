"""LinearModel.to_statespace against the 8-state model it exports."""

import json

import numpy as np
import pytest

from heli_fmu.physics import conventions as C
from heli_fmu.physics.rigid_body import attitude_rates, earth_velocity


@pytest.fixture(scope="module")
def lin(get_model, get_trim):
    return get_model("drees").linearize(get_trim("drees"), perturbation_scale=0.1)


def test_round_trip_matrices_and_names(lin):
    sys = lin.to_statespace()
    np.testing.assert_array_equal(sys.A, lin.A)
    np.testing.assert_array_equal(sys.B, lin.B)
    np.testing.assert_array_equal(sys.C[:C.N_BODY], np.eye(C.N_BODY))
    np.testing.assert_array_equal(sys.D, np.zeros((len(C.LINEAR_OUTPUTS), 4)))
    assert tuple(sys.state_labels) == C.BODY_STATES
    assert tuple(sys.input_labels) == C.CONTROLS
    assert tuple(sys.output_labels) == C.LINEAR_OUTPUTS
    np.testing.assert_allclose(np.sort_complex(sys.poles()),
                               np.sort_complex(lin.eigenvalues()), rtol=1e-10)


def test_json_keeps_its_keys(lin):
    d = json.loads(json.dumps(lin.as_dict()))
    assert set(d) == {"states", "controls", "perturbation_scale", "A", "B", "eigenvalues"}
    assert d["states"] == list(C.BODY_STATES)


@pytest.mark.parametrize("trim", [
    np.zeros(8),
    np.array([30.0, 1.5, 2.0, 0.05, 0.1, 0.2, 0.08, -0.3]),   # climbing, banked, turning
])
def test_rate_outputs_are_the_kinematics_linearised(lin, trim):
    """The psi_dot and h_dot rows equal central differences of the rigid-body
    kinematics (attitude_rates, earth_velocity) about the trim state."""
    from dataclasses import replace
    m = replace(lin, trim_state=trim)
    Cm = m.output_matrix()

    def rates(x):
        u, v, w, p, q, r, th, ph = x
        return np.array([attitude_rates(p, q, r, th, ph)[2],
                         -earth_velocity(u, v, w, th, ph, 0.0)[2]])

    J = np.empty((2, 8))
    for j in range(8):
        d = np.zeros(8)
        d[j] = 1e-6
        J[:, j] = (rates(trim + d) - rates(trim - d)) / 2e-6
    np.testing.assert_allclose(Cm[8:], J, atol=1e-8)


def test_c_and_d_are_the_outputs_of_the_state_space_model(lin):
    """One output matrix: LinearModel.C is to_statespace's, D is zero, for y = Cx + Du."""
    sys = lin.to_statespace()
    np.testing.assert_array_equal(lin.C, lin.output_matrix())
    np.testing.assert_array_equal(np.asarray(sys.C), lin.C)
    assert lin.D.shape == (len(C.LINEAR_OUTPUTS), 4) and not lin.D.any()
    assert lin.outputs == C.LINEAR_OUTPUTS


def test_without_a_trim_state_the_rates_are_refused(lin):
    from dataclasses import replace
    with pytest.raises(ValueError, match="trim state"):
        replace(lin, trim_state=None).to_statespace()
