"""The paper's replanning flag f ∈ {∅, 0, 1, 2, 3} and the trigger that carries its cause."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum


class Flag(Enum):
    """Which planner the feedback goes to (the paper's equation for f)."""

    NONE = None  # ∅: normal, mission not done
    DONE = 0  # mission done
    LLM = 1  # the LLM planner re-assesses the scene and gives a new heuristic
    TASK = 2  # the task planner rewrites the state and re-solves (rescue)
    MOTION = 3  # the motion planner applies a corrective control

    @property
    def owner(self) -> str:
        """Who handles the flag: the mission loop dispatches on it and logs it as `handled_by`."""
        return {None: "-", 0: "mission", 1: "llm planner", 2: "task planner", 3: "motion planner"}[self.value]

    def __str__(self) -> str:
        return "∅" if self.value is None else str(self.value)


@dataclass(frozen=True)
class Trigger:
    """A raised flag, why it was raised (a short cause name and a readable detail), and when."""

    flag: Flag
    cause: str
    detail: str = ""
    time_s: float = 0.0
    direction: str = ""
    """For motion flags: which way the disturbance pushed ('left'/'right') or where the obstacle is."""
