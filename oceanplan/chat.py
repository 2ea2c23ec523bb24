"""One OpenAI-compatible chat-completions client for every remote model (the LLM planner, the VLM).

A completion is bounded: each attempt must be done, connect to last byte, within `deadline_s` of wall
clock, and all its attempts and backoff delays within `budget_s`; a reply body may hold `max_reply_bytes`
(`oceanplan.bounded_http` enforces both while it reads). Timeouts, a missed deadline, connection errors,
429 and 5xx are retried with exponential backoff while the budget lasts; 4xx, oversized replies and
bodies that are not a chat completion are not. `ask` re-prompts a rejected answer, sending back at most
CLIP_CHARS of it. Every prompt and response goes to `log`, clipped; the API key is read from the
environment variable the config names and is replaced by `***` in every log line and error message
(a server may echo it back). A `Breaker` counts a backend's consecutive failures and, after
`max_failures`, keeps it on its embedded fallback for the rest of the mission.
"""

from __future__ import annotations

import json
import os
import re
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol, TypeVar, runtime_checkable

import openai
from openai.types.chat import ChatCompletionMessageParam

from oceanplan.bounded_http import BoundedTransport, DeadlineExceeded, ReplyRefused
from oceanplan.errors import InputError, OceanPlanError

RETRYABLE = (
    openai.APITimeoutError,
    openai.APIConnectionError,
    openai.InternalServerError,
    openai.RateLimitError,
    DeadlineExceeded,
)
CLIP_CHARS = 2048
"""How much of a model answer (or an error quoting one) goes to the log or back to the model."""
T = TypeVar("T")


class RemoteFailure(OceanPlanError):
    """The remote model gave nothing usable; the caller falls back to an embedded backend."""


class TransportError(RemoteFailure):
    """The server could not be reached, kept failing, or sent a reply that is not a usable chat completion."""


class RejectedAnswer(RemoteFailure):
    """Every answer, the first and the re-prompted ones, failed validation."""


def clip(text: str, limit: int = CLIP_CHARS) -> str:
    """`text`, or its first `limit` characters and how long it was."""
    return text if len(text) <= limit else f"{text[:limit]}... [{len(text)} characters in all]"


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
    def deadline_s(self) -> float: ...
    @property
    def budget_s(self) -> float: ...
    @property
    def max_reply_bytes(self) -> int: ...
    @property
    def retries(self) -> int: ...
    @property
    def backoff_s(self) -> float: ...
    @property
    def reprompts(self) -> int: ...
    @property
    def max_failures(self) -> int: ...


class ChatClient:
    """Chat completions with deadlines, retries and backoff. `role` prefixes the log lines ("llm", "vlm")
    and `show` renders the messages for the log (the VLM leaves its images out)."""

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
        self.transport = BoundedTransport(config.max_reply_bytes)
        self.client = openai.OpenAI(
            base_url=config.base_url,
            api_key=self._key or "not-set",
            timeout=config.timeout_s,
            max_retries=0,
            http_client=openai.DefaultHttpxClient(transport=self.transport, timeout=config.timeout_s),
        )

    def redact(self, text: str) -> str:
        """`text` with the API key replaced by `***`."""
        return text.replace(self._key, "***") if self._key else text

    def shown(self, text: str) -> str:
        """`text` for a log line or an error message: redacted, then clipped (a cut must not halve the key)."""
        return clip(self.redact(text))

    def log(self, text: str) -> None:
        self._log(self.redact(text))

    def complete(self, messages: list[ChatCompletionMessageParam]) -> str:
        """One chat completion's text, retrying transport failures with exponential backoff within the budget."""
        role, cfg = self.role, self.config
        self.log(f"{role} prompt to {cfg.base_url} model {cfg.model!r}: {self._show(messages)}")
        start = time.monotonic()
        attempt = 0
        while True:
            try:
                with self.transport.deadline(min(cfg.deadline_s, cfg.budget_s - (time.monotonic() - start))):
                    response = self.client.chat.completions.create(model=cfg.model, messages=messages, temperature=0)
            except RETRYABLE as exc:
                why = self.shown(f"{type(exc).__name__}: {exc}")
                self.log(f"{role} request failed ({why}), attempt {attempt + 1}")
                delay = cfg.backoff_s * 2**attempt
                spent = time.monotonic() - start
                if attempt >= cfg.retries or spent + delay >= cfg.budget_s:
                    budget = "" if attempt >= cfg.retries else f", the {cfg.budget_s:g} s budget spent"
                    raise TransportError(f"{type(exc).__name__} after {attempt + 1} attempts{budget}") from None
                self._sleep(delay)
                attempt += 1
                continue
            # 4xx, an oversized or compressed reply, a body that is not JSON: retrying won't help
            except (ReplyRefused, openai.OpenAIError, ValueError) as exc:
                why = self.shown(f"{type(exc).__name__}: {exc}")
                self.log(f"{role} request failed ({why})")
                raise TransportError(why) from None
            choices = getattr(response, "choices", None)
            if not choices:
                self.log(f"{role} response is not a chat completion: {clip(self.redact(str(response)), 200)!r}")
                raise TransportError("the server's reply is not a chat completion")
            content = choices[0].message.content or ""
            self.log(f"{role} response ({len(content)} characters): {self.shown(content)!r}")
            return content

    def ask(
        self,
        messages: list[ChatCompletionMessageParam],
        parse: Callable[[str], T],
        correction: Callable[[InputError], ChatCompletionMessageParam],
    ) -> tuple[T, int]:
        """The first answer that `parse` accepts and its attempt number (from 1). A rejected answer is sent
        back, clipped, with `correction(error)`, `reprompts` times; then RejectedAnswer."""
        attempt = 1
        while True:
            content = self.complete(messages)
            try:
                return parse(content), attempt
            except InputError as exc:
                why = self.shown(str(exc))
                self.log(f"{self.role} rejected answer {attempt} ({len(content)} characters): {why}")
                if attempt > self.config.reprompts:
                    raise RejectedAnswer(f"invalid answer: {why}") from None
                messages = [*messages, {"role": "assistant", "content": clip(content)}, correction(exc)]
                attempt += 1


@dataclass(frozen=True)
class BreakerState:
    """What the mission's report says of one remote backend."""

    failures: int
    """Remote failures over the mission: transport failures, answers rejected after every re-prompt, plans
    the mission found blocked."""
    breaker_open: bool
    """Whether `max_failures` of them came in a row, so that the embedded fallback answered from then on."""
    reason: str
    """The failure that opened the breaker ("" while it is closed)."""


class Breaker:
    """A remote backend's consecutive failures; after `limit` of them it opens, says so once in the log, and
    stays open for the rest of the mission (a server that failed that often is not asked again)."""

    def __init__(self, limit: int, role: str, log: Callable[[str], object]) -> None:
        self.limit, self.role, self._log = limit, role, log
        self.failures = 0
        self.consecutive = 0
        self.open = False
        self.reason = ""

    def failure(self, reason: str) -> None:
        self.failures += 1
        self.consecutive += 1
        if self.consecutive >= self.limit and not self.open:
            self.open, self.reason = True, reason
            self._log(
                f"{self.role} circuit breaker open after {self.consecutive} consecutive failures (last: {reason}); "
                "the embedded backend answers for the rest of the mission"
            )

    def success(self) -> None:
        self.consecutive = 0

    @property
    def verdict(self) -> str:
        """Why the embedded backend answers while the breaker is open, for the backend's description."""
        return f"openai distrusted after {self.limit} failures in a row, the last: {self.reason}"

    def state(self) -> BreakerState:
        return BreakerState(self.failures, self.open, self.reason)


@runtime_checkable
class Guarded(Protocol):
    """A backend that uses a remote model behind a breaker (the report reads it)."""

    breaker: Breaker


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
