"""The HDDL benchmark: one small run per planner, its table and the goal line."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

BENCH = Path(__file__).parents[2] / "benchmarks" / "bench_hddl.py"


def test_towers_with_every_planner_prints_the_table_and_the_goal(tmp_path):
    out = tmp_path / "runs.json"
    done = subprocess.run(
        [sys.executable, str(BENCH), "--cap", "30", "--domains", "Towers", "--json", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    assert "| problem | planner | outcome | wall s | solve s | steps | stack depth | detail |" in done.stdout
    runs = json.loads(out.read_text())
    assert {r["planner"] for r in runs} == {"pyperplan", "fast-downward", "aries"}
    solved = {r["planner"] for r in runs if r["outcome"] == "solved"}
    assert {"pyperplan", "fast-downward"} <= solved
    assert "coverage within 30 s: pyperplan 1/1, fast-downward 1/1" in done.stdout
    assert "goal (the encoding with Fast Downward solves every problem aries solves): met" in done.stdout
