"""An OpenAI-compatible chat model as the LLM planner (OpenAI, vLLM, Ollama, llama.cpp server).

Each completion is bounded in time and size and its transport failures retried (`oceanplan.chat`); an
answer that fails validation is sent back with the error, a bounded number of times; after that the
embedded backend answers instead, and the Heuristic says so. The mission tells the planner when a
heuristic's plan was blocked by a precondition the world contradicts (`report_failure`): a model whose
well-formed answers keep lying fails as surely as one that cannot be reached. After `max_failures` of
these failures in a row the breaker opens and the embedded backend plans for the rest of the mission.
Every prompt and response goes to `log`; the API key is read from the environment variable the config
names and never logged.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable

from unified_planning.model import Problem

from oceanplan.chat import Breaker, ChatClient, RemoteFailure
from oceanplan.config import LLMConfig
from oceanplan.llm import prompts
from oceanplan.llm.answer import parse_answer
from oceanplan.llm.heuristic import Heuristic
from oceanplan.llm.knowledge import Knowledge
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.task.places import with_places
from oceanplan.types import SceneDescription


class OpenAIPlanner:
    """Chat-completion planner; `fallback` builds the planner used when the model cannot be used."""

    name = "openai"

    def __init__(
        self,
        problem: Problem,
        knowledge: Knowledge,
        config: LLMConfig,
        log: Callable[[str], object],
        fallback: Callable[[], object],
        sleep: Callable[[float], None] = time.sleep,
    ) -> None:
        self.problem = problem
        self.knowledge = knowledge
        self.config = config
        self.chat = ChatClient(config.remote, log, sleep)
        self.breaker = Breaker(config.remote.max_failures, "llm", self.chat.log)
        self._fallback_factory = fallback
        self._fallback = None
        self._answered = False
        """The last heuristic is the model's and no failure was reported since: its phase went unblocked."""

    def plan(self, command: str, scene: SceneDescription, semantic_map: SemanticMap) -> Heuristic:
        if self._answered:  # a valid answer counts once its phase went by unblocked
            self.breaker.success()
        self._answered = False
        if self.breaker.open:
            return self._embedded_plan(command, scene, semantic_map, self.breaker.verdict)
        problem = with_places(self.problem, [p.name for p in semantic_map.places])
        messages = prompts.messages(problem, self.knowledge, command, scene, semantic_map)
        try:
            answer, attempt = self.chat.ask(messages, lambda text: parse_answer(text, problem), prompts.correction)
        except RemoteFailure as exc:
            reason = str(exc)
            self.breaker.failure(reason)
            if not self.breaker.open:
                self.chat.log(f"llm falling back to the embedded backend: {reason}")
            return self._embedded_plan(command, scene, semantic_map, f"fallback from openai: {reason}")
        self._answered = True
        area = next((lit.args[0] for lit in answer.task.s_goal if lit.predicate == "explored"), None)
        return Heuristic(
            answer.heuristic,
            answer.target,
            answer.task,
            area,
            explanation=f"answer of model {self.config.remote.model!r} at attempt {attempt}",
            backend=self.name,
        )

    def report_failure(self, reason: str) -> None:
        """The mission found the model's last heuristic failing (its plan blocked by a violated precondition):
        a failure of the remote model, unless the embedded backend gave that heuristic."""
        if self._answered:
            self._answered = False
            self.chat.log(f"llm answer failed in the mission: {reason}")
            self.breaker.failure(f"its heuristic failed: {reason}")

    def prior_weights(self, command: str, classes: tuple[str, ...]) -> dict[str, float]:
        """The belief map's knowledge prior, from the embedded model (one score per cell class, every phase:
        a remote round trip per class would cost more than the search it guides)."""
        return self._embedded().prior_weights(command, classes)

    def _embedded_plan(self, command: str, scene: SceneDescription, semantic_map: SemanticMap, why: str) -> Heuristic:
        heuristic = self._embedded().plan(command, scene, semantic_map)
        return dataclasses.replace(heuristic, backend=f"embedded ({why})")

    def _embedded(self):
        if self._fallback is None:
            self._fallback = self._fallback_factory()
        return self._fallback
