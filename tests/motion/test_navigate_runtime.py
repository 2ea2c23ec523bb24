"""A mission's run-time path imports no training library: the shipped DQN navigates on plain torch."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

NAVIGATE_WITH_THE_DQN = textwrap.dedent("""
    import sys

    import oceanplan.mission.__main__, oceanplan.mission.loop, oceanplan.motion.executor, policies.navigate
    from oceanplan.motion import EXECUTORS, Status, make_context
    from sim import OceanWorld

    ctx = make_context(OceanWorld("tiny"), lambda *view: (), sys.argv[1])  # the default config: the shipped DQN
    ex = EXECUTORS["navigate"](("auv", "front"))
    ex.start(ctx)
    while ex.step() is Status.RUNNING and ex.policy_steps < 3:
        pass
    assert ex.policy_steps > 0, ex.policy_steps
    assert "stable_baselines3" not in sys.modules, "a mission imported stable_baselines3"
""")


def test_a_mission_imports_and_runs_the_dqn_without_stable_baselines3(tmp_path):
    """In a subprocess: this test session may have imported SB3 for the training tests."""
    run = subprocess.run(
        [sys.executable, "-c", NAVIGATE_WITH_THE_DQN, str(tmp_path)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr[-3000:]
