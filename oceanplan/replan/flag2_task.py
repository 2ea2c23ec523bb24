"""Flag 2, the task planner's: mobility lost, or the state contradicts the next action; it re-solves.

A significant, sustained drop in speed means the vehicle's mobility degenerated (the paper's status
evaluator): the state is rewritten with `replanned` and re-solved, giving `rescue`. A vehicle that
stopped because it ran into something also shows a sustained low speed, but it stopped with an
impact: that is flag 3 (back away), not a rescue.

A violated precondition means the plan was built on a belief the world contradicts: it is re-solved
from the perceived state rather than executed blindly.
"""

from __future__ import annotations

from collections.abc import Sequence, Set

from unified_planning.model import Problem

from oceanplan.config import ReplanConfig
from oceanplan.replan.conditions import ground, unmet
from oceanplan.replan.feedback import Feedback
from oceanplan.replan.flag3_motion import impact
from oceanplan.replan.flags import Flag, Trigger
from oceanplan.types import Literal, PlanStep


def _slow(f: Feedback, cfg: ReplanConfig) -> bool:
    return f.commanded_speed_mps > 0 and f.speed_mps < cfg.speed_drop_ratio * f.commanded_speed_mps


def speed_drop(history: Sequence[Feedback], cfg: ReplanConfig) -> Trigger | None:
    """Every sample of the last `speed_drop_sustain_s` is below the ratio of its command, and the slowdown
    did not start with an impact."""
    if not history:
        return None
    now = history[-1].time_s
    window = [f for f in history if f.time_s >= now - cfg.speed_drop_sustain_s]
    if now - history[0].time_s < cfg.speed_drop_sustain_s or not window:
        return None
    if not all(_slow(f, cfg) for f in window):
        return None
    onset = len(history) - len(window)
    while onset > 0 and _slow(history[onset - 1], cfg):
        onset -= 1
    if any(impact(f, cfg) for f in list(history)[max(0, onset - 2) :]):
        return None
    last = window[-1]
    return Trigger(
        Flag.TASK,
        "speed_drop",
        f"speed {last.speed_mps:.2f} m/s < {cfg.speed_drop_ratio:.0%} of the commanded "
        f"{last.commanded_speed_mps:.2f} m/s for {cfg.speed_drop_sustain_s:.0f} s",
        now,
    )


def precondition_violated(problem: Problem, step: PlanStep, state: Set[Literal], time_s: float) -> Trigger | None:
    """The preconditions of `step` that the perceived state contradicts, named."""
    bad = unmet(ground(problem, step).preconditions, state)
    if not bad:
        return None
    return Trigger(Flag.TASK, "precondition_violated", f"{step}: {' '.join(map(str, bad))} does not hold", time_s)
