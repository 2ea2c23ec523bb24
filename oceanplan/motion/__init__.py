"""The motion planner: one executor per PDDL action, run with the py_trees-like lifecycle
``start(context)`` / ``step() -> Status`` / ``stop()``, plus dead reckoning and the flag-3 corrections.

    ctx = make_context(world, detector, Path("out/mission"), config.motion)
    ex = EXECUTORS["approach"](("warship",))
    ex.start(ctx)
    while ex.step() is Status.RUNNING:
        ...                          # the replanner reads the sensors; flag 3 -> ex.correct(cause)
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from oceanplan.config import MotionConfig
from oceanplan.errors import InputError
from oceanplan.motion.corrections import CORRECTIONS, avoid_obstacle, counter_lateral_acceleration
from oceanplan.motion.dead_reckoning import DeadReckoner
from oceanplan.motion.executor import Detector, ExecutionContext, Executor, Status
from oceanplan.motion.navigate import NavigateExecutor
from oceanplan.motion.perceive import ApproachExecutor, SenseExecutor
from oceanplan.motion.records import CaptureExecutor, ReportExecutor, RescueExecutor
from policies import PolicyError, load_navigate_policy
from sim import OceanWorld

EXECUTORS: dict[str, Callable[..., Executor]] = {
    "navigate": NavigateExecutor,
    "sense": SenseExecutor,
    "approach": ApproachExecutor,
    "capture": CaptureExecutor,
    "report": ReportExecutor,
    "rescue": RescueExecutor,
}
"""PDDL action name -> factory ``(args, **options) -> Executor`` (rescue takes ``cause=``)."""


def make_context(
    world: OceanWorld, detector: Detector, output_dir: Path | str, config: MotionConfig | None = None
) -> ExecutionContext:
    """Resources for a mission: dead reckoning from the launch point, the configured navigate policy (a missing
    or corrupt one is an InputError naming the file)."""
    config = config or MotionConfig()
    start = world.scenario.start
    estimator = DeadReckoner(start.x, start.y, -start.depth_m, world.time)
    try:
        policy = None if config.policy == "scripted" else load_navigate_policy(config.policy or None)
    except PolicyError as exc:
        raise InputError(str(exc), where="[motion] policy") from None
    return ExecutionContext(world, detector, estimator, Path(output_dir), policy, config, cruise_z=-start.depth_m)


__all__ = [
    "CORRECTIONS",
    "EXECUTORS",
    "DeadReckoner",
    "Detector",
    "ExecutionContext",
    "Executor",
    "Status",
    "avoid_obstacle",
    "counter_lateral_acceleration",
    "make_context",
]
