"""The paper's first ablation, "without the LLM planner": task and motion planning only.

As in the paper, the images are only checked for the target itself (no landscapes, no knowledge
file): if the target is in view the task is to survey it, otherwise a uniformly random exploring
direction is chosen (among the areas not explored yet, which the task planner would reject anyway).
The target is read from the command by exact name — the paper's authors formed these tasks by hand —
and so is the object the command places it by ("the glider near coral reef"): a hand-formed task
surveys only a target seen beside it, as the full system does, not the first glider in sight. There
is no language model anywhere in this backend.
"""

from __future__ import annotations

import random

from unified_planning.model import Problem

from oceanplan.config import LLMConfig
from oceanplan.llm.grounding import UngroundableCommand
from oceanplan.llm.heuristic import Heuristic, explore_text, structured, survey_text
from oceanplan.llm.knowledge import Knowledge
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.types import AREAS, SceneDescription


class RandomExplorer:
    name = "no-llm"

    def __init__(self, problem: Problem, knowledge: Knowledge, config: LLMConfig) -> None:
        self.problem = problem
        self.rng = random.Random(config.seed)
        self.names = {t.name: (t.name.replace("_", " "), t.label.lower(), *(s.lower() for s in t.synonyms))
                      for t in knowledge.targets}

    def names_in(self, command: str) -> tuple[str, str | None]:
        """The target (the first class named) and the reference (the next one named, if any)."""
        text = command.lower()
        first: dict[str, int] = {}
        for name, words in self.names.items():
            at = [text.find(word) for word in words if word in text]
            if at:
                first[name] = min(at)
        if not first:
            raise UngroundableCommand(f"no target named in {command!r}; this backend matches names exactly: "
                                      + ", ".join(sorted(self.names)), where="no-llm")
        named = sorted(first, key=first.get)
        return named[0], (named[1] if len(named) > 1 else None)

    def plan(self, command: str, scene: SceneDescription, semantic_map: SemanticMap) -> Heuristic:
        target, reference = self.names_in(command)
        seen = scene.seen_near(target, reference)
        if seen:
            s_init, s_goal = survey_text(target, approached=any(o.position == "close" for o in seen))
            near = f" near the {reference.replace('_', ' ')}" if reference else ""
            return Heuristic(f"Survey the {target.replace('_', ' ')}{near} in view", target,
                             structured(self.problem, s_init, s_goal), seen[0].area, reference, backend=self.name,
                             explanation=f"the target{near} is in view")
        open_areas = [a for a in AREAS if a not in semantic_map.explored] or list(AREAS)
        area = self.rng.choice(open_areas)
        s_init, s_goal = explore_text(target, area, tuple(a for a in AREAS if a in semantic_map.explored))
        return Heuristic(f"Explore the {area} area (random direction)", target,
                         structured(self.problem, s_init, s_goal), area, backend=self.name,
                         explanation="the target is not in view: a random exploring direction")
