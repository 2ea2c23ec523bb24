"""Start-up of `python -m oceanplan.solve` against raw pyperplan, and what a batch saves.

    python benchmarks/bench_solve_startup.py [--repeats 5] [--batch 20]

On a tiny STRIPS problem (gripper, 2 balls), in the same run and interleaved so both see the same machine,
each a fresh process, the median wall-clock seconds of:

1. `python -m oceanplan.solve --help` (the CLI's own start-up: nothing of unified-planning is imported);
2. `python -m oceanplan.solve DOMAIN PROBLEM` (pyperplan through unified-planning, plan validated);
3. `python -m pyperplan -s wastar -H hadd DOMAIN PROBLEM` (the same search, pyperplan's own CLI);
4. `python -m oceanplan.solve DOMAIN PROBLEM x N` (one process for N copies), per problem.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "batch"
RAW = "raw pyperplan (wastar, hadd)"


def seconds(command: list[str]) -> float:
    """Wall-clock seconds of one run of `command`, which must succeed (run in the checkout: its oceanplan)."""
    t0 = time.perf_counter()
    subprocess.run(command, cwd=ROOT, check=True, capture_output=True)
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--batch", type=int, default=20, help="problems in the batch run")
    args = parser.parse_args()
    python = sys.executable
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        domain, problem = work / "domain.pddl", work / "p02.pddl"
        shutil.copy(DATA / "domain.pddl", domain)
        shutil.copy(DATA / "p02.pddl", problem)  # pyperplan writes its plan beside the problem
        copies = []
        for i in range(args.batch):
            copies.append(work / f"copy{i:03d}.pddl")
            shutil.copy(problem, copies[-1])
        solve = [python, "-m", "oceanplan.solve"]
        runs = {
            "oceanplan.solve --help": [*solve, "--help"],
            "oceanplan.solve (pyperplan)": [*solve, str(domain), str(problem)],
            RAW: [python, "-m", "pyperplan", "-s", "wastar", "-H", "hadd", str(domain), str(problem)],
            f"oceanplan.solve, batch of {args.batch}": [*solve, str(domain), *map(str, copies)],
        }
        samples: dict[str, list[float]] = {name: [] for name in runs}
        for _ in range(args.repeats):
            for name, command in runs.items():
                samples[name].append(seconds(command))
    print(f"median of {args.repeats} fresh processes, seconds (gripper, 2 balls: 7 steps)")
    raw = statistics.median(samples[RAW])
    for name, values in samples.items():
        median = statistics.median(values)
        per = median / args.batch if name.startswith("oceanplan.solve, batch") else median
        label = f"{median:7.3f}  ({per:.3f} per problem)" if per != median else f"{median:7.3f}"
        print(f"  {name:<34} {label}   {per / raw:5.1f}x raw pyperplan")


if __name__ == "__main__":
    main()
