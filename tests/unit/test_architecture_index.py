"""Every function named in the equation table of docs/architecture.md exists."""

from __future__ import annotations

import importlib
import re
from pathlib import Path

import pytest

DOC = Path(__file__).resolve().parents[2] / "docs" / "architecture.md"
#: a table row whose last cell is a backquoted dotted name
ROW = re.compile(r"^\|[^|]*\|[^|]*\|\s*`(heli_fmu\.[\w.]+)`\s*\|\s*$")


def table_names() -> list[str]:
    text = DOC.read_text(encoding="utf-8")
    table = text.split("## Equations of the paper", 1)[1]
    return [m.group(1) for line in table.splitlines() if (m := ROW.match(line))]


def resolve(dotted: str):
    """The object of a dotted name: the longest importable module, then attributes."""
    parts = dotted.split(".")
    for i in range(len(parts) - 1, 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ModuleNotFoundError:
            continue
        for attr in parts[i:]:
            obj = getattr(obj, attr)
        return obj
    raise ModuleNotFoundError(dotted)


def test_the_table_names_the_paper_equations():
    names = table_names()
    text = DOC.read_text(encoding="utf-8")
    assert len(names) >= 30
    for eq in ("(1)", "(2)", "(3)", "(4)-(5)", "(6a)", "(7a)", "(8a)", "(9)", "(10)"):
        assert eq in text, eq


@pytest.mark.parametrize("dotted", table_names())
def test_each_named_function_exists(dotted):
    assert callable(resolve(dotted)), dotted


def _package_sources() -> dict[Path, str]:
    package = DOC.parents[1] / "heli_fmu"
    return {p: p.read_text(encoding="utf-8") for p in package.rglob("*.py")}


@pytest.mark.parametrize("dotted", table_names())
def test_each_named_function_is_on_the_packages_path(dotted):
    """A function of the index is called somewhere in heli_fmu (the kernel or a solver),
    not only by tests: the index names the code that runs."""
    name = dotted.rsplit(".", 1)[1]
    calls = sum(len(re.findall(rf"\b{name}\b", text)) - len(re.findall(rf"\bdef {name}\b", text))
                for text in _package_sources().values())
    assert calls > 0, f"{dotted} is called nowhere in heli_fmu"


def diagram_modules() -> set[str]:
    """Module paths (relative to heli_fmu/) the layer diagram of docs/architecture.md
    lists: a line naming a folder (``heli_fmu/physics/``, ``physics/rotor/``) sets it for
    the ``*.py`` names that follow it; ``heli_fmu/x.py`` is a module at the root."""
    block = DOC.read_text(encoding="utf-8").split("```", 2)[1]
    folder, out = "", set()
    for line in block.splitlines():
        for token in re.findall(r"[\w/]+/|\w+\.py", line):
            if token.endswith("/"):
                folder = token.removeprefix("heli_fmu/")
            else:
                out.add(folder + token)
    return out


def test_the_layer_diagram_lists_every_module():
    package = DOC.parents[1] / "heli_fmu"
    modules = {p.relative_to(package).as_posix() for p in package.rglob("*.py")
               if p.name != "__init__.py"}
    listed = diagram_modules()
    assert modules - listed == set(), "not in docs/architecture.md's diagram"
    inits = {p.relative_to(package).as_posix() for p in package.rglob("__init__.py")}
    assert listed - modules - inits == set(), "in the diagram, not in heli_fmu"
