"""The paper's ablation "LLM planner without task planner": the actions are ordered without the task planner.

The heuristic comes from the LLM planner as usual; then a proposer, given the actions' names and parameter
types only (never their preconditions or effects, and no examples), gives the action sequence itself. The
sequence is checked by unified-planning's sequential plan validator on the heuristic's own task, so a
harness can count invalid plans; it is never repaired. `[llm] proposer` picks the proposer (an openai
config's ablation takes the chat model: `LLMConfig.with_backend`):

- `ChatProposer` asks the OpenAI-compatible chat model for {"plan": ["action(arg, ...)", ...]}. The answer
  is bounded like every model answer (`oceanplan.chat`: its size and JSON depth, then at most MAX_STEPS
  steps); a rejected one is sent back with the error `reprompts` times. When the model still gives nothing
  usable, cannot be reached, or its breaker (shared with the openai planner) is open, the embedded sampler
  proposes instead, and the proposal says so.
- `EmbeddedProposer` is what the offline sentence model can do, and it cannot plan. Each content word of the
  heuristic text, then each goal predicate, is one step: the action names are ranked by cosine similarity
  to that word and one is sampled from the softmax of the similarities (temperature from the config) with a
  seeded generator; repeated neighbours are merged. Parameters are filled from the heuristic (its target,
  its area; the one vehicle). Its sequences are word associations, so nearly all are invalid.
"""

from __future__ import annotations

import dataclasses
import json
import re
from typing import Protocol

import numpy as np
from openai.types.chat import ChatCompletionMessageParam, ChatCompletionUserMessageParam
from unified_planning.engines import ValidationResultStatus
from unified_planning.model import Problem
from unified_planning.plans import ActionInstance, SequentialPlan
from unified_planning.shortcuts import PlanValidator

from oceanplan.chat import Breaker, ChatClient, RemoteFailure, check_answer_size, check_json_depth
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
MAX_STEPS = 64
"""The longest sequence accepted: a phase's plan has a handful of steps, and each step costs validation."""
SAMPLER = "embedded sampler"


def parse_steps(text: str, problem: Problem) -> tuple[PlanStep, ...]:
    """A chat answer {"plan": ["approach(warship)", ...]} (or a bare list) as steps over the domain; the
    JSON is the first one in the answer, which is bounded in size and depth before it is decoded."""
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
        raise InputError(f"expected a list of action strings, got {str(items)[:80]!r}", where=WHERE)
    if len(items) > MAX_STEPS:
        raise InputError(f"the plan has {len(items)} steps; at most {MAX_STEPS} are accepted", where=WHERE)
    objects = {o.name: o for o in problem.all_objects}
    steps = []
    for item in items:
        match = _STEP.match(item)
        if match is None or not problem.has_action(match.group(1)):
            names = ", ".join(a.name for a in problem.actions)
            raise InputError(f"unknown action {item[:80]!r}; expected one of: {names}", where=WHERE)
        action = problem.action(match.group(1))
        args = tuple(a.strip() for a in (match.group(2) or "").split(",") if a.strip())
        if len(args) != len(action.parameters):
            raise InputError(f"{item!r}: {action.name} takes {len(action.parameters)} argument(s)", where=WHERE)
        for arg, param in zip(args, action.parameters):
            if arg not in objects or not param.type.is_compatible(objects[arg].type):
                raise InputError(f"{item!r}: {arg!r} is not a {param.type}", where=WHERE)
        steps.append(PlanStep(action.name, args))
    return tuple(steps)


class Proposer(Protocol):
    """Gives the action sequence for a heuristic over `problem` (this phase's places as its areas), and who
    gave it."""

    def propose(self, heuristic: Heuristic, problem: Problem) -> tuple[tuple[PlanStep, ...], str]: ...


class EmbeddedProposer:
    """Action names sampled by similarity to the heuristic's words (see the module docstring)."""

    def __init__(self, encoder: Encoder, temperature: float, seed: int = 0) -> None:
        self.encoder = encoder
        self.temperature = max(temperature, 1e-6)
        self.rng = np.random.default_rng(seed)

    def propose(self, heuristic: Heuristic, problem: Problem) -> tuple[tuple[PlanStep, ...], str]:
        actions = [a.name for a in problem.actions]
        words = _CONTENT.findall(heuristic.text.split(":")[0].lower())
        words += [lit.predicate for lit in heuristic.task.s_goal]
        names: list[str] = []
        for row in self.encoder.similarity(words, actions):
            p = np.exp((row - row.max()) / self.temperature)
            name = actions[int(self.rng.choice(len(actions), p=p / p.sum()))]
            if not names or names[-1] != name:
                names.append(name)
        return tuple(PlanStep(n, self._args(n, heuristic, problem)) for n in names), SAMPLER

    def _args(self, action: str, heuristic: Heuristic, problem: Problem) -> tuple[str, ...]:
        args = []
        for param in problem.action(action).parameters:
            kind = param.type.name
            if kind == "target":
                args.append(heuristic.target)
            elif kind == "area":
                areas: list[str] = [o.name for o in problem.objects(param.type)]
                args.append(heuristic.area if heuristic.area in areas else areas[int(self.rng.integers(len(areas)))])
            else:
                args.append(next(o.name for o in problem.all_objects if o.type.name == kind))
        return tuple(args)


def proposal_messages(heuristic: Heuristic, problem: Problem) -> list[ChatCompletionMessageParam]:
    """The ablation's prompt: the actions with their parameters, the objects and the heuristic; nothing of
    what an action needs or does, since that is what the task planner knows and this ablation lacks."""
    actions = ", ".join(f"{a.name}({', '.join(f'{p.name} - {p.type}' for p in a.parameters)})" for a in problem.actions)
    objects = ", ".join(f"{o.name} - {o.type}" for o in problem.all_objects)
    area = f", area: {heuristic.area}" if heuristic.area else ""
    return [
        {
            "role": "system",
            "content": f"You order the actions of an autonomous underwater vehicle. Actions: {actions}. "
            f"Objects: {objects}.\n"
            'Answer with one JSON object only: {"plan": ["action(arg, ...)", ...]}, the actions in the order '
            "the vehicle performs them, each argument an object of its parameter's type.",
        },
        {"role": "user", "content": f"Plan heuristic: {heuristic.text} (target: {heuristic.target}{area})."},
    ]


def proposal_correction(error: InputError) -> ChatCompletionUserMessageParam:
    return {
        "role": "user",
        "content": f'That answer was rejected: {error}. Reply again with only the JSON object {{"plan": [...]}}, '
        "using only the actions and objects listed.",
    }


class ChatProposer:
    """Asks the chat model for the sequence (see the module docstring); `fallback` proposes when it cannot.
    `chat` and `breaker` are the openai planner's, so one server's failures count once, wherever they occur."""

    def __init__(self, chat: ChatClient, breaker: Breaker, fallback: EmbeddedProposer) -> None:
        self.chat = chat
        self.breaker = breaker
        self.fallback = fallback

    def propose(self, heuristic: Heuristic, problem: Problem) -> tuple[tuple[PlanStep, ...], str]:
        if self.breaker.open:
            return self._fallback(heuristic, problem, self.breaker.verdict)
        messages = proposal_messages(heuristic, problem)
        try:
            steps, attempt = self.chat.ask(messages, lambda text: parse_steps(text, problem), proposal_correction)
        except RemoteFailure as exc:
            reason = str(exc)
            self.breaker.failure(reason)
            self.chat.log(f"llm proposer falling back to the {SAMPLER}: {reason}")
            return self._fallback(heuristic, problem, f"fallback from openai: {reason}")
        self.breaker.success()
        return steps, f"openai model {self.chat.config.model!r} at attempt {attempt}"

    def _fallback(self, heuristic: Heuristic, problem: Problem, why: str) -> tuple[tuple[PlanStep, ...], str]:
        steps, source = self.fallback.propose(heuristic, problem)
        return steps, f"{source} ({why})"


class NoTaskPlanner:
    """Heuristics from `heuristics` (a planner), action sequences from `proposer`, judged by UP. With a chat
    proposer it carries the chat model's breaker, so the mission's report says whether it opened."""

    name = "no-task-planner"

    def __init__(self, heuristics, problem: Problem, proposer: Proposer) -> None:
        self.heuristics = heuristics
        self.problem = problem
        self.proposer = proposer
        self.validator = PlanValidator(name="sequential_plan_validator")
        if isinstance(proposer, ChatProposer):
            self.breaker = proposer.breaker  # read through `oceanplan.chat.Guarded`

    def prior_weights(self, command: str, classes: tuple[str, ...]) -> dict[str, float]:
        return self.heuristics.prior_weights(command, classes)

    def plan(self, command: str, scene: SceneDescription, semantic_map: SemanticMap) -> Heuristic:
        heuristic = self.heuristics.plan(command, scene, semantic_map)
        # this phase's places are the areas a sequence may name (a bare domain's own areas without a map)
        names = [p.name for p in semantic_map.places]
        problem = with_places(self.problem, names) if names else self.problem
        steps, source = self.proposer.propose(heuristic, problem)
        proposal = Proposal(steps, *self.validate(heuristic, steps, problem), proposer=source)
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
