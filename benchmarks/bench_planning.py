"""Task-planning figures: in-process re-solve vs raw pyperplan, and flat vs hierarchical surveys.

    python benchmarks/bench_planning.py [--repeats 200] [--cap 60] [--sizes 3,20,100,1000]

1. Re-solve after a state change at mission scale (3 targets, 4 areas, 1 AUV): the session's
   median (search, and search + validation), against the same weighted-A*/h_add search run through
   raw pyperplan (its own PDDL parser, grounding and search) on the same compiled problem, same run.
2. Reporting N detected targets: flat Fast Downward, flat pyperplan (in a subprocess, capped), and
   the hierarchy (one sub-problem per target with pyperplan, composed plan validated).
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import statistics
import tempfile
import time
from pathlib import Path

from pyperplan.heuristics.relaxation import hAddHeuristic
from pyperplan.pddl.parser import Parser
from pyperplan.planner import _ground
from pyperplan.search import weighted_astar_search
from unified_planning.model import Object

from oceanplan.task import engines
from oceanplan.task.decompose import survey_targets
from oceanplan.task.pddl_io import default_domain, default_problem, read_problem, write_pddl
from oceanplan.task.session import PlanningSession
from oceanplan.task.statetext import parse_task
from oceanplan.types import Literal, PlanningTask

GOAL = "(reported warship)"
STATES = ("(detected warship)", "(detected warship) (approached warship)")


def median_ms(samples: list[float]) -> float:
    return statistics.median(samples) * 1000


def resolve(repeats: int) -> dict[str, float]:
    """Session re-solves and raw pyperplan on the same states, interleaved so both see the same machine."""
    base = read_problem(default_domain(), default_problem())
    tasks = [parse_task(s, GOAL, base) for s in STATES]
    total, search, raw = [], [], []
    with PlanningSession(base, "pyperplan") as session, tempfile.TemporaryDirectory() as tmp:
        raw_problems = []
        for i, task in enumerate(tasks):
            session.solve(task)  # bring the compiled problem to this state, then dump it for pyperplan
            dom, prob = Path(tmp) / f"d{i}.pddl", Path(tmp) / f"p{i}.pddl"
            write_pddl(session._prepared.problem, dom, prob)
            parser = Parser(str(dom), str(prob))
            raw_problems.append(parser.parse_problem(parser.parse_domain()))
        for i in range(repeats):
            t = time.perf_counter()
            plan = session.solve(tasks[i % 2])
            total.append(time.perf_counter() - t)
            search.append(plan.timings.search_s)
            t = time.perf_counter()
            grounded = _ground(raw_problems[i % 2])
            solution = weighted_astar_search(grounded, hAddHeuristic(grounded))
            raw.append(time.perf_counter() - t)
            assert len(solution) == len(plan.steps)
    return {"session_total_ms": median_ms(total), "session_search_ms": median_ms(search), "raw_ms": median_ms(raw)}


def survey_problem(n: int):
    base = read_problem(default_domain(), default_problem())
    target = base.user_type("target")
    for i in range(n):
        base.add_object(Object(f"t{i}", target))
    names = [f"t{i}" for i in range(n)]
    detected = tuple(Literal("detected", (t,)) for t in names)
    task = PlanningTask(detected, tuple(Literal("reported", (t,)) for t in names))
    return base, task


def _flat(n: int, planner: str, out) -> None:
    base, task = survey_problem(n)
    t = time.perf_counter()
    with PlanningSession(base, planner) as session:
        plan = session.solve(task)
    out.put((time.perf_counter() - t, len(plan.steps)))


def flat_capped(n: int, planner: str, cap: float) -> str:
    out = mp.get_context("fork").Queue()
    proc = mp.get_context("fork").Process(target=_flat, args=(n, planner, out))
    proc.start()
    proc.join(cap)
    if proc.is_alive():
        proc.kill()
        return f">{cap:.0f} s (capped)"
    seconds, _ = out.get()
    return f"{seconds:.3f} s"


def hierarchical(n: int) -> str:
    base, task = survey_problem(n)
    t = time.perf_counter()
    plan = survey_targets(base, task)
    assert len(plan.steps) == 3 * n and plan.valid
    return f"{time.perf_counter() - t:.3f} s"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=200)
    parser.add_argument("--cap", type=float, default=60.0, help="seconds allowed to one flat solve")
    parser.add_argument("--sizes", default="3,20,100,1000")
    args = parser.parse_args()

    r = resolve(args.repeats)
    print(f"Re-solve after a state change (mission scale, median of {args.repeats})")
    print(f"  session, search only              {r['session_search_ms']:7.2f} ms")
    print(f"  session, search + validation      {r['session_total_ms']:7.2f} ms   (target <= 10 ms)")
    print(f"  raw pyperplan, ground + search    {r['raw_ms']:7.2f} ms")
    print(f"  ratio search / raw                {r['session_search_ms'] / r['raw_ms']:7.2f}x     (target <= 1.2x)")
    print(f"  ratio search+validation / raw     {r['session_total_ms'] / r['raw_ms']:7.2f}x")
    print()
    fd = engines.ENGINES["fast-downward"].available()
    print("Report all of N detected targets")
    print(f"  {'N':>5}  {'flat fast-downward':>20}  {'flat pyperplan':>20}  {'hierarchical pyperplan':>24}")
    for n in (int(s) for s in args.sizes.split(",")):
        fd_time = flat_capped(n, "fast-downward", args.cap) if fd else "not installed"
        pyp = flat_capped(n, "pyperplan", args.cap) if n <= 100 else "skipped (grows ~N^3)"
        print(f"  {n:>5}  {fd_time:>20}  {pyp:>20}  {hierarchical(n):>24}", flush=True)


if __name__ == "__main__":
    main()
