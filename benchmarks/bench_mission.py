"""Main-job figures: a mission's startup, stage by stage, and its wall time, each run a fresh process.

    python benchmarks/bench_mission.py [--runs 3] [--scenario mission1] [--seed N] [--command TEXT]

Each run is `python -m oceanplan.mission COMMAND --scenario S --quiet` in a new interpreter, so the
imports count as they do for a user; the figures come from its report.json (`startup_s`,
`startup_stages_s`, `first_heuristic_s`, `wall_time_s`). Targets (issue 6): Mission 1 wall time ≤ 60 s,
startup ≤ 5 s. Startup ends when the vehicle starts its first sense sweep; the language model may still
be loading in its worker process then, and `first_heuristic_s` is when it first answered.
The load average is printed first: a second job on a two-core CPU slows both.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STAGES = ("imports and config", "world", "task planner", "perception", "llm planner", "motion")
"""The set-up in the order the mission builds it (report.json keeps its keys sorted)."""


def run_once(command: str, scenario: str, seed: int | None, out: Path) -> dict:
    args = [sys.executable, "-m", "oceanplan.mission", command, "--scenario", scenario, "--quiet", "--out", str(out)]
    if seed is not None:
        args += ["--seed", str(seed)]
    done = subprocess.run(args, cwd=ROOT, capture_output=True, text=True)
    if done.returncode not in (0, 1):  # 1: the mission ended without success, still a measured run
        sys.exit(f"mission failed to run (exit {done.returncode}):\n{done.stderr[-2000:]}")
    return json.loads((out / "report.json").read_text())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--scenario", default="mission1")
    parser.add_argument("--seed", type=int)
    parser.add_argument("--command", default="Search the aborted warship")
    args = parser.parse_args()
    print(
        f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores; {args.runs} runs of "
        f"{args.command!r} --scenario {args.scenario}" + (f" --seed {args.seed}" if args.seed is not None else "")
    )
    reports = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.runs):
            r = run_once(args.command, args.scenario, args.seed, Path(tmp) / str(i))
            reports.append(r)
            stages = ", ".join(f"{k} {r['startup_stages_s'][k]:.2f}" for k in STAGES)
            print(
                f"run {i + 1}: startup {r['startup_s']:.2f} s ({stages}); first heuristic "
                f"{r['first_heuristic_s']:.2f} s; wall {r['wall_time_s']:.1f} s; "
                f"sim {r['sim_time_s']:.0f} s, {len(r['phases'])} phases, success {r['success']}"
            )
    startup = statistics.median(r["startup_s"] for r in reports)
    wall = statistics.median(r["wall_time_s"] for r in reports)
    first = statistics.median(r["first_heuristic_s"] for r in reports)
    print(
        f"median startup {startup:.2f} s (target ≤ 5 s), median first heuristic {first:.2f} s, "
        f"median wall {wall:.1f} s (target ≤ 60 s), max wall {max(r['wall_time_s'] for r in reports):.1f} s"
    )
    for stage in STAGES:
        print(f"  {stage:<18} median {statistics.median(r['startup_stages_s'][stage] for r in reports):.2f} s")


if __name__ == "__main__":
    main()
