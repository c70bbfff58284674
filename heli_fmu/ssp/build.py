"""Build the SSP package: ``dist/ControlInputs.fmu`` and one ``dist/<case>.ssp`` per case.

    build_ssp(Path("dist"), Path("ssp"))         # heli-fmu build, python build_fmu.py
    heli-fmu ssp-build --write-sources           # regenerate ssp/ (then commit it)

The parts: sources.py writes the committed sources in ssp/ (from ``cases.CASES``,
``heli_fmu.data.config`` and ``heli_fmu.fmu.interface``), control_inputs_build.py builds
ControlInputs.fmu, archive.py packs and reads back the archives; this module runs them.

Archive ``dist/<case>.ssp``: that SSD (stop time = the case's duration), the OSP-variant
``Helicopter.fmu`` (plain Integer ``inflow_model``/``integrator``: libcosim and Ecos ignore
FMI Enumerations), ``ControlInputs.fmu``, and per component ONE parameter set named after
the case: ``Helicopter.ssv`` = helicopters/paper.ssv + the case's ``Helicopter.*`` values,
``ControlInputs.ssv`` = the case's ``ControlInputs.*`` values + the trim controls. The
merge is done here because libcosim applies only the first parameter binding of a
component and Ecos one named set, while SSP 1.0 would apply all bindings in order.

The trim controls in ``ControlInputs.ssv`` are the Helicopter FMU's own calculated
parameters ``trim_theta_*`` for the case, read by initialising the packed system in
libcosim (in a subprocess); ``heli-fmu ssp-run`` reads them again at run time (two-pass
run), so an edited archive stays consistent. Engines without that pass (Ecos, other SSP
tools) use the values written here.
"""

from __future__ import annotations

from pathlib import Path

from .archive import helicopter_fmu_for_ssp, pack, read_trims  # noqa: F401 (the build's API)
from .control_inputs_build import build_control_inputs  # noqa: F401
from .sources import SSPBuildError, write_sources  # noqa: F401 (the build's API)


def _quiet(_text: str) -> None:
    pass


def build_ssp(dist_dir: Path, ssp_dir: Path, echo=_quiet) -> list[Path]:
    """dist_dir/ControlInputs.fmu and dist_dir/<case>.ssp for every case file in
    ssp_dir/cases/; ``echo(text)`` hears each stage. Needs dist_dir/osp/Helicopter.fmu
    (python build_fmu.py). Returns the written paths."""
    dist_dir, ssp_dir = Path(dist_dir), Path(ssp_dir)
    heli = helicopter_fmu_for_ssp(dist_dir)
    names = sorted(p.stem for p in (ssp_dir / "cases").glob("*.ssv"))
    if not names:
        raise SSPBuildError(f"no case files in {ssp_dir / 'cases'}")
    echo("building ControlInputs.fmu (pythonfmu)")
    control = build_control_inputs(dist_dir)
    echo(f"built {control}; packing {len(names)} SSP archives")
    archives = [pack(n, ssp_dir, heli, control, dist_dir / f"{n}.ssp") for n in names]
    echo(f"reading each archive's trim controls: libcosim initialises the {len(names)} "
         f"systems, in one process (the longest stage)")
    trims = read_trims(archives, echo=echo)
    for n, a in zip(names, archives):
        pack(n, ssp_dir, heli, control, a, trims[str(a)])
    echo(f"wrote {len(archives)} SSP archives to {dist_dir}/ (trim controls from "
         f"{heli.relative_to(dist_dir) if heli.is_relative_to(dist_dir) else heli})")
    return [control, *archives]

