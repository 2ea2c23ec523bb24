"""The paper's ablation "LLM planner without task planner": the model orders the actions itself.

The model is given the actions' names and parameters only, never their preconditions or effects,
and no examples. Its sequence is checked by unified-planning's sequential plan validator on the
heuristic's own task, so a harness can count invalid plans; it is never repaired.

Two proposers. `ChatProposer` asks an OpenAI-compatible chat model. `EmbeddedProposer` is what the
offline sentence model can do, stated honestly: it cannot plan. Each content word of the heuristic
text, then each goal predicate, is one step: the action names are ranked by cosine similarity to that
word and one is sampled from the softmax of the similarities (temperature from the config) with a
seeded generator; repeated neighbours are merged. Parameters are filled from the heuristic (its
target, its area; the one vehicle).
"""

from __future__ import annotations

import dataclasses
import json
import re

import numpy as np
from unified_planning.engines import ValidationResultStatus
from unified_planning.model import Problem
from unified_planning.plans import ActionInstance, SequentialPlan
from unified_planning.shortcuts import PlanValidator

from oceanplan.chat import ChatClient, check_answer_size, check_json_depth
from oceanplan.errors import InputError
from oceanplan.llm.encoder import Encoder
from oceanplan.llm.heuristic import Heuristic, Proposal
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.task.places import with_places
from oceanplan.task.problem import with_task
from oceanplan.types import PlanStep, SceneDescription

_CONTENT = re.compile(r"[a-z]{3,}")
_STEP = re.compile(r"^\s*([A-Za-z_][\w-]*)\s*(?:\((.*)\))?\s*$")
WHERE = "proposed plan"


def parse_steps(text: str, problem: Problem) -> tuple[PlanStep, ...]:
    """A chat answer {"plan": ["approach(warship)", ...]} (or a bare list) as steps over the domain. The answer
    is bounded (size, JSON depth) before it is decoded, as every model answer is (`oceanplan.chat`)."""
    check_answer_size(text, WHERE)
    start = min((i for i in (text.find("{"), text.find("[")) if i != -1), default=-1)
    if start == -1:
        raise InputError(f"no JSON plan in the answer {text[:40]!r}", where=WHERE)
    check_json_depth(text, start, WHERE)
    try:
        value, _ = json.JSONDecoder().raw_decode(text, start)
    except json.JSONDecodeError as exc:
        raise InputError(f"invalid JSON at column {exc.colno}: {exc.msg}", where=WHERE) from None
    except ValueError:  # a number of more digits than Python converts (sys.get_int_max_str_digits)
        raise InputError("the JSON holds a number too long to read", where=WHERE) from None
    items = value.get("plan") if isinstance(value, dict) else value
    if not isinstance(items, list) or not all(isinstance(i, str) for i in items):
        raise InputError(f"expected a list of action strings, got {items!r}", where=WHERE)
    objects = {o.name: o for o in problem.all_objects}
    steps = []
    for item in items:
        match = _STEP.match(item)
        if match is None or not problem.has_action(match.group(1)):
            names = ", ".join(a.name for a in problem.actions)
            raise InputError(f"unknown action {item!r}; expected one of: {names}", where=WHERE)
        action = problem.action(match.group(1))
        args = tuple(a.strip() for a in (match.group(2) or "").split(",") if a.strip())
        if len(args) != len(action.parameters):
            raise InputError(f"{item!r}: {action.name} takes {len(action.parameters)} argument(s)", where=WHERE)
        for arg, param in zip(args, action.parameters):
            if arg not in objects or not param.type.is_compatible(objects[arg].type):
                raise InputError(f"{item!r}: {arg!r} is not a {param.type}", where=WHERE)
        steps.append(PlanStep(action.name, args))
    return tuple(steps)


class EmbeddedProposer:
    """Action names sampled by similarity to the heuristic's words (see the module docstring)."""

    def __init__(self, encoder: Encoder, problem: Problem, temperature: float, seed: int = 0) -> None:
        self.encoder = encoder
        self.problem = problem
        self.temperature = max(temperature, 1e-6)
        self.rng = np.random.default_rng(seed)
        self.actions = [a.name for a in problem.actions]

    def propose(self, heuristic: Heuristic) -> tuple[PlanStep, ...]:
        words = _CONTENT.findall(heuristic.text.split(":")[0].lower())
        words += [lit.predicate for lit in heuristic.task.s_goal]
        names: list[str] = []
        for row in self.encoder.similarity(words, self.actions):
            p = np.exp((row - row.max()) / self.temperature)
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
                areas: list[str] = [o.name for o in self.problem.objects(param.type)]
                args.append(heuristic.area if heuristic.area in areas else areas[int(self.rng.integers(len(areas)))])
            else:
                args.append(next(o.name for o in self.problem.all_objects if o.type.name == kind))
        return tuple(args)


class ChatProposer:
    """Asks a chat model for the sequence, giving action names and parameters only."""

    def __init__(self, chat: ChatClient, problem: Problem) -> None:
        self.chat = chat
        self.problem = problem

    def propose(self, heuristic: Heuristic) -> tuple[PlanStep, ...]:
        actions = ", ".join(
            f"{a.name}({', '.join(f'{p.name} - {p.type}' for p in a.parameters)})" for a in self.problem.actions
        )
        objects = ", ".join(f"{o.name} - {o.type}" for o in self.problem.all_objects)
        prompt = (
            f"An underwater vehicle can perform these actions: {actions}. Objects: {objects}.\n"
            f"Plan heuristic: {heuristic.text} (target: {heuristic.target}).\n"
            'Give the sequence of actions that achieves it, as JSON: {"plan": ["action(arg, ...)", ...]}.'
        )
        return parse_steps(self.chat.complete([{"role": "user", "content": prompt}]), self.problem)


class NoTaskPlanner:
    """Heuristics from `heuristics` (a planner), action sequences from `proposer`, judged by UP."""

    name = "no-task-planner"

    def __init__(self, heuristics, problem: Problem, proposer: EmbeddedProposer | ChatProposer) -> None:
        self.heuristics = heuristics
        self.problem = problem
        self.proposer = proposer
        self.validator = PlanValidator(name="sequential_plan_validator")

    def prior_weights(self, command: str, classes: tuple[str, ...]) -> dict[str, float]:
        return self.heuristics.prior_weights(command, classes)

    def plan(self, command: str, scene: SceneDescription, semantic_map: SemanticMap) -> Heuristic:
        heuristic = self.heuristics.plan(command, scene, semantic_map)
        # this phase's places are the areas a sequence may name (a bare domain's own areas without a map)
        names = [p.name for p in semantic_map.places]
        problem = with_places(self.problem, names) if names else self.problem
        self.proposer.problem = problem
        try:
            steps = self.proposer.propose(heuristic)
        except InputError as exc:  # an unusable answer is an invalid plan, counted as such
            proposal = Proposal((), False, f"unusable answer: {exc}")
        else:
            proposal = Proposal(steps, *self.validate(heuristic, steps, problem))
        return dataclasses.replace(heuristic, backend=self.name, proposal=proposal)

    def validate(
        self, heuristic: Heuristic, steps: tuple[PlanStep, ...], base: Problem | None = None
    ) -> tuple[bool, str]:
        """UP's verdict on the sequence for the heuristic's task: (valid, reason)."""
        problem = with_task(base or self.problem, heuristic.task)
        plan = SequentialPlan(
            [ActionInstance(problem.action(s.action), [problem.object(a) for a in s.args]) for s in steps],
            environment=problem.environment,
        )
        verdict = self.validator.validate(problem, plan)
        if verdict.status == ValidationResultStatus.VALID:
            return True, "valid"
        if verdict.inapplicable_action is not None:
            return False, f"inapplicable action {verdict.inapplicable_action}"
        return False, "the plan ends without reaching the goal"
