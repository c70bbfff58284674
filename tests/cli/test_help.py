"""Every --help: each option's default is shown, and --inflow names every spelling it
takes (issue 25)."""

from __future__ import annotations

import argparse

import pytest

from heli_fmu.cli import build_parser
from heli_fmu.cli.types import inflow_model


def subcommands():
    ap = build_parser()
    (sub,) = [a for a in ap._actions if isinstance(a, argparse._SubParsersAction)]
    return sub.choices


def shown(default) -> tuple[str, ...]:
    if isinstance(default, float):
        return (repr(default), f"{default:g}")
    return (str(default),)


def test_every_default_is_in_the_help():
    missing = []
    for name, parser in subcommands().items():
        for action in parser._actions:
            d = action.default
            if not action.option_strings or d in (None, False, [], argparse.SUPPRESS):
                continue
            formatter = parser._get_formatter()
            text = formatter._expand_help(action) if action.help else ""
            text = " ".join(text.split())
            if not any(f"default: {s}" in text or f"default {s}" in text
                       for s in shown(d)):
                missing.append(f"{name} {action.option_strings[0]} (default {d!r}): {text!r}")
    assert missing == []


@pytest.mark.parametrize("command", ["trim", "linearize", "simulate", "hq", "fmu-run"])
def test_inflow_help_names_every_accepted_spelling(command):
    parser = subcommands()[command]
    (action,) = [a for a in parser._actions if "--inflow" in a.option_strings]
    text = " ".join(parser._get_formatter()._expand_help(action).split())
    for spelling in ("uniform", "drees", "updated-drees", "updated_drees", "dynamic"):
        assert spelling in text
        assert inflow_model(spelling)
    assert "any case" in text and inflow_model("Dynamic") == "dynamic"


@pytest.mark.parametrize("command,option,default", [
    ("trim", "--inflow", "dynamic"), ("simulate", "--inflow", "dynamic"),
    ("simulate", "--duration", "5.0"), ("simulate", "--azimuth-step", "0.5"),
    ("simulate", "--integrator", "rk4"), ("reproduce", "--output", "results"),
    ("hq", "--inflow", "dynamic"), ("linearize", "--inflow", "dynamic"),
])
def test_the_issues_options_show_their_default(capsys, command, option, default):
    with pytest.raises(SystemExit):
        build_parser().parse_args([command, "--help"])
    out = " ".join(capsys.readouterr().out.split())
    start = out.index(f" {option} ", out.index("options:"))
    assert f"(default: {default})" in out[start:start + 400]


# --- heli-fmu ecos: its help, and outputs only where asked ------------------------------

def test_ecos_help_is_the_runners_without_a_temporary_path(capfd):
    from heli_fmu.cli import main
    assert main(["ecos", "--help"]) == 0
    out = capfd.readouterr().out
    assert out.startswith("usage: heli-fmu ecos [--output FILE.csv]")
    assert "Usage: heli-fmu ecos" in out and "Subcommands:" in out
    assert main(["ecos", "simulate", "--help"]) == 0
    out = capfd.readouterr().out
    assert "Usage: heli-fmu ecos simulate" in out and "heli_fmu_ecos_" not in out


FAKE_ECOS = """#!/bin/sh
echo "$@" > "$ARGS_FILE"
echo "time,x" > case.csv
"""


@pytest.fixture
def fake_ecos(tmp_path, monkeypatch):
    from heli_fmu.ssp import ecos
    exe = tmp_path / "bin" / "ecos"
    exe.parent.mkdir()
    exe.write_text(FAKE_ECOS)
    exe.chmod(0o755)
    monkeypatch.setattr(ecos, "command", lambda: exe)
    monkeypatch.setenv("ARGS_FILE", str(tmp_path / "args.txt"))
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    return tmp_path


def test_ecos_simulate_writes_no_csv_unless_asked(capsys, fake_ecos):
    from cli_helpers import run_cli
    code, _, err = run_cli(capsys, "ecos", "simulate", "--path", "x.ssp", "--stepSize", "0.01")
    assert code == 0
    assert "--noCsv" in (fake_ecos / "args.txt").read_text().split()
    assert "no CSV written" in err


def test_ecos_output_is_where_asked(capsys, fake_ecos):
    from cli_helpers import run_cli
    out = fake_ecos / "results" / "e.csv"
    out.parent.mkdir()
    code, stdout, err = run_cli(capsys, "ecos", "--output", out, "simulate", "--path",
                                "x.ssp", "--stepSize", "0.01")
    assert code == 0, err
    assert out.read_text() == "time,x\n"
    args = (fake_ecos / "args.txt").read_text().split()
    assert "--noCsv" not in args and args[args.index("--path") + 1] == str(
        fake_ecos / "work" / "x.ssp")
    assert list((fake_ecos / "work").iterdir()) == []
    assert sorted(p.name for p in out.parent.iterdir()) == ["e.csv"]
    assert f"wrote {out}" in stdout
