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
from oceanplan.replan.status_evaluator import evaluate_status


class Replanner:
    """Keeps a short feedback history and turns each new sample into a flag."""

    def __init__(self, cfg: ReplanConfig | None = None, history_s: float = 10.0) -> None:
        self.cfg = cfg or ReplanConfig()
        self.history_s = history_s
        self.history: deque[Feedback] = deque()

    def observe(self, sample: Feedback) -> None:
        self.history.append(sample)
        while self.history and self.history[0].time_s < sample.time_s - self.history_s:
            self.history.popleft()

    def reset(self) -> None:
        """Forget the history (after a corrective manoeuvre or a new plan, old samples mean nothing)."""
        self.history.clear()

    def decide(self, *, mission_done: bool = False, heuristic_exhausted: bool = False,
               approaching: bool = False) -> Trigger:
        """The flag for now: a Trigger, with Flag.NONE when all is normal."""
        now = self.history[-1].time_s if self.history else 0.0
        status = evaluate_status(list(self.history), self.cfg)
        if status is not None and status.flag is Flag.TASK:
            return status
        if self.history:
            obstacle = obstacle_ahead(self.history[-1], self.cfg, approaching)
            if status is not None or obstacle is not None:
                return status or obstacle
        progress = mission_progress(mission_done, heuristic_exhausted, now)
        return progress or Trigger(Flag.NONE, "normal", "", now)
