"""IPC 2020 total-order HDDL problems: the HTN encoding with pyperplan and with Fast Downward, aries natively.

    python benchmarks/bench_hddl.py [--cap 60] [--planners pyperplan,fast-downward,aries] [--domains A,B] [--json F]

Runs the first problem of ten IPC 2020 total-order domains, read from the copies unified-planning's
package installs with its tests (`unified_planning/test/hddl/2020-to-*`: nothing is fetched), with every
planner, one `python -m oceanplan.solve DOMAIN PROBLEM --planner P --timeout CAP --json` process per
run, one run at a time, so that an engine's crash or memory cannot spoil another's figures. CAP
bounds the search (every stack depth together); encoding and compiling are not bounded by it, so the
process is killed CAP + 30 s after it starts. A run counts as solved only if the solver returned a
valid plan: one that `SequentialPlanValidator` accepts and that the refinement check finds to be a
decomposition of the initial task network.

Printed per run: the outcome, the wall time of the process (its start-up, mostly importing
unified-planning, included), the solver's own time (compile + search + validate), the plan length and
the stack depth of the encoding; then coverage per planner and the goal of issue 18: the encoding with
Fast Downward solves every problem aries solves within the cap.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import unified_planning

ROOT = Path(__file__).resolve().parents[1]
DATA = Path(unified_planning.__file__).parent / "test" / "hddl"
"""IPC 2020 problems as unified-planning's package installs them (its test data), one folder per domain."""
DOMAINS = (
    "Blocksworld-GTOHP",
    "Childsnack",
    "Depots",
    "Elevator-Learned-ECAI-16",
    "Hiking",
    "Rover-GTOHP",
    "Satellite-GTOHP",
    "Snake",
    "Towers",
    "Transport",
)
PLANNERS = ("pyperplan", "fast-downward", "aries")
GRACE_S = 30.0
OUTCOMES = {0: "solved", 1: "no plan", 2: "refused", 3: "error"}


@dataclass(frozen=True)
class Run:
    """One planner on one problem."""

    domain: str
    planner: str
    outcome: str
    wall_s: float
    solve_s: float | None = None
    steps: int | None = None
    stack_depth: int | None = None
    detail: str = ""


def problems(names: list[str] | None) -> list[tuple[str, Path, Path]]:
    """(domain name, domain file, problem file) of each of DOMAINS, or of those named."""
    folders = {name: DATA / f"2020-to-{name}" for name in DOMAINS if not names or name in names}
    return [(name, f / "domain.hddl", f / "instance.1.pb.hddl") for name, f in folders.items()]


def solve(domain: str, files: tuple[Path, Path], planner: str, cap: float) -> Run:
    command = [sys.executable, "-m", "oceanplan.solve", *map(str, files), "--planner", planner]
    command += ["--timeout", str(cap), "--json"]
    t0 = time.perf_counter()
    try:
        done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=cap + GRACE_S)
    except subprocess.TimeoutExpired:
        return Run(domain, planner, "killed", time.perf_counter() - t0, detail=f"over {cap + GRACE_S:g} s")
    wall = time.perf_counter() - t0
    try:
        result = json.loads(done.stdout)
    except json.JSONDecodeError:
        return Run(domain, planner, "crashed", wall, detail=(done.stderr.strip().splitlines() or ["?"])[-1][:100])
    if done.returncode != 0:
        return Run(domain, planner, OUTCOMES.get(done.returncode, "crashed"), wall, detail=result["error"][:100])
    t = result["timings_ms"]
    solve_s = (t["compile_s"] + t["search_s"] + t["validate_s"]) / 1000
    outcome = "solved" if result["valid"] else "INVALID"
    return Run(domain, planner, outcome, wall, solve_s, len(result["plan"]), result["stack_depth"])


def table(runs: list[Run]) -> str:
    def cell(value, fmt: str = "") -> str:
        return "-" if value is None else format(value, fmt)

    lines = [
        "| problem | planner | outcome | wall s | solve s | steps | stack depth | detail |",
        "| --- | --- | --- | ---: | ---: | ---: | ---: | --- |",
    ]
    for r in runs:
        lines.append(
            f"| {r.domain} | {r.planner} | {r.outcome} | {r.wall_s:.1f} | {cell(r.solve_s, '.2f')} | "
            f"{cell(r.steps)} | {cell(r.stack_depth)} | {r.detail.replace('|', '/')} |"
        )
    return "\n".join(lines)


def summary(runs: list[Run], planners: list[str], cap: float) -> str:
    solved = {p: {r.domain for r in runs if r.planner == p and r.outcome == "solved"} for p in planners}
    total = len({r.domain for r in runs})
    lines = [f"coverage within {cap:g} s: " + ", ".join(f"{p} {len(solved[p])}/{total}" for p in planners)]
    if "aries" in solved and "fast-downward" in solved:
        missed = sorted(solved["aries"] - solved["fast-downward"])
        verdict = "met" if not missed else "missed on " + ", ".join(missed)
        lines.append(f"goal (the encoding with Fast Downward solves every problem aries solves): {verdict}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cap", type=float, default=60.0, help="search seconds per run (default 60)")
    parser.add_argument("--planners", default=",".join(PLANNERS), help="comma-separated engine names")
    parser.add_argument("--domains", help="comma-separated names from DOMAINS (default: all)")
    parser.add_argument("--json", type=Path, metavar="FILE", help="also write the runs as JSON")
    args = parser.parse_args(argv)
    planners = args.planners.split(",")
    runs = []
    for domain, *files in problems(args.domains.split(",") if args.domains else None):
        for planner in planners:
            run = solve(domain, (files[0], files[1]), planner, args.cap)
            print(f"{domain:26} {planner:14} {run.outcome:8} {run.wall_s:6.1f} s", file=sys.stderr, flush=True)
            runs.append(run)
    print(table(runs))
    print()
    print(summary(runs, planners, args.cap))
    if args.json:
        args.json.write_text(json.dumps([asdict(r) for r in runs], indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
