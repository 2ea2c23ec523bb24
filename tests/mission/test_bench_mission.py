"""The main-job benchmark: one fresh-process run on the tiny world, its startup stages printed in order."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

BENCH = Path(__file__).parents[2] / "benchmarks" / "bench_mission.py"


def test_one_tiny_run_prints_its_startup_stages_and_wall_time():
    done = subprocess.run(
        [sys.executable, str(BENCH), "--runs", "1", "--scenario", "tiny", "--seed", "3"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[1].startswith("run 1: startup ") and "first heuristic" in lines[1] and "success True" in lines[1]
    assert "median startup" in lines[2] and "target ≤ 5 s" in lines[2] and "median first heuristic" in lines[2]
    assert [line.split()[0] for line in lines[3:]] == ["imports", "world", "task", "perception", "llm", "motion"]
