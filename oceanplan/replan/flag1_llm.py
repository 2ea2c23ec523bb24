"""Flag 1, the LLM planner's: the phase ends and it re-assesses, the heuristic having done what it could.

The heuristic's plan is done with when its goal's target is reported while other goals of the command
are open (the LLM planner turns to the next), when an action's effect did not come true (e.g. sense did not
detect the target), an action failed, the task planner found no plan, it re-solved too often in one
phase, or the plan ran out without the target reported.
"""

from __future__ import annotations

from collections.abc import Sequence, Set

from unified_planning.model import Problem

from oceanplan.replan.conditions import ground, unmet
from oceanplan.replan.flags import Flag, Trigger
from oceanplan.types import Literal, PlanStep

MAX_TASK_REPLANS = 3
"""Re-solves from the perceived state within one phase before the LLM planner is asked instead."""


def effect_missing(problem: Problem, step: PlanStep, state: Set[Literal], time_s: float) -> Trigger | None:
    """The effects of `step` that did not come true, named."""
    bad = unmet(ground(problem, step).effects, state)
    if not bad:
        return None
    return Trigger(Flag.LLM, "effect_missing", f"{step}: expected {' '.join(map(str, bad))} after it", time_s)


def action_failed(step: PlanStep, time_s: float) -> Trigger:
    return Trigger(Flag.LLM, "action_failed", f"{step} ended in FAILURE", time_s)


def no_plan(error: Exception, time_s: float) -> Trigger:
    """The task planner could not reach the heuristic's goal from the state."""
    return Trigger(Flag.LLM, "no_plan", str(error), time_s)


def replans_exhausted(violated: Trigger, replans: int, time_s: float) -> Trigger | None:
    """After more than MAX_TASK_REPLANS violated preconditions in a phase, the latest one ends it."""
    if replans <= MAX_TASK_REPLANS:
        return None
    return Trigger(Flag.LLM, "replans_exhausted", violated.detail, time_s)


def heuristic_exhausted(goal: tuple[Literal, ...], state: Set[Literal], time_s: float) -> Trigger:
    """The plan ran out and the target is not reported; the detail says whether its goal was reached."""
    why = "the plan ended and" if unmet(goal, state) else "the heuristic's goal holds but"
    return Trigger(Flag.LLM, "heuristic_exhausted", f"{why} the target is not reported yet", time_s)


def goal_reported(target: str, others: Sequence[str], time_s: float) -> Trigger:
    """The target of this goal is reported, but the command has more: the next phase turns to them."""
    named = ", ".join(t or "a target not named yet" for t in others)
    return Trigger(Flag.LLM, "goal_reported", f"(reported {target}) holds; still open: {named}", time_s)
