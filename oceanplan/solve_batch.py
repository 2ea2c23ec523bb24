"""`python -m oceanplan.solve DOMAIN PROBLEM PROBLEM ...` (or `DOMAIN FOLDER/`): many problems, one start-up.

Importing unified-planning costs far more than solving a small problem, so a batch pays it once: in
this process (`--jobs 1`), or in the fork server whose forks are the workers of a process pool
(`--jobs N`; where there is no fork server, once per spawned worker), each problem then solved as the
single-problem CLI would (`solve_run.attempt`, `--timeout` for each). The table has one row per
problem, in the order given: status, exit code, engine, steps, cost, seconds and the error line, if any;
printed, as JSON under `--json`, and written as CSV or JSON by `--table`. The exit code is the highest
of the rows' (0 only when every problem has a valid plan).
"""

from __future__ import annotations

import argparse
import csv
import importlib
import io
import json
import multiprocessing
import re
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from oceanplan.errors import InputError
from oceanplan.files import write_text
from oceanplan.solve_run import Outcome, attempt

COLUMNS = ("problem", "status", "exit_code", "engine", "steps", "cost", "seconds", "error")
STATUS = {0: "solved", 1: "no plan", 2: "bad input", 3: "internal error"}
PROBLEM_SUFFIXES = (".pddl", ".hddl")


def problems_of(domain: Path | None, given: list[Path]) -> list[Path]:
    """The problem files of `given`, a folder standing for its .pddl/.hddl files, the domain and any file
    named like a domain (`domain.pddl`, `p01-domain.pddl`) left out, in natural order (p2 before p10)."""
    found: list[Path] = []
    for path in given:
        if not path.is_dir():
            found.append(path)
            continue
        inside = [
            p
            for p in path.iterdir()
            if p.suffix.lower() in PROBLEM_SUFFIXES
            and "domain" not in p.name.lower()
            and (domain is None or p.resolve() != domain.resolve())
        ]
        if not inside:
            raise InputError("no problem files (.pddl, .hddl) in this folder", where=str(path))
        found += sorted(inside, key=_natural)
    return found


def _natural(path: Path) -> tuple:
    return tuple(int(part) if part.isdigit() else part for part in re.split(r"(\d+)", path.name))


def _check(args: argparse.Namespace) -> None:
    """Refuse the flags that mean one problem."""
    for flag, value in (("--init", args.init), ("--goal", args.goal), ("--write-pddl", args.write_pddl)):
        if value is not None:
            raise InputError(f"{flag} is for one problem, not a batch", where=flag)
    if args.table is not None and args.table.suffix.lower() not in (".csv", ".json"):
        raise InputError("expected a .csv or .json file for the table", where="--table")
    if args.plan_file is not None and args.plan_file.exists() and not args.plan_file.is_dir():
        raise InputError("for a batch, --plan-file names a folder (one PROBLEM.plan each)", where="--plan-file")


def _default_problem() -> Path:
    from oceanplan.task.pddl_io import default_problem

    return default_problem()


def _one(args: argparse.Namespace, problem: Path) -> Outcome:
    """One problem of the batch, as the single-problem CLI solves it."""
    plan_file = None if args.plan_file is None else args.plan_file / f"{problem.stem}.plan"
    return attempt(argparse.Namespace(**{**vars(args), "problem": problem, "plan_file": plan_file}))


def _context() -> multiprocessing.context.BaseContext:
    """Workers forked from a fork server that has imported unified-planning once (a single-threaded process,
    unlike this one may be), where the platform has one; spawned, each importing it, where not."""
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("spawn")
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload([_WARM_MODULE])
    return context


_WARM_MODULE = "oceanplan.task.session"


def _warm() -> None:
    """The start-up, paid before the first problem: unified-planning and the engines' registry (a no-op in
    a worker forked from a fork server that has imported them)."""
    importlib.import_module(_WARM_MODULE)


def row(problem: Path, outcome: Outcome) -> dict:
    result = outcome.result or {}
    error = (outcome.error or {}).get("error", "")
    return {
        "problem": str(problem),
        "status": STATUS.get(outcome.code, "internal error"),
        "exit_code": outcome.code,
        "engine": result.get("planner", ""),
        "steps": len(result["plan"]) if result else "",
        "cost": result.get("cost", ""),
        "seconds": round(outcome.seconds, 3),
        "error": error,
    }


def solve_all(args: argparse.Namespace, problems: list[Path]) -> list[dict]:
    """The table's rows, in the order of `problems`."""
    if args.jobs == 1 or len(problems) == 1:
        return [row(p, _one(args, p)) for p in problems]
    context = _context()
    with ProcessPoolExecutor(min(args.jobs, len(problems)), mp_context=context, initializer=_warm) as pool:
        outcomes = list(pool.map(_one, [args] * len(problems), problems))
    return [row(p, o) for p, o in zip(problems, outcomes, strict=True)]


def as_csv(rows: list[dict]) -> str:
    out = io.StringIO()
    writer = csv.DictWriter(out, COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return out.getvalue()


def _print_table(rows: list[dict], seconds: float, jobs: int, startup: float | None) -> None:
    width = max(len(Path(r["problem"]).name) for r in rows)
    print(f"{'problem':<{width}}  {'status':<14}  {'engine':<18}  {'steps':>5}  {'cost':>8}  {'seconds':>8}")
    for r in rows:
        name = Path(r["problem"]).name
        print(
            f"{name:<{width}}  {r['status']:<14}  {r['engine']:<18}  {r['steps']!s:>5}  {r['cost']!s:>8}  "
            f"{r['seconds']:>8.3f}"
        )
        if r["error"]:
            print(f"{'':<{width}}  {r['error']}")
    solved = sum(r["exit_code"] == 0 for r in rows)
    where = f"in this process (start-up {startup:.2f} s)" if startup is not None else f"over {jobs} worker processes"
    print(f"solved {solved} of {len(rows)} in {seconds:.2f} s, {where}")


def run_batch(args: argparse.Namespace, given: list[Path]) -> int:
    """Solve every problem of `given` and report the table; the exit code is the highest of the rows'."""
    t0 = time.perf_counter()
    try:
        _check(args)
        problems = problems_of(args.domain, given or [_default_problem()])
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        if args.json:
            print(json.dumps({"error": str(exc), "exit_code": exc.exit_code}))
        return exc.exit_code
    if args.plan_file is not None:
        args.plan_file.mkdir(parents=True, exist_ok=True)
    jobs = min(args.jobs, len(problems))
    startup = None
    if jobs == 1:  # the start-up, paid once here, apart from the first problem's seconds
        _warm()
        startup = round(time.perf_counter() - t0, 3)
    rows = solve_all(args, problems)
    seconds = time.perf_counter() - t0
    solved = sum(r["exit_code"] == 0 for r in rows)
    table = {"problems": rows, "solved": solved, "seconds": round(seconds, 3), "startup_s": startup, "jobs": jobs}
    if args.table is not None:
        text = as_csv(rows) if args.table.suffix.lower() == ".csv" else json.dumps(table, indent=2) + "\n"
        write_text(args.table, text)
    if args.json:
        print(json.dumps(table, indent=2))
    else:
        _print_table(rows, seconds, jobs, startup)
        if args.table is not None:
            print(f"wrote    {args.table}")
    return max(r["exit_code"] for r in rows)
