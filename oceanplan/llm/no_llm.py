"""The paper's first ablation, "without the LLM planner": task and motion planning only.

As in the paper, the images are only checked for the target itself (no landscapes, no knowledge
file): if the target is in view the task is to survey it, otherwise a uniformly random exploring
direction is chosen (among the places offered that are not explored yet: with the `random` search
strategy, one leg ahead, left, right or behind).
The target is read from the command by exact name — the paper's authors formed these tasks by hand —
and so is the object the command places it by ("the glider near coral reef"): a hand-formed task
surveys only a target seen beside it, as the full system does, not the first glider in sight. There
is no language model anywhere in this backend.
"""

from __future__ import annotations

import random

from unified_planning.model import Problem

from oceanplan.config import LLMConfig
from oceanplan.errors import InputError
from oceanplan.llm.grounding import UngroundableCommand
from oceanplan.llm.heuristic import Heuristic, explore_text, structured, survey_text
from oceanplan.llm.knowledge import Knowledge
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.task.places import with_places
from oceanplan.types import SceneDescription


class RandomExplorer:
    name = "no-llm"

    def __init__(self, problem: Problem, knowledge: Knowledge, config: LLMConfig) -> None:
        self.problem = problem
        self.rng = random.Random(config.seed)
        self.knowledge = knowledge

    def names_in(self, command: str) -> tuple[str, str | None]:
        """The target (the first class named) and the reference (the next one named, if any)."""
        named = self.knowledge.named_in(command)
        if not named:
            raise UngroundableCommand(
                f"no target named in {command!r}; this backend matches names exactly: "
                + ", ".join(sorted(self.knowledge.names())),
                where="no-llm",
            )
        return named[0], (named[1] if len(named) > 1 else None)

    def plan(self, command: str, scene: SceneDescription, semantic_map: SemanticMap) -> Heuristic:
        target, reference = self.names_in(command)
        seen = scene.seen_near(target, reference)
        if seen:
            s_init, s_goal = survey_text(target, approached=any(o.position == "close" for o in seen))
            near = f" near the {reference.replace('_', ' ')}" if reference else ""
            return Heuristic(
                f"Survey the {target.replace('_', ' ')}{near} in view",
                target,
                structured(self.problem, s_init, s_goal),
                seen[0].area,
                reference,
                backend=self.name,
                explanation=f"the target{near} is in view",
            )
        places = semantic_map.unexplored() or semantic_map.places
        if not places:
            raise InputError("the semantic map offers no place to search", where="no-llm")
        place = self.rng.choice(places)
        s_init, s_goal = explore_text(target, place.name, tuple(sorted(semantic_map.explored - {place.name})))
        problem = with_places(self.problem, [p.name for p in semantic_map.places])
        return Heuristic(
            f"Explore {place.text} (random direction)",
            target,
            structured(problem, s_init, s_goal),
            place.name,
            backend=self.name,
            explanation="the target is not in view: a random exploring direction",
        )

    def prior_weights(self, command: str, classes: tuple[str, ...]) -> dict[str, float]:
        """No language model, no knowledge: every cell alike."""
        return {}
