"""The assessment of hover: every metric present and finite, one progress line per
sweep, Levels "not assessed" with the shipped (empty) boundary file and assessed from a
user's file; the reproduce columns."""

import math

import pytest
from .hq_settings import INFLOW, TINY

from heli_fmu.hq.assess import assess, reproduce_columns, stderr_progress
from heli_fmu.hq.boundaries import NOT_ASSESSED, OUTSIDE
from heli_fmu.solvers.trim import FlightCondition

GROUPS = ("roll", "pitch", "yaw")


@pytest.fixture
def hover(hover_assessment):
    return hover_assessment


def finite(x):
    return isinstance(x, float) and math.isfinite(x)


def test_hover_has_every_metric_finite(hover):
    r, _ = hover
    for axis in ("roll", "pitch"):
        assert finite(r[axis]["bandwidth_rad_s"]) and r[axis]["bandwidth_rad_s"] > 0
        assert finite(r[axis]["linear"]["bandwidth_rad_s"])
        assert r[axis]["criterion"] in ("phase", "gain")
    for axis in GROUPS:
        assert "phase_delay_s" in r[axis] and "inputs" in r[axis]
        b = r["frequency_responses"][axis]
        assert len(b["omega_rad_s"]) == len(b["magnitude_db"]) == len(b["coherence"]) > 10
    for key in ("K_m_s_per_rad", "T_s", "tau_s", "r_squared"):
        assert finite(r["heave"][key])
    assert r["heave"]["T_s"] > 0 and r["heave"]["r_squared"] > 0.9
    for axis in ("roll", "pitch"):
        assert len(r["quickness"][axis]) == len(TINY.quickness_sizes_deg)
        assert all(finite(p["quickness_1_s"]) and p["quickness_1_s"] > 0
                   for p in r["quickness"][axis])
    poles = r["modes"]["poles"]
    assert len(poles) == 8 and all(finite(p["damping_ratio"]) for p in poles)
    for name in ("pitch_due_to_roll", "roll_due_to_pitch"):
        assert finite(r["coupling"][name]["ratio_db"])


def test_progress_is_one_line_per_sweep_with_its_time(hover, capsys):
    _, lines = hover
    sweeps = [m for m in lines if "sweep" in m]
    assert len(sweeps) == 3 and all(m.rstrip().endswith(" s") for m in sweeps)
    stderr_progress("a line")
    assert capsys.readouterr().err == "a line\n"


def test_shipped_boundaries_assess_nothing(hover):
    r, _ = hover
    levels = [r[a]["level"] for a in GROUPS] + [r["heave"]["level"],
                                                r["modes"]["level"]]
    levels += [c["level"] for c in r["coupling"].values()]
    levels += [p["level"] for pts in r["quickness"].values() for p in pts]
    assert all(lv["text"] == NOT_ASSESSED and lv["level"] is None for lv in levels)


USER_FILE = """
schema = 1
boundary = [{{metric = "hover_low_speed.pitch", level = 1, kind = "region", {PITCH}}},
            {{metric = "heave", level = 1, x = "T_s", kind = "max", limit = 1e-6, {HEAVE}}}]
""".format(PITCH='x = "bandwidth_rad_s", y = "phase_delay_s", points = [[0.0, -10.0], '
                 '[1000.0, -10.0], [1000.0, 10.0], [0.0, 10.0]], source = {document = '
                 '"test document", section = "1.1", figure = "1"}',
           HEAVE='source = {document = "test document", section = "1.2", table = "1"}')


def test_user_boundary_file_is_used(get_model, tmp_path):
    """A made-up file (not handling-qualities data): a region holding any pitch point, a
    heave limit nothing meets, nothing for roll; the linear model from rotor_linear."""
    path = tmp_path / "user.toml"
    path.write_text(USER_FILE)
    calls = []

    def rotor_linear(model, op):          # stands in for a rotor-state linear model
        calls.append(op)
        return model.linearize(op)

    r = assess(get_model(INFLOW), FlightCondition(mu=0.0), boundaries=path,
               rotor_linear=rotor_linear, settings=TINY)
    assert len(calls) == 1 and calls[0].condition.mu == 0.0
    assert finite(r["pitch"]["phase_delay_s"])      # the region needs both metrics
    assert r["pitch"]["level"]["level"] == 1
    assert r["pitch"]["level"]["sources"] == ["test document, para. 1.1, figure 1"]
    assert r["heave"]["level"]["text"] == OUTSIDE
    assert r["roll"]["level"]["text"] == NOT_ASSESSED
    assert r["boundary_file"] == str(path)
    assert r["boundary_regions"][0]["metric"] == "hover_low_speed.pitch"


def test_forward_flight_has_no_heave_fit(get_model):
    cols = reproduce_columns(get_model, conditions=((0.1, "mu = 0.1"),),
                             inflows=("uniform",), settings=TINY)
    (col,) = cols["columns"]
    r = cols["results"][col]
    assert r["heave"]["T_s"] is None and r["heave"]["level"]["text"] == NOT_ASSESSED
    assert "| roll omega_BW (rad/s) |" in cols["markdown"]
    assert dict(cols["rows"])["heave T_hdot_eq (s)"][col] is None
