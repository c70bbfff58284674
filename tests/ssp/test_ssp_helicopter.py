"""Choosing the helicopter in an SSP: the parameter sets of ssp/helicopters/, a binding
that names the helicopter (ssv:String, applied by libcosim), ``ssp-run --helicopter``
against ``fmu-run --helicopter``, and an unknown name refused before the run."""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest

from heli_fmu.data.config import PARAMETER_INFO, helicopter_names, load_helicopter
from heli_fmu.ssp.cases import case

from .conftest import REPO, heli_fmu_cli
from .test_ssp import FEEDTHROUGH, read_csv

NS = {"ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
CASE = "fig04_hover_collective"


def _values(path) -> dict:
    out = {}
    for p in ET.parse(path).getroot().find("ssv:Parameters", NS):
        (el,) = list(p)
        kind = el.tag.split("}")[1]
        raw = el.get("value")
        out[p.get("name")] = {"String": str, "Integer": int, "Real": float,
                              "Boolean": lambda x: x == "true"}[kind](raw)
    return out


@pytest.mark.parametrize("name", helicopter_names())
def test_each_shipped_helicopter_has_its_parameter_set(name):
    """helicopter = its name, every helicopter parameter at the file's value (exact)."""
    v = _values(REPO / "ssp" / "helicopters" / f"{name}.ssv")
    assert v.pop("helicopter") == name
    assert v == load_helicopter(name).parameters()
    assert list(v) == list(PARAMETER_INFO)


def test_archives_carry_the_helicopter_sets(ssp_dist):
    with zipfile.ZipFile(ssp_dist / f"{CASE}.ssp") as z:
        names = set(z.namelist())
        heli = z.read("resources/Helicopter.ssv").decode()
    assert {f"resources/helicopters/{n}.ssv" for n in helicopter_names()} <= names
    assert '<ssv:String value="paper" />' in heli


def _bo105_by_name_only(ssp_dist, dest, name="bo105"):
    """The case archive unpacked, its Helicopter binding naming ``name`` and setting no
    helicopter parameter (every one from that file)."""
    with zipfile.ZipFile(ssp_dist / f"{CASE}.ssp") as z:
        z.extractall(dest)
    p = dest / "resources" / "Helicopter.ssv"
    text = p.read_text().replace('<ssv:String value="paper" />',
                                 f'<ssv:String value="{name}" />')
    text = re.sub(r'\s*<ssv:Parameter name="[a-z_]+\.[A-Za-z_]+">\s*<ssv:(Real|Integer)'
                  r'[^>]*/>\s*</ssv:Parameter>', "", text)
    p.write_text(text)
    assert not any("." in k for k in _values(p))
    return dest


def test_ssp_run_helicopter_is_fmu_run_helicopter(ssp_dist, tmp_path):
    """ssp-run --helicopter bo105 (libcosim, two passes) against fmu-run --helicopter
    bo105 (fmpy): every output within 1e-9 of its scale (measured about 6e-12, beta_d);
    a binding that only names bo105 (ssv:String) runs the same, bit for bit."""
    c = case(CASE)
    s_csv, f_csv, b_csv = tmp_path / "ssp.csv", tmp_path / "fmu.csv", tmp_path / "named.csv"
    p = heli_fmu_cli("ssp-run", ssp_dist / f"{CASE}.ssp", "--output", s_csv,
                     "--duration", 1.0, "--helicopter", "bo105")
    assert p.returncode == 0, p.stderr
    p = heli_fmu_cli("fmu-run", ssp_dist / "Helicopter.fmu", "--inflow", c.inflow,
                     "--mu", c.mu, "--step", f"{c.control}={math.degrees(c.size)}@{c.time}",
                     "--duration", 1.0, "--output", f_csv, "--helicopter", "bo105")
    assert p.returncode == 0, p.stderr
    s, f = read_csv(s_csv), read_csv(f_csv)
    assert list(s) == list(f)
    for name in f:
        first = 1 if name in FEEDTHROUGH else 0
        scale = max(np.max(np.abs(f[name])), 1e-12)
        err = np.max(np.abs(s[name][first:] - f[name][first:]))
        assert err <= 1e-9 * scale, f"{name}: {err:.3g} > 1e-9 x {scale:.3g}"
    folder = _bo105_by_name_only(ssp_dist, tmp_path / "named")
    p = heli_fmu_cli("ssp-run", folder, "--output", b_csv, "--duration", 1.0)
    assert p.returncode == 0, p.stderr
    named = read_csv(b_csv)
    assert all(np.array_equal(named[k], s[k]) for k in s)


def test_unknown_helicopter_in_a_binding_is_refused_before_the_run(ssp_dist, tmp_path):
    folder = _bo105_by_name_only(ssp_dist, tmp_path / "bad", name="bo106")
    p = heli_fmu_cli("ssp-run", folder, "--output", tmp_path / "x.csv")
    assert p.returncode == 2
    assert "'bo106' is not a shipped helicopter; valid: " + \
        ", ".join(helicopter_names()) in p.stderr
    assert not (tmp_path / "x.csv").exists()


def test_ecos_applies_a_binding_that_names_the_helicopter(ssp_dist, tmp_path):
    """Ecos (C++ host) applies the ssv:String: its run reports bo105, bo105's mass and
    bo105's trim collective (to the 6 decimals of its CSV)."""
    import csv
    import shutil

    from heli_fmu.model import HelicopterModel
    from heli_fmu.solvers.trim import FlightCondition
    folder = _bo105_by_name_only(ssp_dist, tmp_path / "named")
    archive = shutil.make_archive(str(tmp_path / "named_bo105"), "zip", folder)
    ssp = Path(archive).with_suffix(".ssp")
    Path(archive).rename(ssp)
    work = tmp_path / "ecos_out"
    work.mkdir()
    p = heli_fmu_cli("ecos", "--output", work / f"{ssp.stem}.csv", "simulate", "--path", ssp,
                     "--stepSize", "0.01", "--stopTime", "0.1", "--parameterSet", CASE,
                     "-l", "warn", cwd=work)
    assert p.returncode == 0, p.stdout + p.stderr
    with open(work / f"{ssp.stem}.csv", newline="") as f:
        head, first = [next(csv.reader(f)) for _ in range(2)]
    row = {h.strip(): v.strip() for h, v in zip(head, first)}
    bo105 = load_helicopter("bo105")
    trim = HelicopterModel(bo105, inflow=case(CASE).inflow).trim(
        FlightCondition(mu=case(CASE).mu))
    assert row["Helicopter::helicopter[STR]"] == "bo105"
    assert float(row["Helicopter::body.mass[REAL]"]) == bo105.body.mass
    assert float(row["Helicopter::trim_theta_0[REAL]"]) == pytest.approx(
        trim.controls[0], abs=1e-6)
