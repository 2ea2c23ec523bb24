"""The paper's ablation "LLM planner without task planner": the model orders the actions itself.

The model is given the actions' names only (navigate, sense, approach, ...), never their
preconditions or effects. How the embedded backend produces a sequence, honestly: the sentence
model cannot plan. The embedded planner's heuristic is computed as usual; then each content word
of the heuristic text, followed by each goal predicate, is one step: the action names are ranked by
cosine similarity to that word and one is sampled from the softmax of the similarities (temperature
from the config) with a seeded generator; repeated neighbours are merged. Parameters are filled
from the heuristic (its target, its area; `auv` is the only vehicle). The sequence is then checked
by unified-planning's sequential plan validator on the heuristic's own task, so a harness can count
invalid plans; it is never repaired.
"""

from __future__ import annotations

import dataclasses
import re

import numpy as np
from unified_planning.engines import ValidationResultStatus
from unified_planning.model import Problem
from unified_planning.plans import ActionInstance, SequentialPlan
from unified_planning.shortcuts import PlanValidator

from oceanplan.llm.embedded import EmbeddedPlanner
from oceanplan.llm.heuristic import Heuristic, Proposal
from oceanplan.llm.observations import AREAS, SceneDescription
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.task.problem import with_task
from oceanplan.types import PlanStep

_CONTENT = re.compile(r"[a-z]{3,}")


class NoTaskPlanner:
    """Heuristic from the embedded planner, plan from the model's ranking of action names."""

    name = "no-task-planner"

    def __init__(self, embedded: EmbeddedPlanner, problem: Problem, seed: int = 0) -> None:
        self.embedded = embedded
        self.problem = problem
        self.rng = np.random.default_rng(seed)
        self.actions = [a.name for a in problem.actions]
        self.validator = PlanValidator(name="sequential_plan_validator")

    def plan(self, command: str, scene: SceneDescription, semantic_map: SemanticMap) -> Heuristic:
        heuristic = self.embedded.plan(command, scene, semantic_map)
        steps = self.propose(heuristic)
        valid, reason = self.validate(heuristic, steps)
        return dataclasses.replace(heuristic, backend=self.name, proposal=Proposal(steps, valid, reason))

    def propose(self, heuristic: Heuristic) -> tuple[PlanStep, ...]:
        words = _CONTENT.findall(heuristic.text.split(":")[0].lower())
        words += [lit.predicate for lit in heuristic.task.s_goal]
        sims = self.embedded.encoder.similarity(words, self.actions)
        names: list[str] = []
        for row in sims:
            z = row / max(self.embedded.config.temperature, 1e-6)
            p = np.exp(z - z.max())
            name = self.actions[int(self.rng.choice(len(self.actions), p=p / p.sum()))]
            if not names or names[-1] != name:
                names.append(name)
        return tuple(PlanStep(n, self._args(n, heuristic)) for n in names)

    def _args(self, action: str, heuristic: Heuristic) -> tuple[str, ...]:
        args = []
        for param in self.problem.action(action).parameters:
            kind = param.type.name
            if kind == "target":
                args.append(heuristic.target)
            elif kind == "area":
                args.append(heuristic.area or AREAS[int(self.rng.integers(len(AREAS)))])
            else:
                args.append(next(o.name for o in self.problem.all_objects if o.type.name == kind))
        return tuple(args)

    def validate(self, heuristic: Heuristic, steps: tuple[PlanStep, ...]) -> tuple[bool, str]:
        """UP's verdict on the sequence for the heuristic's task: (valid, reason)."""
        problem = with_task(self.problem, heuristic.task)
        plan = SequentialPlan([ActionInstance(problem.action(s.action), [problem.object(a) for a in s.args])
                               for s in steps], environment=problem.environment)
        verdict = self.validator.validate(problem, plan)
        if verdict.status == ValidationResultStatus.VALID:
            return True, "valid"
        if verdict.inapplicable_action is not None:
            return False, f"inapplicable action {verdict.inapplicable_action}"
        return False, "the plan ends without reaching the goal"
