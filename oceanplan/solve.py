"""`python -m oceanplan.solve [DOMAIN] [PROBLEM]`: solve a PDDL or HDDL problem, print the validated plan.

An HDDL pair (a hierarchical problem) is planned through its own hierarchy: natively by aries, through
the STRIPS encoding by every other engine. Exit codes: 0 a valid plan, 1 no plan, 2 bad input, 3 an
internal error (e.g. a plan that fails validation, or a bug: never 1).
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import json
import os
import signal
import sys
import threading
import time
import traceback
from collections.abc import Iterator
from pathlib import Path

from oceanplan.config import load_config
from oceanplan.errors import InputError, NoPlanError, OceanPlanError, add_debug


def _positive(kind: type):
    def parse(text: str):
        value = kind(text)
        if not value > 0:
            raise argparse.ArgumentTypeError(f"expected a positive number, got {text}")
        return value

    return parse


def _parser() -> argparse.ArgumentParser:
    from oceanplan.task.htn_encoding import FIRST_DEPTH, LAST_DEPTH
    from oceanplan.task.pddl_io import MAX_INPUT_MB

    parser = argparse.ArgumentParser(prog="python -m oceanplan.solve", description=__doc__.splitlines()[0])
    parser.add_argument("domain", nargs="?", type=Path, help="PDDL or HDDL domain (default: the shipped AUV domain)")
    parser.add_argument("problem", nargs="?", type=Path, help="PDDL or HDDL problem (default: Mission 1, phase 5)")
    parser.add_argument("--init", help='s_init literals, e.g. "(detected warship) (not (approached warship))"')
    parser.add_argument("--goal", help='s_goal literals, e.g. "(reported warship)"')
    parser.add_argument(
        "--htn",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="plan through the AUV HTN methods, or flat (default: the config's [planner] htn for the shipped "
        "AUV domain, flat for any other PDDL domain: the methods are the AUV domain's). HDDL input is always "
        "planned through its own hierarchy",
    )
    parser.add_argument("--planner", help="engine name (overrides the config): pyperplan, fast-downward, aries, ...")
    parser.add_argument(
        "--stack-depth",
        type=_positive(int),
        metavar="N",
        help="stack slots of the HTN encoding of HDDL input (default: the bound of a non-recursive hierarchy; "
        f"for a recursive one {FIRST_DEPTH}, doubled after each failure up to {LAST_DEPTH})",
    )
    parser.add_argument(
        "--timeout",
        type=_positive(float),
        metavar="S",
        help="seconds for the whole command: reading, encoding and search together (a slower run ends as "
        "no plan, exit 1); the engines are given it too (pyperplan, whose integration ignores it, by an alarm)",
    )
    parser.add_argument(
        "--max-input-mb",
        type=_positive(float),
        default=MAX_INPUT_MB,
        metavar="MB",
        help=f"refuse a domain or problem file larger than this (default {MAX_INPUT_MB:g})",
    )
    parser.add_argument("--config", type=Path, help="TOML configuration file")
    parser.add_argument("--write-pddl", type=Path, metavar="DIR", help="also write the PDDL the engine solves")
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    add_debug(parser)
    return parser


def _load(args, domain: Path):
    """The base problem (and seconds spent parsing) from the files and --init/--goal."""
    from unified_planning.model.htn import HierarchicalProblem

    from oceanplan.task import pddl_io
    from oceanplan.task.problem import with_task
    from oceanplan.task.statetext import parse_task

    t0 = time.perf_counter()
    problem_path = args.problem or pddl_io.default_problem()
    base = pddl_io.read_problem(domain, problem_path, max_mb=args.max_input_mb)
    if isinstance(base, HierarchicalProblem):
        _check_hierarchical_args(args)
    elif args.init is not None or args.goal is not None:
        base = with_task(base, parse_task(args.init or "", args.goal or "", base))
    return base, problem_path, time.perf_counter() - t0


def _check_hierarchical_args(args) -> None:
    """Refuse the flags that only mean something for a flat problem, before any search."""
    if args.init is not None or args.goal is not None:
        raise InputError("a hierarchical problem has its own task network; --init/--goal are for PDDL", where="--goal")
    if args.htn is False:
        raise InputError("a hierarchical problem is planned through its own hierarchy; drop --no-htn", where="--htn")


def _write(problems, directory: Path) -> list[str]:
    """Write each (name, problem) as `name_domain.pddl` and `name_problem.pddl`; hierarchical ones are skipped."""
    from oceanplan.task.pddl_io import write_pddl

    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for name, problem in problems:
        if problem.kind.has_hierarchical():
            continue
        dom, prob = directory / f"{name}_domain.pddl", directory / f"{name}_problem.pddl"
        write_pddl(problem, dom, prob)
        written += [str(dom), str(prob)]
    return written


def _session_problems(session) -> list:
    prepared = session._prepared
    stem = "htn_encoded" if session.htn else "flat"
    problems = [(stem, prepared.source)]
    if prepared.problem is not prepared.source:
        problems.append((f"{stem}_strips", prepared.problem))
    return problems


def _require_auv_htn(base) -> None:
    """--htn on a PDDL domain means the AUV HTN, whose methods name the AUV domain's types and actions."""
    from oceanplan.task.htn import auv_htn

    try:
        auv_htn(base)
    except Exception as exc:  # UP raises its own errors (an undefined type, fluent or action) and KeyErrors
        raise InputError(
            f"the AUV HTN's methods need the AUV domain ({exc}); give another domain's hierarchy as an HDDL pair",
            where="--htn",
        ) from exc


def run(args: argparse.Namespace) -> dict:
    """Solve as the arguments say; returns the JSON-ready result."""
    from unified_planning.model.htn import HierarchicalProblem

    from oceanplan.task import engines, pddl_io
    from oceanplan.task.htn_solver import solve_htn
    from oceanplan.task.session import PlanningSession

    config = load_config(args.config)
    planner = args.planner or config.planner.engine
    engines.spec(planner, where="--planner" if args.planner else f"{args.config or 'config'} [planner]")
    domain = args.domain or (Path(config.planner.domain) if config.planner.domain else pddl_io.default_domain())
    shipped = domain.resolve() == pddl_io.default_domain().resolve()
    base, problem_path, parse_s = _load(args, domain)
    hierarchical = isinstance(base, HierarchicalProblem)
    depth = None
    if hierarchical:
        solution = solve_htn(base, planner, stack_depth=args.stack_depth, timeout=args.timeout, parse_s=parse_s)
        plan, htn, depth = solution.plan, True, solution.stack_depth
        encoded = [] if solution.encoded is None else [("htn_encoded", solution.encoded)]
        written = _write(encoded, args.write_pddl) if args.write_pddl else []
    else:
        if args.stack_depth is not None:
            raise InputError("--stack-depth is for a hierarchical (HDDL) problem", where="--stack-depth")
        htn = (config.planner.htn and shipped) if args.htn is None else args.htn
        if htn and not shipped:
            _require_auv_htn(base)
        with PlanningSession(base, planner, htn, parse_s=parse_s, timeout=args.timeout) as session:
            plan = session.solve()
            written = _write(_session_problems(session), args.write_pddl) if args.write_pddl else []
    return {
        "domain": str(domain),
        "problem": str(problem_path),
        "planner": plan.engine,
        "htn": htn,
        "hierarchical": hierarchical,
        "stack_depth": depth,
        "valid": plan.valid,
        "plan": [str(s) for s in plan.steps],
        "steps": [{"action": s.action, "args": list(s.args)} for s in plan.steps],
        "methods": list(plan.methods),
        "timings_ms": {k: round(v * 1000, 3) for k, v in dataclasses.asdict(plan.timings).items()},
        "written": written,
    }


def _print(result: dict) -> None:
    if result["hierarchical"]:
        depth = result["stack_depth"]
        mode = "HDDL hierarchy, " + ("natively" if depth is None else f"encoded with {depth} stack slots")
    else:
        mode = "HTN" if result["htn"] else "flat"
    print(f"domain   {result['domain']}\nproblem  {result['problem']}\nplanner  {result['planner']} ({mode})")
    print(f"plan     {len(result['plan'])} step(s), {'valid' if result['valid'] else 'INVALID'}")
    for i, step in enumerate(result["plan"], 1):
        print(f"  {i}. {step}")
    if result["methods"]:
        print("methods  " + ", ".join(result["methods"]))
    t = result["timings_ms"]
    print(
        f"timings  parse {t['parse_s']:.1f} ms · compile {t['compile_s']:.1f} ms · "
        f"search {t['search_s']:.1f} ms · validate {t['validate_s']:.1f} ms"
    )
    for path in result["written"]:
        print(f"wrote    {path}")


def _internal(exc: Exception) -> str:
    """One line for an unexpected error: what it was and where it was raised."""
    frame = traceback.extract_tb(exc.__traceback__)[-1] if exc.__traceback__ else None
    where = f" (at {Path(frame.filename).name}:{frame.lineno})" if frame else ""
    return f"{type(exc).__name__}: {exc}{where}".replace("\n", " ")


@contextlib.contextmanager
def _bounded(seconds: float | None) -> Iterator[None]:
    """End the enclosed work with NoPlanError after `seconds` of wall clock, wherever it is (reading a
    30,000-object problem, encoding, search): a watchdog thread signals the main thread, whose handler
    raises. SIGUSR1, so that the engines' own alarm (SIGALRM) stays theirs."""
    if seconds is None or threading.current_thread() is not threading.main_thread():
        yield
        return

    def expire(signum: int, frame: object) -> None:
        raise NoPlanError(
            f"no plan within --timeout {seconds:g} s (reading, encoding and search together)", proven=False
        )

    previous = signal.signal(signal.SIGUSR1, expire)
    watchdog = threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGUSR1))
    watchdog.daemon = True
    watchdog.start()
    try:
        yield
    finally:
        watchdog.cancel()
        signal.signal(signal.SIGUSR1, previous)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        with _bounded(args.timeout):
            result = run(args)
    except OceanPlanError as exc:
        kind = "no plan" if isinstance(exc, NoPlanError) else "error"
        print(f"{kind}: {exc}", file=sys.stderr)
        if args.json:
            extra = {"proven_unsolvable": exc.proven} if isinstance(exc, NoPlanError) else {}
            print(json.dumps({"error": str(exc), "exit_code": exc.exit_code, **extra}))
        return exc.exit_code
    except Exception as exc:  # a bug, not an answer: exit 3, never 1 (no plan) nor Python's traceback
        if args.debug:
            traceback.print_exc()
        message = _internal(exc)
        print(f"internal error: {message}", file=sys.stderr)
        if args.json:
            print(json.dumps({"error": message, "exit_code": 3, "internal": True}))
        return 3
    print(json.dumps(result, indent=2)) if args.json else _print(result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
