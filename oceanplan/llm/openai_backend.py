"""An OpenAI-compatible chat model as the LLM planner (OpenAI, vLLM, Ollama, llama.cpp server).

Transport failures (timeouts, connection errors, 429 and 5xx) are retried with exponential backoff;
an answer that fails validation is sent back with the error, a bounded number of times; after that
the embedded backend answers instead, and the Heuristic says so. Every prompt and response goes to
`log`; the API key is read from the environment variable the config names and never logged.
"""

from __future__ import annotations

import dataclasses
import json
import os
import time
from collections.abc import Callable

import openai
from unified_planning.model import Problem

from oceanplan.config import LLMConfig
from oceanplan.errors import InputError, OceanPlanError
from oceanplan.llm import prompts
from oceanplan.llm.answer import parse_answer
from oceanplan.llm.heuristic import Heuristic
from oceanplan.llm.knowledge import Knowledge
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.types import SceneDescription

RETRYABLE = (openai.APITimeoutError, openai.APIConnectionError, openai.InternalServerError, openai.RateLimitError)


class TransportError(OceanPlanError):
    """The server could not be reached or kept failing."""


class ChatClient:
    """Chat completions with retries and backoff; logs every prompt and response, never the key."""

    def __init__(self, config: LLMConfig, log: Callable[[str], None],
                 sleep: Callable[[float], None] = time.sleep) -> None:
        self.config = config
        self._log = log
        self._sleep = sleep
        self._key = os.environ.get(config.api_key_env, "")
        self.client = openai.OpenAI(base_url=config.base_url, api_key=self._key or "not-set",
                                    timeout=config.timeout_s, max_retries=0)

    def log(self, text: str) -> None:
        self._log(text.replace(self._key, "***") if self._key else text)

    def complete(self, messages: list[dict[str, str]]) -> str:
        """One chat completion's text, retrying transport failures with exponential backoff."""
        self.log(f"llm prompt to {self.config.base_url} model {self.config.model!r}: {json.dumps(messages)}")
        attempt = 0
        while True:
            try:
                response = self.client.chat.completions.create(model=self.config.model, messages=messages,
                                                               temperature=0)
            except RETRYABLE as exc:
                self.log(f"llm request failed ({type(exc).__name__}: {exc}), attempt {attempt + 1}")
                if attempt >= self.config.retries:
                    raise TransportError(f"{type(exc).__name__} after {attempt + 1} attempts") from exc
                self._sleep(self.config.backoff_s * 2 ** attempt)
                attempt += 1
                continue
            except (openai.OpenAIError, ValueError) as exc:  # 4xx, bodies that are not JSON: retrying won't help
                self.log(f"llm request failed ({type(exc).__name__}: {exc})")
                raise TransportError(f"{type(exc).__name__}: {exc}") from exc
            choices = getattr(response, "choices", None)
            if choices is None:
                self.log(f"llm response is not a chat completion: {str(response)[:200]!r}")
                raise TransportError("the server's reply is not a chat completion")
            content = choices[0].message.content if choices else None
            self.log(f"llm response: {content!r}")
            return content or ""


class OpenAIPlanner:
    """Chat-completion planner; `fallback` builds the planner used when the model cannot be used."""

    name = "openai"

    def __init__(self, problem: Problem, knowledge: Knowledge, config: LLMConfig, log: Callable[[str], None],
                 fallback: Callable[[], object], sleep: Callable[[float], None] = time.sleep) -> None:
        self.problem = problem
        self.knowledge = knowledge
        self.config = config
        self.chat = ChatClient(config, log, sleep)
        self._fallback_factory = fallback
        self._fallback = None

    def plan(self, command: str, scene: SceneDescription, semantic_map: SemanticMap) -> Heuristic:
        messages = prompts.messages(self.problem, self.knowledge, command, scene, semantic_map)
        reason = ""
        try:
            for attempt in range(self.config.reprompts + 1):
                content = self.chat.complete(messages)
                try:
                    answer = parse_answer(content, self.problem)
                except InputError as exc:
                    reason = f"invalid answer: {exc}"
                    self.chat.log(f"llm rejected answer {attempt + 1}: {exc}")
                    messages = [*messages, {"role": "assistant", "content": content}, prompts.correction(exc)]
                    continue
                area = next((lit.args[0] for lit in answer.task.s_goal if lit.predicate == "explored"), None)
                return Heuristic(answer.heuristic, answer.target, answer.task, area,
                                 explanation=f"answer of model {self.config.model!r} at attempt {attempt + 1}",
                                 backend=self.name)
        except TransportError as exc:
            reason = str(exc)
        self.chat.log(f"llm falling back to the embedded backend: {reason}")
        if self._fallback is None:
            self._fallback = self._fallback_factory()
        heuristic = self._fallback.plan(command, scene, semantic_map)
        return dataclasses.replace(heuristic, backend=f"embedded (fallback from openai: {reason})")
