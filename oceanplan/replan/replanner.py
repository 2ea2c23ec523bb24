"""The holistic replanner: the one place that decides every flag; the mission loop asks, then hands the
trigger to the flag's owner (`Flag.owner`).

The loop asks at each point of a phase: after every control step (`during`), before and after each
action (`before`, `after`), when the task planner finds no plan (`no_plan`) and when the plan ran out
(`plan_ended`). What decides each flag lives in the module named after it, `flag<N>_<owner>.py`.
While an action runs, priority follows who must act first: mobility loss (flag 2, rescue) over a
push, an impact or an obstacle (flag 3, corrective control).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Sequence, Set

from unified_planning.model import Problem

from oceanplan.config import ReplanConfig
from oceanplan.replan import flag0_done, flag1_llm, flag2_task, flag3_motion
from oceanplan.replan.feedback import Feedback
from oceanplan.replan.flags import Trigger
from oceanplan.types import Literal, PlanStep

HISTORY_S = 10.0
"""Feedback kept for the sustained checks (a speed drop must last `speed_drop_sustain_s`)."""


class Replanner:
    """Decides the flags from the feedback history, the plan's conditions and the mission's progress.

    `clock` is the mission's simulated time, stamped on the triggers that no sensor sample dates.
    A `problem` of None means the steps run unchecked (the no-task-planner ablation's own sequence).
    """

    def __init__(self, cfg: ReplanConfig, clock: Callable[[], float]) -> None:
        self.cfg, self.clock = cfg, clock
        self.history: deque[Feedback] = deque()
        self._fresh: list[Feedback] = []

    def observe(self, sample: Feedback) -> None:
        self.history.append(sample)
        self._fresh.append(sample)
        while self.history and self.history[0].time_s < sample.time_s - HISTORY_S:
            self.history.popleft()

    def reset(self) -> None:
        """Forget the history (after a corrective manoeuvre or a new plan, old samples mean nothing)."""
        self.history.clear()
        self._fresh.clear()

    def during(self, action: str) -> Trigger | None:
        """Flag 2 or 3 from the samples observed since the last call while `action` runs; a push or an
        obstacle in any of them counts (one sample per dead-reckoning step)."""
        fresh, self._fresh = self._fresh, []
        drop = flag2_task.speed_drop(list(self.history), self.cfg)
        if drop is not None:  # rescue is itself the answer to a speed drop: it is not raised again
            return None if action == "rescue" else drop
        checks = (
            lambda f: flag3_motion.impact(f, self.cfg),
            lambda f: flag3_motion.lateral_push(f, self.cfg),
            lambda f: flag3_motion.obstacle_ahead(f, self.cfg, approaching=action == "approach"),
        )
        for check in checks:
            raised = [t for t in map(check, fresh) if t is not None]
            if raised:
                return raised[0]
        return None

    def before(self, problem: Problem | None, step: PlanStep, state: Set[Literal]) -> Trigger | None:
        """Flag 2 when the perceived state contradicts the step's preconditions."""
        return None if problem is None else flag2_task.precondition_violated(problem, step, state, self.clock())

    def after(self, problem: Problem | None, step: PlanStep, state: Set[Literal], failed: bool) -> Trigger | None:
        """Flag 1 when an effect of the step did not come true or the action failed."""
        missing = None if problem is None else flag1_llm.effect_missing(problem, step, state, self.clock())
        if missing is None and failed:
            return flag1_llm.action_failed(step, self.clock())
        return missing

    def replans_exhausted(self, violated: Trigger, replans: int) -> Trigger | None:
        """Flag 1 instead of another re-solve, once this phase's violated preconditions are too many."""
        return flag1_llm.replans_exhausted(violated, replans, self.clock())

    def no_plan(self, error: Exception) -> Trigger:
        """Flag 1: the task planner could not reach the goal it was given."""
        return flag1_llm.no_plan(error, self.clock())

    def plan_ended(
        self, goal: tuple[Literal, ...], state: Set[Literal], target: str, others: Sequence[str] = ()
    ) -> Trigger:
        """Flag 0 when the target is reported and `others` (the command's other open goals' targets) is
        empty; else flag 1: the next goal is due, or the heuristic's plan is exhausted."""
        now = self.clock()
        done = flag0_done.mission_done(state, target, now, others)
        if done is None and Literal("reported", (target,)) in state:
            return flag1_llm.goal_reported(target, others, now)
        return done or flag1_llm.heuristic_exhausted(goal, state, now)
