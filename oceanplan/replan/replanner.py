"""The holistic replanner: one decision per control cycle, from the evaluator and the monitor.

Priority follows who must act first: mobility loss (flag 2, rescue) over a push or an obstacle
(flag 3, corrective control) over mission progress (flag 0 / flag 1). Everything it decides is a
`Trigger` with a cause, which the mission loop logs with the planner that handled it.
"""

from __future__ import annotations

from collections import deque

from oceanplan.config import ReplanConfig
from oceanplan.replan.environment_monitor import mission_progress, obstacle_ahead
from oceanplan.replan.feedback import Feedback
from oceanplan.replan.flags import Flag, Trigger
from oceanplan.replan.status_evaluator import impact, lateral_push, speed_drop


class Replanner:
    """Keeps a short feedback history and turns the samples since the last decision into a flag.

    The loop may observe several samples per decision (one per dead-reckoning step while an action
    holds a control); a push or an obstacle in any of them counts.
    """

    def __init__(self, cfg: ReplanConfig | None = None, history_s: float = 10.0) -> None:
        self.cfg = cfg or ReplanConfig()
        self.history_s = history_s
        self.history: deque[Feedback] = deque()
        self._fresh: list[Feedback] = []

    def observe(self, sample: Feedback) -> None:
        self.history.append(sample)
        self._fresh.append(sample)
        while self.history and self.history[0].time_s < sample.time_s - self.history_s:
            self.history.popleft()

    def reset(self) -> None:
        """Forget the history (after a corrective manoeuvre or a new plan, old samples mean nothing)."""
        self.history.clear()
        self._fresh.clear()

    def decide(self, *, mission_done: bool = False, heuristic_exhausted: bool = False,
               approaching: bool = False) -> Trigger:
        """The flag for now: a Trigger, with Flag.NONE when all is normal."""
        fresh, self._fresh = self._fresh, []
        now = self.history[-1].time_s if self.history else 0.0
        drop = speed_drop(list(self.history), self.cfg)
        if drop is not None:
            return drop
        checks = (lambda f: impact(f, self.cfg), lambda f: lateral_push(f, self.cfg),
                  lambda f: obstacle_ahead(f, self.cfg, approaching))
        for check in checks:
            raised = [t for t in map(check, fresh) if t is not None]
            if raised:
                return raised[0]
        progress = mission_progress(mission_done, heuristic_exhausted, now)
        return progress or Trigger(Flag.NONE, "normal", "", now)
