"""An OpenAI-compatible chat model as the LLM planner (OpenAI, vLLM, Ollama, llama.cpp server).

Transport failures (timeouts, connection errors, 429 and 5xx) are retried with exponential backoff;
an answer that fails validation is sent back with the error, a bounded number of times; after that
the embedded backend answers instead, and the Heuristic says so. Every prompt and response goes to
`log`; the API key is read from the environment variable the config names and never logged.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable

from unified_planning.model import Problem

from oceanplan.chat import ChatClient, TransportError
from oceanplan.config import LLMConfig
from oceanplan.errors import InputError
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
        self._fallback_factory = fallback
        self._fallback = None

    def plan(self, command: str, scene: SceneDescription, semantic_map: SemanticMap) -> Heuristic:
        problem = with_places(self.problem, [p.name for p in semantic_map.places])
        messages = prompts.messages(problem, self.knowledge, command, scene, semantic_map)
        reason = ""
        try:
            for attempt in range(self.config.remote.reprompts + 1):
                content = self.chat.complete(messages)
                try:
                    answer = parse_answer(content, problem)
                except InputError as exc:
                    reason = f"invalid answer: {exc}"
                    self.chat.log(f"llm rejected answer {attempt + 1}: {exc}")
                    messages = [*messages, {"role": "assistant", "content": content}, prompts.correction(exc)]
                    continue
                area = next((lit.args[0] for lit in answer.task.s_goal if lit.predicate == "explored"), None)
                return Heuristic(
                    answer.heuristic,
                    answer.target,
                    answer.task,
                    area,
                    explanation=f"answer of model {self.config.remote.model!r} at attempt {attempt + 1}",
                    backend=self.name,
                )
        except TransportError as exc:
            reason = str(exc)
        self.chat.log(f"llm falling back to the embedded backend: {reason}")
        heuristic = self._embedded().plan(command, scene, semantic_map)
        return dataclasses.replace(heuristic, backend=f"embedded (fallback from openai: {reason})")

    def prior_weights(self, command: str, classes: tuple[str, ...]) -> dict[str, float]:
        """The belief map's knowledge prior, from the embedded model (one score per cell class, every phase:
        a remote round trip per class would cost more than the search it guides)."""
        return self._embedded().prior_weights(command, classes)

    def _embedded(self):
        if self._fallback is None:
            self._fallback = self._fallback_factory()
        return self._fallback
