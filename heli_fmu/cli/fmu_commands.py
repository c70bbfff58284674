"""``heli-fmu fmu-run | validate-fmu``: the FMU through fmpy (heli_fmu.fmu.harness).

    heli-fmu fmu-run dist/Helicopter.fmu --inflow dynamic --mu 0 [--helicopter bo105] \
        --step theta_0=1.0@0.5 --duration 5 --output fmu.csv [--cross-check DIR]
    heli-fmu validate-fmu dist/Helicopter.fmu [--helicopter bo105] [--cross-check DIR]
"""

from __future__ import annotations

import math
from pathlib import Path

from ..physics import conventions as C
from .errors import CLIError
from .model_commands import add_inflow_arg, add_speed_args, resolve_mu, say
from .progress import Progress
from .types import finite, in_range, output_path, positive


def case_from_args(args):
    """The harness Case of fmu-run's arguments (every value checked; no FMU opened). The
    FMU flies the shipped helicopter of --helicopter (default the paper's): --speed-kt
    uses its tip speed."""
    from ..data.config import load_helicopter
    from ..fmu.harness import Case
    from ..solvers.simulate import (check_azimuth_step, check_run_size, check_step_count,
                                    parse_step)
    from ..solvers.trim import FlightCondition
    heli = load_helicopter(args.helicopter)
    resolve_mu(args, heli)
    try:
        steps = tuple(parse_step(s) for s in args.step)
        FlightCondition(mu=args.mu, turn_rate=math.radians(args.turn_rate))
        check_run_size(args.duration, args.comm_step, "--comm-step")
        check_azimuth_step(args.azimuth_step)
        check_step_count(args.duration, math.radians(args.azimuth_step)
                         / heli.main_rotor.angular_speed, args.azimuth_step)
    except ValueError as exc:
        raise CLIError(str(exc)) from None
    return Case("fmu-run", args.inflow, args.mu, math.radians(args.turn_rate),
                args.azimuth_step, args.integrator, steps, args.duration, args.comm_step,
                helicopter=args.helicopter)


def check_fmu(path: str) -> Path:
    """The path of a file that is an FMU (a zip with a model description that fmpy reads)
    and is the helicopter (has its inputs, outputs and calculated parameters)."""
    import zipfile

    from ..fmu import interface as I
    p = Path(path)
    if not p.is_file():
        raise CLIError(f"no such FMU: {path} (build it with: python build_fmu.py)")
    if not zipfile.is_zipfile(p):
        raise CLIError(f"{path} is not an FMU (not a zip file)")
    try:
        with zipfile.ZipFile(p) as z:
            has_md = "modelDescription.xml" in z.namelist()
    except (zipfile.BadZipFile, OSError) as exc:
        raise CLIError(f"{path} is not an FMU ({exc})") from None
    if not has_md:
        raise CLIError(f"{path} is not an FMU (no modelDescription.xml in the archive)")
    from fmpy import read_model_description
    try:
        md = read_model_description(str(p))
    except Exception as exc:      # noqa: BLE001 - fmpy raises several types
        raise CLIError(f"{path}: the model description cannot be read: "
                       f"{' '.join(str(exc).split())}") from None
    names = {v.name for v in md.modelVariables}
    missing = [n for n in (*I.INPUTS, *I.OUTPUTS, *I.CALCULATED_PARAMETERS) if n not in names]
    if missing or md.coSimulation is None:
        what = f"lacks {', '.join(missing[:4])}{', ...' if len(missing) > 4 else ''}" \
            if missing else "has no co-simulation interface"
        raise CLIError(f"{path} is not the Helicopter FMU (model {md.modelName!r} {what})")
    return p


def cmd_fmu_run(args) -> int:
    import numpy as np

    from ..output.atomic import CSVWriter, open_output
    from ..fmu import harness
    case = case_from_args(args)           # the arguments first: no FMU is opened for them
    fmu = check_fmu(args.fmu)
    if args.cross_check and not case.uses_default_parameters():
        raise CLIError("--cross-check needs the FMU's default parameters (an importer sets "
                       "none): --inflow dynamic --mu 0 --turn-rate 0 --azimuth-step 0.5 "
                       "--integrator rk4 --helicopter paper")
    with open_output(args.output) as f:        # an unwritable path fails before the run
        result = harness.run_fmu(fmu, case)
        run = harness.as_simulation_result(case, result)
        writer = CSVWriter(f, run.columns)
        writer.write_all(np.column_stack([run.time, run.outputs, run.controls]))
    say(args, f"wrote {args.output}: {writer.rows} rows, {len(run.columns)} columns")
    if args.cross_check:
        harness.write_cross_check(args.cross_check, fmu, case, result)
        print(f"wrote cross-check folder {args.cross_check}/")
    return 0


def cmd_validate_fmu(args) -> int:
    from ..fmu import harness
    fmu = check_fmu(args.fmu)
    cases = harness.validation_cases(args.helicopter)
    if args.cross_check and not cases[0].uses_default_parameters():   # before the run
        raise CLIError("--cross-check needs the FMU's default helicopter (an importer "
                       "sets no parameters): leave out --helicopter")
    report = harness.validate_against_native(
        fmu, cases, tolerance=args.tolerance, progress=Progress(args.quiet).stage)
    print(report.table())
    if args.cross_check:
        harness.write_cross_check(args.cross_check, fmu, report.cases[0],
                                  report.fmu_results[0])
        print(f"wrote cross-check folder {args.cross_check}/ ({report.cases[0].name})")
    return 0 if report.ok else 1


def value_errors_as_cli_errors(func):
    """A command whose bad values surface as ValueError (fmpy, the slave's checks): one
    line and exit status 2, like every other bad input."""
    def run(args) -> int:
        try:
            return func(args)
        except ValueError as exc:
            raise CLIError(str(exc)) from None
    return run


def add_fmu_helicopter_arg(p) -> None:
    """--helicopter NAME: a shipped helicopter, the FMU's `helicopter` parameter."""
    from ..data.config import helicopter_names
    from ..fmu import interface as I
    p.add_argument("--helicopter", choices=helicopter_names(), default=I.DEFAULT_HELICOPTER,
                   help=f"the shipped helicopter the FMU flies (its `helicopter` parameter; "
                        f"default {I.DEFAULT_HELICOPTER})")


def add_commands(sub) -> None:
    """fmu-run and validate-fmu."""
    from ..fmu import interface as I
    from ..fmu.harness import TOLERANCE
    from ..solvers.simulate import MAX_DURATION, MAX_OUTPUT_ROWS

    p = sub.add_parser("fmu-run", help="run the FMU (fmpy) for trim-held step inputs, to CSV")
    p.add_argument("fmu", help="the FMU, e.g. dist/Helicopter.fmu")
    add_inflow_arg(p)
    add_speed_args(p)
    p.add_argument("--turn-rate", type=finite, default=0.0, metavar="DEG_PER_S",
                   help="steady coordinated turn rate, deg/s (+ right)")
    p.add_argument("--azimuth-step", type=positive, default=0.5, metavar="DEG",
                   help="integration step as an azimuth increment, degrees")
    p.add_argument("--integrator", choices=C.INTEGRATORS, default="rk4",
                   help="explicit Euler or classical RK4")
    add_fmu_helicopter_arg(p)
    p.add_argument("--step", action="append", default=[], metavar="CONTROL=DEG@SECONDS",
                   help="step input added to the trim control, e.g. theta_0=1.0@0.5 "
                        "(repeatable)")
    p.add_argument("--duration", type=in_range(0.0, MAX_DURATION, "s"), default=5.0,
                   help=f"seconds (at most {MAX_DURATION:g})")
    p.add_argument("--comm-step", default=0.01, metavar="S",
                   type=in_range(I.MIN_COMMUNICATION_STEP, I.MAX_COMMUNICATION_STEP, "s",
                                 include_lo=True),
                   help=f"communication step size, seconds (default 0.01; "
                        f"{I.MIN_COMMUNICATION_STEP:g} to {I.MAX_COMMUNICATION_STEP:g}, "
                        f"not longer than the duration, at most {MAX_OUTPUT_ROWS} rows)")
    p.add_argument("--output", required=True, type=output_path,
                   help="CSV file (columns as heli-fmu simulate; - for standard output)")
    p.add_argument("--cross-check", metavar="DIR",
                   help="also write an FMI cross-check folder (default parameters only)")
    p.set_defaults(func=value_errors_as_cli_errors(cmd_fmu_run))

    p = sub.add_parser("validate-fmu", help="FMU against the native model (largest "
                                            "difference per output)")
    p.add_argument("fmu", help="the FMU, e.g. dist/Helicopter.fmu")
    p.add_argument("--tolerance", type=positive, default=TOLERANCE,
                   help=f"relative to the output's scale (default {TOLERANCE:g})")
    add_fmu_helicopter_arg(p)
    p.add_argument("--cross-check", metavar="DIR",
                   help="also write the FMI cross-check folder of the hover collective step")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(func=value_errors_as_cli_errors(cmd_validate_fmu))
