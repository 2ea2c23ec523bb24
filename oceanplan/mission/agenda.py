"""Which goal of the command a phase pursues, and what became of each: one target at a time, one map.

A compound command ("survey the warship, then find the glider near the coral reef") is pursued one
goal at a time, each phase's heuristic and plan for that goal alone; the belief map, the semantic map
and the lasting facts (what was reported) are the mission's, kept across the goals. A goal is done
when its target is reported; the mission, when every goal is.

- Ordered ("then"): the goals in the command's order.
- Unordered ("and"): each phase the LLM planner gives a heuristic for every goal still open, and the
  one that brings its goal nearest wins: a target in view to survey, before a reference in view to
  approach, before a search; on a tie the goal already pursued (no back and forth), then the written
  order. The order is the heuristic's, not the task planner's, because the domain has no distances:
  every navigate costs the same, so an order the HTN encoding chose would be arbitrary, while the
  heuristic sees the scene and the map.

Before the first goal, the whole command is planned as one task network of the shipped HTN,
`mission(t1), ..., mission(tn)` in the order first chosen (the goal `(reported t1) ... (reported tn)`,
`htn.goal_network`), from the start state over the first phase's places: validated like every plan,
and logged with its methods. It is the mission's outline; the phases refine it goal by goal, as the
scene and the map allow.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from oceanplan.errors import NoPlanError
from oceanplan.llm.goals import Command, Goal
from oceanplan.llm.heuristic import Heuristic
from oceanplan.task.session import PlanningSession
from oceanplan.types import Literal, PlanningTask

RANKS = {"reported": (0, "its target is in view"), "approached": (1, "its reference is in view")}
"""What a heuristic's goal brings within reach, by its predicate; anything else is a search."""
SEARCH = (2, "a search")


def _rank(heuristic: Heuristic) -> tuple[int, str]:
    return min((RANKS.get(g.predicate, SEARCH) for g in heuristic.task.s_goal), default=SEARCH)


@dataclass(frozen=True)
class Choice:
    """The goal a phase pursues, its heuristic, and why it was chosen."""

    goal: Goal
    heuristic: Heuristic
    why: str


@dataclass
class Progress:
    """What became of one goal: its target (the planner's, when no model grounded it), when it was first
    pursued and when reported (None: never), in how many phases."""

    goal: Goal
    target: str
    started_s: float | None = None
    reported_s: float | None = None
    phases: int = 0


class Agenda:
    """The command's goals: those still open, the one pursued, and the progress of each."""

    def __init__(self, command: Command) -> None:
        self.command = command
        self.progress = [Progress(g, g.target) for g in command.parts]
        self.current: Progress = self.progress[0]

    @property
    def open(self) -> list[Progress]:
        return [p for p in self.progress if p.reported_s is None]

    def outline(self) -> PlanningTask:
        """The whole command as one goal, in the order the goals are to be done (the open ones, the
        current first): the HTN's network mission(t1), ..., mission(tn)."""
        rest = [p for p in self.open if p is not self.current]
        return PlanningTask((), tuple(Literal("reported", (p.target,)) for p in [self.current, *rest]))

    def choose(self, plan: Callable[[Goal], Heuristic]) -> Choice:
        """The goal this phase pursues (the module docstring's rule) and its heuristic from `plan`."""
        candidates = self.open
        if self.command.ordered or len(candidates) == 1:
            first = candidates[0]
            why = "the command's order" if self.command.compound else "the command's only goal"
            return self._pursue(first, plan(first.goal), why)
        heuristics = [(p, plan(p.goal)) for p in candidates]
        best, heuristic = min(heuristics, key=lambda ph: (_rank(ph[1])[0], ph[0] is not self.current))
        return self._pursue(best, heuristic, f"unordered: {_rank(heuristic)[1]}")

    def _pursue(self, progress: Progress, heuristic: Heuristic, why: str) -> Choice:
        progress.target = progress.target or heuristic.target
        progress.phases += 1
        self.current = progress
        return Choice(progress.goal, heuristic, why)

    def start(self, time_s: float) -> bool:
        """Record that the current goal is pursued from `time_s`; True when it was not before."""
        if self.current.started_s is not None:
            return False
        self.current.started_s = time_s
        return True

    def update(self, state: set[Literal], time_s: float) -> list[Progress]:
        """Mark the open goals whose target the state holds reported, and turn to the first goal still open
        (the next phase's places are ranked by its knowledge prior); returns the goals reported."""
        done = [p for p in self.open if p.target and Literal("reported", (p.target,)) in state]
        for p in done:
            p.reported_s = time_s
        if self.current.reported_s is not None and self.open:
            self.current = self.open[0]
        return done

    def others(self, target: str) -> tuple[str, ...]:
        """The targets of the open goals besides `target`'s ("" for one no planner named yet)."""
        return tuple(p.target for p in self.open if not (target and p.target == target))


def outline(agenda: Agenda, session: PlanningSession, places: tuple[str, ...]) -> dict:
    """The outline event: the command's network planned from the start state over `places`, its plan and
    methods, or why there is none (a goal no model named, or a network the hierarchy cannot decompose:
    the phases go on either way)."""
    task = agenda.outline()
    goal = " ".join(map(str, task.s_goal))
    if not all(g.args[0] for g in task.s_goal):
        return {"goal": goal, "error": "a goal's target is not known before its first heuristic"}
    try:
        plan = session.solve(task, places=places)
    except NoPlanError as exc:
        return {"goal": goal, "error": str(exc)}
    return {
        "goal": goal,
        "ordered": agenda.command.ordered,
        "plan": [str(s) for s in plan.steps],
        "methods": list(plan.methods),
    }
