"""Mutation testing of the physics modules with cosmic-ray (not part of the default test run).

    python tools/mutation.py                       # fast physics subset, every mutant
    python tools/mutation.py --tests full          # the default test run (slow: see below)
    python tools/mutation.py --sample 4            # a seeded random quarter of them
    python tools/mutation.py --only rotor/tail_rotor.py --report-dir mutation-report

What it does: copies the checkout (git ls-files) into a temporary directory, so the working
tree is never touched; writes a cosmic-ray config for the physics modules (MODULES) and the
physics mutation operators (OPERATORS: sign flips of + - * / and unary minus, and changed
numbers); runs ``cosmic-ray init``, ``cr-filter-operators`` and ``cosmic-ray exec`` there; and
writes <report-dir>/report.txt (cr-report, every surviving mutant with its diff),
<report-dir>/summary.json (counts per module, kill percentage) and <report-dir>/session.sqlite.

Test sets (the mutant is killed when the command fails):

* ``fast`` (default): tests/unit without the two tests that need compiled kernels to be
  quick, run as plain Python (HELI_FMU_NO_JIT=1), a few seconds a mutant. Every test in it
  is part of the default run, so a mutant it kills the default run kills too: the fast
  score is a lower bound of the default run's.
* ``full``: the default test run (``python -m pytest -x -q``); every core kernel
  recompiles for each mutant (heli_fmu.physics.jit stamps the cache with the hash of all
  the core's sources), about 4-5 minutes a mutant.
* ``survivors``: for a session already run (``--resume DIR``), run its survivors only
  again, against the test set given by ``--survivor-tests`` (``fast`` as above, or
  ``physics``: the default run's unit, regression and integration tests, compiled, about
  a minute a mutant).

Needs the test extra (``pip install -e ".[test]"``: cosmic-ray, sympy).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

#: the physics modules: rotor, inflow, rigid body, the assembled kernel, the airframe parts
MODULES = [
    "heli_fmu/physics/rotor/blade_element.py",
    "heli_fmu/physics/rotor/flapping.py",
    "heli_fmu/physics/rotor/tail_rotor.py",
    "heli_fmu/physics/rotor/mbc.py",
    "heli_fmu/physics/inflow/drees.py",
    "heli_fmu/physics/inflow/momentum.py",
    "heli_fmu/physics/inflow/pitt_peters.py",
    "heli_fmu/physics/rigid_body.py",
    "heli_fmu/physics/dynamics.py",
    "heli_fmu/physics/airframe.py",
]

#: physics mutations: a sign or an operation changed, or a number changed
OPERATORS = [
    "core/ReplaceBinaryOperator_Add_Sub",
    "core/ReplaceBinaryOperator_Sub_Add",
    "core/ReplaceBinaryOperator_Mul_Div",
    "core/ReplaceBinaryOperator_Div_Mul",
    "core/ReplaceUnaryOperator_USub_UAdd",
    "core/NumberReplacer",
]

FAST_TESTS = ["tests/unit",
              "--deselect", "tests/unit/test_flapping.py::test_in_vacuo_flap_period_in_time",
              "--ignore", "tests/unit/test_jit_equals_python.py"]
#: the default run's physics tests (compiled), for the survivors of the fast set
PHYSICS_TESTS = ["tests/unit", "tests/regression", "tests/integration",
                 "--ignore", "tests/integration/test_reproduce_smoke.py",
                 "--ignore", "tests/integration/test_bench_smoke.py"]


def copy_checkout(dest: Path) -> None:
    files = subprocess.run(["git", "ls-files", "-z"], cwd=REPO, capture_output=True,
                           check=True).stdout.decode().split("\0")
    for name in filter(None, files):
        src = REPO / name
        if src.is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / name)


def runner_script(work: Path, tests: str) -> Path:
    """The test command cosmic-ray runs for each mutant (exit 0 = mutant survived)."""
    if tests == "fast":
        env = "export HELI_FMU_NO_JIT=1"
        args = FAST_TESTS
    else:
        env = ""        # a mutated core source changes the cache stamp: all recompile
        args = [] if tests == "full" else PHYSICS_TESTS
    script = work / "run_tests.sh"
    script.write_text("#!/bin/sh\n"
                      f"cd {work}\n"
                      f"export PYTHONPATH={work}\n"
                      f"{env}\n"
                      f"exec {sys.executable} -m pytest -x -q -p no:cacheprovider "
                      + " ".join(args) + "\n")
    script.chmod(0o755)
    return script


def write_config(work: Path, script: Path, modules, timeout: float) -> Path:
    cfg = work / "cosmic-ray.toml"
    mods = ", ".join(f'"{m}"' for m in modules)
    cfg.write_text(f"""[cosmic-ray]
module-path = [{mods}]
timeout = {timeout}
excluded-modules = []
test-command = "{script}"

[cosmic-ray.distributor]
name = "local"

[cosmic-ray.filters.operators-filter]
exclude-operators = ["^(?!({'|'.join(OPERATORS)})$).*"]
""")
    return cfg


def sample(session: Path, every: int, seed: int = 15) -> int:
    """Keep a seeded random 1/every of the pending mutants, mark the rest skipped; returns
    how many are kept."""
    import random

    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import WorkerOutcome, WorkResult
    with use_db(str(session), WorkDB.Mode.open) as db:
        jobs = sorted(item.job_id for item in db.pending_work_items)
        rng = random.Random(seed)
        keep = set(rng.sample(jobs, max(1, len(jobs) // every))) if every > 1 else set(jobs)
        drop = [j for j in jobs if j not in keep]
        if drop:
            db.set_multiple_results(drop, WorkResult(worker_outcome=WorkerOutcome.SKIPPED,
                                                     output="not in the sample"))
    return len(keep)


def summarise(session: Path) -> dict:
    """Counts per module from the session database (outcome of each work item)."""
    dump = subprocess.run([shutil.which("cosmic-ray") or "cosmic-ray", "dump", str(session)],
                          capture_output=True, text=True, check=True).stdout
    per = {}
    survivors = []
    for line in dump.splitlines():
        item, result = json.loads(line)
        if result is None:
            continue
        mut = item["mutations"][0]
        mod = mut["module_path"]
        d = per.setdefault(mod, {"mutants": 0, "killed": 0, "survived": 0, "timeout": 0,
                                 "skipped": 0})
        if result.get("worker_outcome") == "skipped":
            d["skipped"] += 1
            continue
        d["mutants"] += 1
        outcome = result.get("test_outcome")
        if result.get("worker_outcome") == "timeout":
            d["timeout"] += 1
            d["killed"] += 1
        elif outcome == "killed":
            d["killed"] += 1
        else:
            d["survived"] += 1
            survivors.append({"job": item["job_id"], "module": mod,
                              "operator": mut["operator_name"],
                              "occurrence": mut["occurrence"],
                              "line": mut["start_pos"][0], "diff": result.get("diff", "")})
    total = sum(d["mutants"] for d in per.values())
    killed = sum(d["killed"] for d in per.values())
    return {"per_module": per, "mutants": total, "killed": killed,
            "kill_percent": 100.0 * killed / total if total else None,
            "survivors": survivors}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tests", choices=("fast", "full", "survivors"), default="fast")
    ap.add_argument("--only", nargs="*", help="modules under heli_fmu/ (default: MODULES)")
    ap.add_argument("--report-dir", default="mutation-report")
    ap.add_argument("--timeout", type=float, default=None,
                    help="seconds per mutant (default 120 fast, 900 otherwise)")
    ap.add_argument("--resume", help="a previous report dir (for --tests survivors)")
    ap.add_argument("--survivor-tests", choices=("fast", "physics"), default="fast")
    ap.add_argument("--sample", type=int, default=1, metavar="N",
                    help="run a seeded random 1/N of the mutants (default: all)")
    args = ap.parse_args(argv)
    modules = [f"heli_fmu/{m}" for m in args.only] if args.only else MODULES
    timeout = args.timeout or (120.0 if args.tests == "fast" else 900.0)
    report = Path(args.report_dir).resolve()
    report.mkdir(parents=True, exist_ok=True)
    cr = shutil.which("cosmic-ray") or str(Path(sys.executable).with_name("cosmic-ray"))
    filt = shutil.which("cr-filter-operators") or str(
        Path(sys.executable).with_name("cr-filter-operators"))
    crr = shutil.which("cr-report") or str(Path(sys.executable).with_name("cr-report"))
    with tempfile.TemporaryDirectory(prefix="heli_fmu_mutation_") as tmp:
        work = Path(tmp)
        copy_checkout(work)
        script = runner_script(work, args.survivor_tests if args.tests == "survivors" and
                               args.survivor_tests == "fast" else args.tests)
        cfg = write_config(work, script, modules, timeout)
        session = report / "session.sqlite"
        if args.tests == "survivors":
            if not args.resume:
                ap.error("--tests survivors needs --resume DIR")
            rerun = Path(args.resume) / "survivors_rerun.json"
            if rerun.exists():          # a rerun of a rerun: its survivors
                survivors = [r for r in json.loads(rerun.read_text()) if not r["killed"]]
            else:
                survivors = summarise(Path(args.resume) / "session.sqlite")["survivors"]
            rows = []
            for s in survivors:
                apply_cmd = [cr, "apply", s["module"], s["operator"], str(s["occurrence"])]
                subprocess.run(apply_cmd, cwd=work, check=True, capture_output=True)
                p = subprocess.run([str(script)], cwd=work, capture_output=True, text=True,
                                   timeout=timeout)
                copy_checkout(work)         # restore the mutated file
                rows.append({**s, "killed": p.returncode != 0})
                print(f"{s['module']}:{s['line']} {s['operator']} "
                      f"{'killed' if p.returncode else 'SURVIVED'}", flush=True)
            (report / "survivors_rerun.json").write_text(json.dumps(rows, indent=1) + "\n")
            return 0
        if session.exists():
            session.unlink()
        subprocess.run([cr, "init", str(cfg), str(session)], cwd=work, check=True)
        subprocess.run([filt, str(session), str(cfg)], cwd=work, check=True)
        print(f"{sample(session, args.sample)} mutants to run", flush=True)
        subprocess.run([cr, "baseline", str(cfg)], cwd=work, check=True)
        subprocess.run([cr, "exec", str(cfg), str(session)], cwd=work, check=True)
        text = subprocess.run([crr, "--show-diff", str(session)], cwd=work,
                              capture_output=True, text=True).stdout
        (report / "report.txt").write_text(text)
    summary = summarise(session)
    summary["tests"] = args.tests
    summary["operators"] = OPERATORS
    (report / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    print(f"{summary['killed']} of {summary['mutants']} mutants killed "
          f"({summary['kill_percent']:.1f} %); report in {report}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
