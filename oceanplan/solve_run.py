"""One problem solved as `python -m oceanplan.solve` is told: read, plan, validate; the JSON-ready result,
or the error it ends with (`attempt`), for the single-problem CLI and the batch (`solve_batch`) alike."""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import os
import signal
import threading
import time
import traceback
from collections.abc import Iterator
from pathlib import Path

from oceanplan.config import load_config
from oceanplan.errors import InputError, NoPlanError, OceanPlanError
from oceanplan.solve_output import write_plan_file


@dataclasses.dataclass(frozen=True)
class Outcome:
    """How one problem ended: exit `code`, the `result` of a valid plan (code 0) or the JSON `error`
    object and the one `line` for stderr, and the seconds it took."""

    code: int
    result: dict | None = None
    error: dict | None = None
    line: str = ""
    seconds: float = 0.0


def attempt(args: argparse.Namespace) -> Outcome:
    """`run(args)` within --timeout, every error caught: an OceanPlanError ends with its own exit code,
    anything else is an internal error (exit 3, never 1; its traceback on stderr under --debug)."""
    t0 = time.perf_counter()
    try:
        with bounded(args.timeout):
            result = run(args)
    except OceanPlanError as exc:
        kind = "no plan" if isinstance(exc, NoPlanError) else "error"
        extra = {"proven_unsolvable": exc.proven} if isinstance(exc, NoPlanError) else {}
        error = {"error": str(exc), "exit_code": exc.exit_code, **extra}
        return Outcome(exc.exit_code, None, error, f"{kind}: {exc}", time.perf_counter() - t0)
    except Exception as exc:  # a bug, not an answer
        if args.debug:
            traceback.print_exc()
        message = internal(exc)
        error = {"error": message, "exit_code": 3, "internal": True}
        return Outcome(3, None, error, f"internal error: {message}", time.perf_counter() - t0)
    return Outcome(0, result, seconds=time.perf_counter() - t0)


def _load(args, domain: Path):
    """The base problem, the files as read (`pddl_io.Read`), and seconds spent parsing, from the files
    and --init/--goal."""
    from unified_planning.model.htn import HierarchicalProblem

    from oceanplan.task import pddl_io
    from oceanplan.task.problem import with_task
    from oceanplan.task.statetext import parse_task

    t0 = time.perf_counter()
    problem_path = args.problem or pddl_io.default_problem()
    read = pddl_io.read(domain, problem_path, max_mb=args.max_input_mb)
    base = read.problem
    if isinstance(base, HierarchicalProblem):
        _check_hierarchical_args(args)
    elif args.init is not None or args.goal is not None:
        base = with_task(base, parse_task(args.init or "", args.goal or "", base))
    return base, read, problem_path, time.perf_counter() - t0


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
    from oceanplan.task.compilation import choose
    from oceanplan.task.costs import cost_metric
    from oceanplan.task.htn_solver import solve_htn
    from oceanplan.task.session import PlanningSession
    from oceanplan.types import PlanStep

    config = load_config(args.config)
    planner = args.planner or config.planner.engine
    if planner != engines.AUTO:
        engines.spec(planner, where="--planner" if args.planner else f"{args.config or 'config'} [planner]")
    domain = args.domain or (Path(config.planner.domain) if config.planner.domain else pddl_io.default_domain())
    shipped = domain.resolve() == pddl_io.default_domain().resolve()
    base, read, problem_path, parse_s = _load(args, domain)
    chosen = None
    if planner == engines.AUTO:
        planner, chosen = choose(base)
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
    steps = [PlanStep(read.action_name(s.action), s.args) for s in plan.steps]
    metric = not hierarchical and cost_metric(base) is not None
    result = {
        "domain": str(domain),
        "problem": str(problem_path),
        "planner": plan.engine,
        "chosen": chosen,
        "htn": htn,
        "hierarchical": hierarchical,
        "stack_depth": depth,
        "valid": plan.valid,
        "plan": [str(s) for s in steps],
        "steps": [{"action": s.action, "args": list(s.args)} for s in steps],
        "methods": list(plan.methods),
        "cost": plan.cost if metric else len(steps),
        "cost_metric": metric,
        "rewritten": list(read.rewritten),
        "compiled": list(plan.compiled),
        "notes": list(plan.notes),
        "timings_ms": {k: round(v * 1000, 3) for k, v in dataclasses.asdict(plan.timings).items()},
        "written": written,
    }
    if args.plan_file:
        written.append(str(write_plan_file(result, args.plan_file)))
    return result


def internal(exc: Exception) -> str:
    """One line for an unexpected error: what it was and where it was raised."""
    frame = traceback.extract_tb(exc.__traceback__)[-1] if exc.__traceback__ else None
    where = f" (at {Path(frame.filename).name}:{frame.lineno})" if frame else ""
    return f"{type(exc).__name__}: {exc}{where}".replace("\n", " ")


@contextlib.contextmanager
def bounded(seconds: float | None) -> Iterator[None]:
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
