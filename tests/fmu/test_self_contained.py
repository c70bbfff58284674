"""Every shipped FMU imports from its own resources and declared requirements alone
(fmu/build.py check_self_contained, run by the build): a bundle that lacks a module it
imports fails the check instead of quietly importing the project's installed package."""

from __future__ import annotations

import zipfile

import pytest

from heli_fmu.fmu.build import BuildError, check_self_contained


def _without(fmu, tmp_path, member):
    out = tmp_path / fmu.name
    with zipfile.ZipFile(fmu) as zin, zipfile.ZipFile(out, "w") as zout:
        assert member in zin.namelist()
        for info in zin.infolist():
            if info.filename != member:
                zout.writestr(info, zin.read(info))
    return out


def test_the_shipped_fmus_are_self_contained(fmus):
    check_self_contained(fmus["main"], "helicopter_fmu_slave")
    check_self_contained(fmus["osp"], "helicopter_fmu_slave")
    check_self_contained(fmus["dir"] / "ControlInputs.fmu", "control_inputs_fmu",
                         refused=("heli_fmu", "control_inputs_lib"))


def test_control_inputs_without_the_registry_its_conventions_read_fails(fmus, tmp_path):
    """What ControlInputs.fmu shipped before: conventions without the inflow registry,
    which the environment's heli_fmu then stood in for."""
    broken = _without(fmus["dir"] / "ControlInputs.fmu", tmp_path,
                      "resources/control_inputs_lib/physics/inflow/registry.py")
    with pytest.raises(BuildError, match="not self-contained.*registry"):
        check_self_contained(broken, "control_inputs_fmu",
                             refused=("heli_fmu", "control_inputs_lib"))


def test_a_helicopter_bundle_without_a_solver_fails(fmus, tmp_path):
    broken = _without(fmus["main"], tmp_path, "resources/heli_fmu/solvers/trim.py")
    with pytest.raises(BuildError, match="heli_fmu.solvers.trim"):
        check_self_contained(broken, "helicopter_fmu_slave")
