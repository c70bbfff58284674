"""Metrics of the helicopter's 8-state linear model: the exports agree with each other
and with python-control, and every Level is reported as the boundary data allow."""

import json

import numpy as np
import pytest

from heli_fmu.physics import conventions as C
from heli_fmu.hq.boundaries import NOT_ASSESSED, load_boundaries
from heli_fmu.hq.frequency import linear_frequency_response, log_grid
from heli_fmu.hq.linear_metrics import AXES, linear_heave, linear_summary


@pytest.fixture(scope="module")
def lin(get_model, get_trim):
    return get_model("drees").linearize(get_trim("drees"), perturbation_scale=0.1)


def test_bode_data_equal_python_control(lin):
    import control
    sys = lin.to_statespace()
    omega = log_grid(0.1, 50.0, 200)
    for ctrl in C.CONTROLS:
        bode = linear_frequency_response(lin, ctrl, omega)
        assert set(bode) == set(C.FREQUENCY_RESPONSE_OUTPUTS)
        fr = control.frequency_response(sys[:, C.CONTROLS.index(ctrl)], omega)
        H = np.asarray(fr.complex).reshape(len(C.LINEAR_OUTPUTS), len(omega))
        for name in ("p", "q", "r", "phi", "theta", C.VERTICAL_RATE):
            np.testing.assert_allclose(bode[name].response,
                                       H[C.LINEAR_OUTPUTS.index(name)], rtol=1e-10)
        psi_dot = H[C.LINEAR_OUTPUTS.index(C.HEADING_RATE)]
        np.testing.assert_allclose(bode["psi"].response, psi_dot / (1j * omega),
                                   rtol=1e-10)


def test_heave_fit_of_the_linear_model(lin):
    fit = linear_heave(lin)
    # hover heave of a helicopter is close to first order (why ADS-33E fits it so);
    # its time constant is near -1/Z_w, the heave subsidence of the model
    assert fit.r_squared > 0.99
    assert 0.5 < fit.T * -lin.A[C.IW, C.IW] < 1.5
    assert fit.K * np.sign(-lin.B[C.IW, 0]) > 0


def test_summary_reports_every_metric_and_level(lin):
    s = json.loads(json.dumps(linear_summary(lin, load_boundaries())))
    for axis in AXES:
        assert {"bandwidth_rad_s", "phase_delay_s", "level"} <= set(s[axis])
    assert {"T_s", "tau_s", "K_m_s_per_rad", "level"} <= set(s["heave"])
    poles = [complex(m["real_1_s"], m["imag_rad_s"]) for m in s["modes"]]
    np.testing.assert_allclose(np.sort_complex(poles), np.sort_complex(lin.eigenvalues()))
    for m in s["modes"]:
        z = complex(m["real_1_s"], m["imag_rad_s"])
        assert m["natural_frequency_rad_s"] == pytest.approx(abs(z))
        assert m["damping_ratio"] == pytest.approx(-z.real / abs(z))
    shipped = load_boundaries()
    for metric in (*AXES, "heave"):
        if not shipped.for_metric(metric):
            assert s[metric]["level"]["text"] == NOT_ASSESSED
