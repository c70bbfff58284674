"""What a newcomer met (issue 25): plain trim output, hq's summary line, what .gitignore
covers, the fmpy example's inputs, the benchmark's accuracy line."""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import pytest

from cli_helpers import run_cli

REPO = Path(__file__).resolve().parents[2]


def test_plain_trim_names_the_helicopter_speed_and_power(capsys):
    code, out, err = run_cli(capsys, "trim", "--helicopter", "bo105", "--speed-kt", "80")
    assert code == 0, err
    head, *rows = out.splitlines()
    assert "MBB Bo105" in head and "(80 kt)" in head
    code, js, _ = run_cli(capsys, "trim", "--helicopter", "bo105", "--speed-kt", "80", "--json")
    d = json.loads(js)
    assert d["helicopter"].startswith("MBB Bo105") and d["speed_kt"] == pytest.approx(80.0)
    powers = {r.split()[0]: float(r.split()[1]) for r in rows if r.strip().startswith("P_")}
    assert powers == {"P_mr": round(d["P_mr"] / 1000, 2),
                      "P_tr": round(d["P_tr"] / 1000, 2),
                      "P_total": round(d["P_total"] / 1000, 2)}
    assert all(r.endswith(" kW") for r in rows if r.strip().startswith("P_"))


@pytest.mark.parametrize("given,shown", [("hq/", "hq/"), ("hq", "hq/"), ("a/hq//", "a/hq//")])
def test_hq_summary_names_the_folder_once(capsys, monkeypatch, tmp_path, given, shown):
    from heli_fmu.hq import report
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(report, "assess_and_write",
                        lambda *a, **k: {"timing_s": {"total": 1.0}})
    code, out, err = run_cli(capsys, "hq", "--output", given, "--quiet")
    assert code == 0, err
    assert out.startswith(f"wrote {shown} (hq.json")


def _documented_outputs() -> list[str]:
    text = (REPO / "README.md").read_text()
    names = re.findall(r"--output ([\w./-]+)", text) + re.findall(r"to_csv\(\"([^\"]+)\"\)",
                                                                  text)
    return sorted({n for n in names if n != "-"})


def test_gitignore_covers_what_the_readme_writes():
    names = _documented_outputs()
    assert {"run.parquet", "hq/", "fmu.csv", "results"} <= set(names)
    # a folder (hq/, results, results/envelope) by a file in it
    paths = [n + "x.json" if n.endswith("/") else n if "." in Path(n).name else n + "/x"
             for n in names]
    paths += ["bench.json", "dist/Helicopter.fmu", "results/envelope/sweep.zarr/x"]
    p = subprocess.run(["git", "check-ignore", "--no-index", *paths], cwd=REPO,
                       capture_output=True, text=True)
    assert sorted(p.stdout.split()) == sorted(paths)
    # the sources that share those names are not ignored
    p = subprocess.run(["git", "check-ignore", "--no-index", "heli_fmu/hq/new.py",
                        "tests/hq/test_new.py"], cwd=REPO, capture_output=True, text=True)
    assert p.stdout == ""


def test_fmpy_example_gives_every_input():
    """fmpy warns 'missing input for variable ...' for each FMU input the array lacks."""
    from heli_fmu.fmu import interface as I
    text = (REPO / "docs" / "fmu.md").read_text()
    example = text[text.index("## Use from fmpy"):]
    example = example[example.index("```python"):example.index("```\n", 10)]
    given = re.findall(r'\("(\w+)", float\)', example)
    assert given[0] == "time" and tuple(given[1:]) == I.INPUTS


def test_bench_accuracy_line_explains_none():
    from heli_fmu.bench import accuracy_line
    line = accuracy_line("euler", {"coarsest_accurate_step_deg": None,
                                   "worst_relative_error_by_step": {"10.0": 0.5, "5.0": 0.2,
                                                                    "1.0": 0.043}})
    assert "None" not in line
    assert "none of the steps tried (10.0, 5.0, 1.0 deg)" in line and "1.0 deg" in line
    assert "4.3 %" in line
    line = accuracy_line("rk4", {"coarsest_accurate_step_deg": 15.0,
                                 "worst_relative_error_by_step": {"15.0": 0.001}})
    assert line.endswith("reference: 15.0 deg")
