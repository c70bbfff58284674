"""``heli-fmu ssp-run | ecos | ssp-build``: SSP archives with libcosim or Ecos, and their
build (heli_fmu.ssp)."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from .model_commands import say
from .types import in_range, output_path


def cmd_ssp_run(args) -> int:
    """Exit status 2 for a bad archive or a value an FMU refuses (SSPError), 1 when the
    simulation fails (SSPRunError, the FMU's reason in the message)."""
    from ..output.atomic import check_output_path
    from ..ssp import runner
    check_output_path(args.output)        # an unwritable path fails before the run
    result = runner.run(args.archive, args.step_size, args.duration, args.helicopter)
    runner.write_csv(result, args.output)
    trims = ", ".join(f"{c}.{n} = {math.degrees(v):.4f} deg"
                      for c, d in result.trims.items() for n, v in d.items())
    say(args, f"wrote {args.output}: {len(result.rows)} rows, {len(result.columns)} columns"
        + (f" (pass 1 trim: {trims})" if trims else ""))
    return 0


def cmd_ecos(args) -> int:
    from ..ssp import ecos
    return ecos.run(args.ecos_args).returncode


def cmd_ssp_build(args) -> int:
    from .progress import Progress
    from ..ssp.build import build_ssp, write_sources
    progress = Progress(quiet=args.quiet)
    if args.write_sources:
        for p in write_sources(Path(args.ssp_dir)):
            print(f"wrote {p}")
    if not args.no_archives:
        build_ssp(Path(args.dist), Path(args.ssp_dir), echo=progress.stage)
    return 0


def add_commands(sub) -> None:
    """ssp-run, ecos and ssp-build."""
    from ..data.config import helicopter_names
    from ..fmu.interface import MAX_COMMUNICATION_STEP, MIN_COMMUNICATION_STEP
    from ..solvers.simulate import MAX_DURATION
    p = sub.add_parser("ssp-run", help="simulate an SSP archive with libcosim, to CSV")
    p.add_argument("archive", help="dist/<case>.ssp (or an SSP folder, or its .ssd)")
    p.add_argument("--output", required=True, type=output_path,
                   help="CSV file (- for standard output; see heli-fmu simulate)")
    p.add_argument("--step-size", default=None,
                   type=in_range(MIN_COMMUNICATION_STEP, MAX_COMMUNICATION_STEP, "s",
                                 include_lo=True),
                   help="communication step, s (default: the archive's, 0.01)")
    p.add_argument("--duration", type=in_range(0.0, MAX_DURATION, "s"), default=None,
                   help="simulated time, s (default: the archive's stop time)")
    p.add_argument("--helicopter", choices=helicopter_names(), default=None,
                   help="fly this shipped helicopter: its `helicopter` and every helicopter "
                        "parameter replace the archive's; the case's flight condition and "
                        "input stay (default: the archive's)")
    p.set_defaults(func=cmd_ssp_run)

    p = sub.add_parser("ecos", help="run Ecos' command-line runner (ecospy) with its "
                                    "libraries found, e.g. ecos simulate --path X.ssp ...",
                       add_help=False)
    p.add_argument("ecos_args", nargs=argparse.REMAINDER,
                   help="arguments for ecos (try: heli-fmu ecos --help)")
    p.set_defaults(func=cmd_ecos)

    p = sub.add_parser("ssp-build", help="build ControlInputs.fmu and the SSP archives "
                                         "(needs DIST/osp/Helicopter.fmu: build_fmu.py)")
    p.add_argument("--write-sources", action="store_true",
                   help="regenerate the SSP sources in --ssp-dir from heli_fmu.ssp.cases "
                        "(then commit them)")
    p.add_argument("--ssp-dir", default="ssp", metavar="DIR",
                   help="the SSP sources (SystemStructure.ssd, *.ssv; default ssp)")
    p.add_argument("--dist", default="dist", metavar="DIR",
                   help="build archives into DIR (default dist)")
    p.add_argument("--no-archives", action="store_true", help="only --write-sources")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    p.set_defaults(func=cmd_ssp_build)
