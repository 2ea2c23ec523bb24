"""The LLM planner's output, and the text of the tasks it structures heuristics into.

Every backend returns a `Heuristic` whose `task` went through `oceanplan.task.statetext.parse_task`,
so the task planner never sees a predicate, object or arity the domain lacks.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from unified_planning.model import Problem

from oceanplan.task.statetext import parse_task
from oceanplan.types import PlanningTask, PlanStep


@dataclass(frozen=True)
class Proposal:
    """An action sequence proposed without the task planner, the validator's verdict, and who proposed it
    (the chat model and its attempt, or the embedded sampler and why)."""

    steps: tuple[PlanStep, ...]
    valid: bool
    reason: str
    proposer: str = "embedded sampler"

    def __str__(self) -> str:
        return "[" + ", ".join(map(str, self.steps)) + "]"


@dataclass(frozen=True)
class Heuristic:
    """A plan heuristic h, its target, and the task it is structured into.

    `area` is where the heuristic searches (a named place of the map) or what it surveys lies;
    `scores` ranks the candidate descriptors (probabilities, best first); `explanation` says which
    evidence decided; `proposal` is set only by the no-task-planner ablation.
    """

    text: str
    target: str
    task: PlanningTask
    area: str | None = None
    reference: str | None = None
    explanation: str = ""
    scores: tuple[tuple[str, float], ...] = ()
    backend: str = "embedded"
    proposal: Proposal | None = None

    @property
    def s_init(self) -> str:
        return " ".join(map(str, self.task.s_init))

    @property
    def s_goal(self) -> str:
        return " ".join(map(str, self.task.s_goal))

    def as_dict(self) -> dict:
        data: dict[str, Any] = {
            "heuristic": self.text,
            "target": self.target,
            "s_init": self.s_init,
            "s_goal": self.s_goal,
            "area": self.area,
            "reference": self.reference,
            "explanation": self.explanation,
            "scores": [{"descriptor": d, "probability": round(p, 4)} for d, p in self.scores],
            "backend": self.backend,
        }
        if self.proposal is not None:
            data["proposal"] = {
                "plan": str(self.proposal),
                "valid": self.proposal.valid,
                "reason": self.proposal.reason,
                "proposer": self.proposal.proposer,
            }
        return data


def survey_text(target: str, approached: bool = False) -> tuple[str, str]:
    """The target is in view: approach (unless already close), capture and report it."""
    near = f"(approached {target})" if approached else f"(not (approached {target}))"
    return f"{near} (detected {target}) (not (reported {target}))", f"(reported {target})"


def approach_text(reference: str, target: str) -> tuple[str, str]:
    """The reference is in view but not the target near it: go close to the reference, then look again."""
    return (
        f"(detected {reference}) (not (approached {reference})) (not (detected {target}))",
        f"(approached {reference})",
    )


def explore_text(target: str, area: str, explored: tuple[str, ...] = ()) -> tuple[str, str]:
    """The target is not in view: navigate into `area` and sense there, so it comes into view."""
    facts = " ".join(f"(explored {a})" for a in explored if a != area)
    init = f"(not (detected {target})) (not (reported {target}))" + (f" {facts}" if facts else "")
    return init, f"(explored {area}) (detected {target})"


def structured(problem: Problem, s_init: str, s_goal: str) -> PlanningTask:
    """Every task passes the domain's parser: the one gate between a model and the planner."""
    return parse_task(s_init, s_goal, problem)
