"""One OpenAI-compatible chat-completions client for every remote model (the LLM planner, the VLM).

Transport failures (timeouts, connection errors, 429 and 5xx) are retried with exponential backoff;
4xx and bodies that are not a chat completion are not. Every prompt and response goes to `log`; the
API key is read from the environment variable the config names and is never logged.
"""

from __future__ import annotations

import json
import os
import re
import time
from collections.abc import Callable
from typing import Protocol

import openai
from openai.types.chat import ChatCompletionMessageParam

from oceanplan.errors import InputError, OceanPlanError

RETRYABLE = (openai.APITimeoutError, openai.APIConnectionError, openai.InternalServerError, openai.RateLimitError)


class TransportError(OceanPlanError):
    """The server could not be reached or kept failing; the caller falls back to an embedded backend."""


class RemoteModel(Protocol):
    """The config keys a remote backend reads: `RemoteConfig`, the [llm.remote] and [vlm.remote] tables.
    Read-only properties, so that the config's frozen dataclasses match."""

    @property
    def base_url(self) -> str: ...
    @property
    def model(self) -> str: ...
    @property
    def api_key_env(self) -> str: ...
    @property
    def timeout_s(self) -> float: ...
    @property
    def retries(self) -> int: ...
    @property
    def backoff_s(self) -> float: ...


class ChatClient:
    """Chat completions with retries and backoff. `role` prefixes the log lines ("llm", "vlm") and
    `show` renders the messages for the log (the VLM leaves its images out)."""

    def __init__(
        self,
        config: RemoteModel,
        log: Callable[[str], object],
        sleep: Callable[[float], None] = time.sleep,
        role: str = "llm",
        show: Callable[[list], str] = json.dumps,
    ) -> None:
        self.config = config
        self.role = role
        self._log = log
        self._sleep = sleep
        self._show = show
        self._key = os.environ.get(config.api_key_env, "")
        self.client = openai.OpenAI(
            base_url=config.base_url, api_key=self._key or "not-set", timeout=config.timeout_s, max_retries=0
        )

    def log(self, text: str) -> None:
        self._log(text.replace(self._key, "***") if self._key else text)

    def complete(self, messages: list[ChatCompletionMessageParam]) -> str:
        """One chat completion's text, retrying transport failures with exponential backoff."""
        role = self.role
        self.log(f"{role} prompt to {self.config.base_url} model {self.config.model!r}: {self._show(messages)}")
        attempt = 0
        while True:
            try:
                response = self.client.chat.completions.create(
                    model=self.config.model, messages=messages, temperature=0
                )
            except RETRYABLE as exc:
                self.log(f"{role} request failed ({type(exc).__name__}: {exc}), attempt {attempt + 1}")
                if attempt >= self.config.retries:
                    raise TransportError(f"{type(exc).__name__} after {attempt + 1} attempts") from exc
                self._sleep(self.config.backoff_s * 2**attempt)
                attempt += 1
                continue
            except (openai.OpenAIError, ValueError) as exc:  # 4xx, bodies that are not JSON: retrying won't help
                self.log(f"{role} request failed ({type(exc).__name__}: {exc})")
                raise TransportError(f"{type(exc).__name__}: {exc}") from exc
            choices = getattr(response, "choices", None)
            if not choices:
                self.log(f"{role} response is not a chat completion: {str(response)[:200]!r}")
                raise TransportError("the server's reply is not a chat completion")
            content = choices[0].message.content
            self.log(f"{role} response: {content!r}")
            return content or ""


MAX_ANSWER_CHARS = 64 * 1024
"""The longest model answer accepted: a valid one is a few hundred characters."""
MAX_JSON_DEPTH = 32
"""The deepest nesting of `[`/`{` accepted in a model answer's JSON: a valid one nests at most three."""
_JSON_TOKEN = re.compile(r'"(?:[^"\\\n]|\\.)*"?|[\[\]{}]')
"""A JSON string (ended by a newline too: a strict decoder refuses raw control characters in one) or a bracket."""


def check_answer_size(text: str, where: str) -> None:
    """Refuse a model answer longer than MAX_ANSWER_CHARS (before it is parsed, logged or sent back)."""
    if len(text) > MAX_ANSWER_CHARS:
        raise InputError(
            f"the answer is {len(text)} characters long; at most {MAX_ANSWER_CHARS} are accepted", where=where
        )


def check_json_depth(text: str, start: int, where: str) -> None:
    """Refuse JSON nesting `[`/`{` (outside JSON strings, from `start`, where decoding begins) deeper than
    MAX_JSON_DEPTH: one linear scan, before the recursive JSON decoder could meet a RecursionError."""
    depth = 0
    for m in _JSON_TOKEN.finditer(text, max(start, 0)):
        char = m.group()[0]
        if char in "[{":
            depth += 1
            if depth > MAX_JSON_DEPTH:
                raise InputError(
                    f"JSON nested deeper than {MAX_JSON_DEPTH} levels (at column {m.start() - start + 1})", where=where
                )
        elif char in "]}" and depth:
            depth -= 1
