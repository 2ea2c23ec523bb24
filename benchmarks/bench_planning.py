"""Task-planning figures: in-process re-solve vs raw pyperplan, and flat vs hierarchical surveys.

    python benchmarks/bench_planning.py [--repeats 200] [--cap 60] [--sizes 3,20,100,1000]

1. Re-solve after a state change at mission scale (3 targets, 4 areas, 1 AUV), flat and through the
   HTN (its STRIPS encoding) in the same run: the session's median (search, and search + validation),
   against the same weighted-A*/h_add search run through raw pyperplan (its own PDDL parser,
   grounding and search) on the same compiled problem.
2. A mission phase: new place objects and a new goal `(explored place) (detected warship)`, solved
   and validated over the session's pool of areas (a new state of one prepared problem), against the
   phase's own problem prepared afresh (places, HTN encoding, compilation) in the same run.
3. Reporting N detected targets: flat Fast Downward, flat pyperplan (in a subprocess, capped), and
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
from oceanplan.task.places import with_places
from oceanplan.task.session import PlanningSession
from oceanplan.task.statetext import parse_task
from oceanplan.types import Literal, PlanningTask

GOAL = "(reported warship)"
STATES = ("(detected warship)", "(detected warship) (approached warship)")


def median_ms(samples: list[float]) -> float:
    return statistics.median(samples) * 1000


def resolve(repeats: int, htn: bool) -> dict[str, float]:
    """Session re-solves and raw pyperplan on the same states, interleaved so both see the same machine."""
    base = read_problem(default_domain(), default_problem())
    tasks = [parse_task(s, GOAL, base) for s in STATES]
    total, search, raw = [], [], []
    with PlanningSession(base, "pyperplan", htn=htn) as session, tempfile.TemporaryDirectory() as tmp:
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
            assert len(solution) >= len(plan.steps)  # the HTN encoding's plan also holds its method actions
    return {"session_total_ms": median_ms(total), "session_search_ms": median_ms(search), "raw_ms": median_ms(raw)}


def phase(repeats: int, htn: bool, pool: bool) -> float:
    """Median ms of a mission phase's planning with fresh places and goal: over the session's pool of
    areas (what missions do), or with the phase's problem prepared afresh (the baseline)."""
    base = read_problem(default_domain(), default_problem())
    samples = []
    with PlanningSession(base, "pyperplan", htn=htn) as session:
        for i in range(repeats):
            names = [f"region_{i}_{k}" for k in range(8)]  # a phase offers about 8 places, named afresh
            t = time.perf_counter()
            problem = with_places(base, names)
            task = parse_task("", f"(explored {names[0]}) (detected warship)", problem)
            plan = session.solve(task, places=tuple(names)) if pool else session.solve(task, base=problem)
            samples.append(time.perf_counter() - t)
            assert [s.action for s in plan.steps] == ["navigate", "sense"]
    return median_ms(samples)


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

    print(f"Re-solve after a state change (mission scale, median of {args.repeats})")
    print(f"  {'':34}{'flat':>10}{'HTN':>10}")
    rows = {htn: resolve(args.repeats, htn) for htn in (False, True)}
    for label, key in (
        ("session, search only", "session_search_ms"),
        ("session, search + validation", "session_total_ms"),
        ("raw pyperplan, ground + search", "raw_ms"),
    ):
        print(f"  {label:34}{rows[False][key]:7.2f} ms{rows[True][key]:7.2f} ms")
    for label, key in (
        ("ratio search / raw", "session_search_ms"),
        ("ratio search+validation / raw", "session_total_ms"),
    ):
        print(
            f"  {label:34}{rows[False][key] / rows[False]['raw_ms']:8.2f}x "
            f"{rows[True][key] / rows[True]['raw_ms']:8.2f}x"
        )
    print("  targets: search + validation <= 10 ms; search / raw <= 1.2x")
    print()
    phases = max(40, args.repeats // 5)
    print(f"A mission phase: new places and goal, solved + validated (median of {phases})")
    print(f"  {'':34}{'flat':>10}{'HTN':>10}")
    for label, pool in (("over the pool of areas", True), ("prepared afresh (baseline)", False)):
        print(f"  {label:34}{phase(phases, False, pool):7.2f} ms{phase(phases, True, pool):7.2f} ms")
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
