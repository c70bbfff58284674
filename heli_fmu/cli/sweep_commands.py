"""``heli-fmu sweep | fmu-sweep``: envelope sweeps and FMU run sweeps on dask
(heli_fmu.sweep). A bad spec is a SpecError (a ConfigError): one line, exit status 2,
before any work; failed points are results (exit status 0)."""

from __future__ import annotations

import os
from pathlib import Path

from .errors import CLIError
from .types import scheduler_address, whole_number


def _engine_args(p, writes: str) -> None:
    p.add_argument("--output", required=True, metavar="DIR",
                   help=f"output folder ({writes}); the same command "
                        "resumes an interrupted sweep there; one sweep at a time")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--workers", type=whole_number, default=None, metavar="N",
                   help="worker processes of the local cluster (default: one per core; "
                        "at most 4 per core)")
    g.add_argument("--scheduler", type=scheduler_address, default=None,
                   metavar="tcp://HOST:PORT",
                   help="run on an existing dask cluster instead (dask scheduler / "
                        "dask worker ADDRESS)")
    p.add_argument("--quiet", action="store_true", help="no progress bar or dashboard line")


def _summary(report, what: str) -> None:
    counts = ", ".join(f"{k} {v}" for k, v in report.counts.items() if v and k != "missing")
    rate = f" in {report.wall_s:.1f} s ({report.rate:.2f} points/s)" if report.computed else ""
    print(f"wrote {report.output / 'sweep.zarr'}: {report.total} {what} ({counts}); "
          f"computed {report.computed}{rate}, {report.already_done} were already done")


def _check_engine_args(args) -> None:
    """--workers within the bound (before the spec is read: nothing has started)."""
    from ..sweep import engine
    if args.workers is not None and args.workers > engine.max_workers():
        raise CLIError(f"--workers {args.workers}: at most {engine.max_workers()} local "
                       f"worker processes ({engine.MAX_WORKERS_PER_CORE} per core on "
                       f"{os.cpu_count() or 1} cores)")


def cmd_sweep(args) -> int:
    from ..sweep import engine
    from ..sweep.spec import load_spec
    _check_engine_args(args)
    spec = load_spec(args.spec)
    report = engine.run(spec, args.output, workers=args.workers, scheduler=args.scheduler,
                        quiet=args.quiet)
    _summary(report, "points")
    return 0


def cmd_fmu_sweep(args) -> int:
    from ..sweep import engine
    from ..sweep.spec import load_fmu_spec
    from .fmu_commands import check_fmu
    _check_engine_args(args)
    if not Path(args.fmu).is_file():
        raise CLIError(f"no such FMU: {args.fmu} (build it with: python build_fmu.py)")
    spec = load_fmu_spec(args.spec)
    check_fmu(args.fmu)          # fmu-run's check (the spec first, as fmu-run's arguments)
    report = engine.run(spec, args.output, workers=args.workers, scheduler=args.scheduler,
                        quiet=args.quiet, fmu=args.fmu)
    _summary(report, "runs")
    return 0


def add_commands(sub) -> None:
    """sweep and fmu-sweep."""
    p = sub.add_parser("sweep", help="envelope sweep (trim, power, eigenvalues) on dask")
    p.add_argument("spec", metavar="SPEC.toml", help="sweep specification (docs/sweeps.md)")
    _engine_args(p, "store sweep.zarr, plots/")
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("fmu-sweep", help="Monte Carlo / grid of FMU runs (fmpy) on dask")
    p.add_argument("fmu", help="the FMU, e.g. dist/Helicopter.fmu")
    p.add_argument("spec", metavar="SPEC.toml", help="fmu-sweep specification "
                                                     "(docs/sweeps.md)")
    _engine_args(p, "store sweep.zarr; no plots")
    p.set_defaults(func=cmd_fmu_sweep)
