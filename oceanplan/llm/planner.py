"""The LLM planner's one protocol and its backend registry (name -> factory, imported lazily, and its needs).

find_backend(config.llm.backend).embeds      # checks the name; whether the model's worker must start
planner = make_planner(config.llm, problem)
semantic_map = semantic_map.update(scene, explored=areas_navigated_last_phase)   # M_t
heuristic = planner.plan("Search the aborted warship", scene, semantic_map)
plan = PlanningSession(problem).solve(heuristic.task)
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

from unified_planning.model import Problem

from oceanplan.config import LLMConfig
from oceanplan.errors import InputError
from oceanplan.llm.heuristic import Heuristic
from oceanplan.llm.knowledge import Knowledge, load_knowledge
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.types import SceneDescription

if TYPE_CHECKING:  # a backend's module is imported only when the backend is built
    from oceanplan.llm.embedded import EmbeddedPlanner

LOG = logging.getLogger("oceanplan.llm")


class LLMPlanner(Protocol):
    """Problem 1 of the paper: command q + observation z_t (+ memory M_t) -> plan heuristic h.

    `semantic_map` is M_t, already updated with `scene` by the caller; the planner only reads it.
    Raises UngroundableCommand (an InputError) when the command names no known target.
    """

    name: str

    def plan(self, command: str, scene: SceneDescription, semantic_map: SemanticMap) -> Heuristic: ...

    def prior_weights(self, command: str, classes: tuple[str, ...]) -> dict[str, float]:
        """The belief map's knowledge prior: a weight >= 0 per cell class (landscape kinds, depth trends) for
        where the command's target lies; {} when the backend has no knowledge (a uniform prior)."""
        ...


@runtime_checkable
class Accountable(Protocol):
    """A planner that can be told its last heuristic failed where only the mission sees it (the openai
    backend: a model whose answers parse but whose plans the world keeps blocking is distrusted)."""

    def report_failure(self, reason: str) -> None: ...


@dataclass(frozen=True)
class PlannerContext:
    """What every backend is built from; `log` receives every prompt and response of remote models."""

    problem: Problem
    knowledge: Knowledge
    config: LLMConfig
    log: Callable[[str], object]


def _embedded(ctx: PlannerContext) -> EmbeddedPlanner:
    from oceanplan.llm.embedded import EmbeddedPlanner

    return EmbeddedPlanner(ctx.problem, ctx.knowledge, ctx.config)


def _openai(ctx: PlannerContext) -> LLMPlanner:
    from oceanplan.llm.openai_backend import OpenAIPlanner

    return OpenAIPlanner(ctx.problem, ctx.knowledge, ctx.config, log=ctx.log, fallback=lambda: _embedded(ctx))


def _no_task_planner(ctx: PlannerContext) -> LLMPlanner:
    """The ablation: with proposer openai the chat model gives both the heuristic and the sequence (one
    client, one breaker), the embedded planner and sampler standing in when it fails."""
    from oceanplan.llm.no_task_planner import ChatProposer, EmbeddedProposer, NoTaskPlanner
    from oceanplan.llm.openai_backend import OpenAIPlanner

    embedded = _embedded(ctx)
    sampler = EmbeddedProposer(embedded.encoder, ctx.config.temperature, ctx.config.seed)
    if ctx.config.proposer == "openai":
        remote = OpenAIPlanner(ctx.problem, ctx.knowledge, ctx.config, log=ctx.log, fallback=lambda: embedded)
        return NoTaskPlanner(remote, ctx.problem, ChatProposer(remote.chat, remote.breaker, sampler))
    return NoTaskPlanner(embedded, ctx.problem, sampler)


def _no_llm(ctx: PlannerContext) -> LLMPlanner:
    from oceanplan.llm.no_llm import RandomExplorer

    return RandomExplorer(ctx.problem, ctx.knowledge, ctx.config)


@dataclass(frozen=True)
class Backend:
    """One registry entry: how to build the backend, and whether it embeds text with the shipped model (openai
    for its fallback and prior), whose worker process a mission starts before anything else."""

    build: Callable[[PlannerContext], LLMPlanner]
    embeds: bool


BACKENDS: dict[str, Backend] = {
    "embedded": Backend(_embedded, embeds=True),
    "openai": Backend(_openai, embeds=True),
    "no-task-planner": Backend(_no_task_planner, embeds=True),
    "no-llm": Backend(_no_llm, embeds=False),
}


def find_backend(name: str, where: str = "llm") -> Backend:
    """The entry registered under `name`; an unknown name is an InputError listing the known ones."""
    try:
        return BACKENDS[name]
    except KeyError:
        raise InputError(f"unknown LLM backend {name!r}; expected one of: {', '.join(BACKENDS)}", where=where) from None


def default_problem(knowledge: Knowledge | None = None) -> Problem:
    """The shipped domain with Mission 1's objects (ecomapper; left right front back), its targets those of
    `knowledge` (default: the shipped file's three)."""
    from oceanplan.task import pddl_io
    from oceanplan.task.problem import with_targets

    problem = pddl_io.read_problem(pddl_io.default_domain(), pddl_io.default_problem())
    return problem if knowledge is None else with_targets(problem, knowledge.names())


def make_planner(
    config: LLMConfig | None = None,
    problem: Problem | None = None,
    log: Callable[[str], object] | None = None,
    backend: str | None = None,
) -> LLMPlanner:
    """Build the configured backend (or `backend`, overriding the config: `LLMConfig.with_backend`) over
    `problem`."""
    config = config or LLMConfig()
    if backend:
        config = config.with_backend(backend)
    entry = find_backend(config.backend)
    knowledge = load_knowledge(config.knowledge or None)
    ctx = PlannerContext(problem or default_problem(knowledge), knowledge, config, log or LOG.info)
    return entry.build(ctx)
