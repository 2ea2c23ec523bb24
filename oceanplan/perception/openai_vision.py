"""An OpenAI-compatible vision chat model as perception (OpenAI, vLLM, Ollama, llama.cpp server).

Transport failures (timeouts, connection errors, 429 and 5xx) are retried with exponential backoff; an
answer that fails validation is sent back with the error a bounded number of times; after that the
embedded backend describes the frame instead and `last_source` says so. Prompts go to `log` with the
images left out; the API key is read from the environment variable the config names and never logged.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import openai

from oceanplan.config import VLMConfig
from oceanplan.errors import InputError
from oceanplan.perception import vision_prompt
from oceanplan.perception.references import REFERENCE_DIR, load_references
from oceanplan.types import Observation, SceneDescription

RETRYABLE = (openai.APITimeoutError, openai.APIConnectionError, openai.InternalServerError, openai.RateLimitError)


class TransportError(Exception):
    """The server could not be reached or kept failing; the caller falls back."""


class OpenAIVision:
    """Reference-image question answering on a chat-completions endpoint; `fallback` builds the embedded
    backend on first need."""

    name = "openai"

    def __init__(self, config: VLMConfig, log: Callable[[str], None], fallback: Callable[[], object],
                 sleep: Callable[[float], None] = time.sleep) -> None:
        self.config = config
        self.refs = load_references(Path(config.references) if config.references else REFERENCE_DIR)
        self._log = log
        self._fallback_factory = fallback
        self._fallback = None
        self._sleep = sleep
        self._key = os.environ.get(config.api_key_env, "")
        self.client = openai.OpenAI(base_url=config.base_url, api_key=self._key or "not-set",
                                    timeout=config.timeout_s, max_retries=0)
        self.last_source = ""

    def log(self, text: str) -> None:
        self._log(text.replace(self._key, "***") if self._key else text)

    def describe(self, rgb: np.ndarray, heading_deg: float | None = None) -> SceneDescription:
        messages = vision_prompt.messages(self.refs, rgb, self.config.image_size)
        reason = ""
        try:
            for attempt in range(self.config.reprompts + 1):
                content = self._complete(messages)
                try:
                    scene = vision_prompt.parse_answer(content, heading_deg)
                except InputError as exc:
                    reason = f"invalid answer: {exc}"
                    self.log(f"vlm rejected answer {attempt + 1}: {exc}")
                    messages = [*messages, {"role": "assistant", "content": content}, vision_prompt.correction(exc)]
                    continue
                self.last_source = f"openai model {self.config.model!r}, attempt {attempt + 1}"
                return scene
        except TransportError as exc:
            reason = str(exc)
        self.log(f"vlm falling back to the embedded backend: {reason}")
        if self._fallback is None:
            self._fallback = self._fallback_factory()
        self.last_source = f"embedded (fallback from openai: {reason})"
        return self._fallback.describe(rgb, heading_deg)

    def detect(self, rgb: np.ndarray) -> tuple[Observation, ...]:
        return self.describe(rgb).objects

    def _complete(self, messages: list[dict]) -> str:
        """One chat completion's text, retrying transport failures with exponential backoff."""
        self.log(f"vlm prompt to {self.config.base_url} model {self.config.model!r}: {vision_prompt.redact(messages)}")
        attempt = 0
        while True:
            try:
                response = self.client.chat.completions.create(model=self.config.model, messages=messages,
                                                               temperature=0)
            except RETRYABLE as exc:
                self.log(f"vlm request failed ({type(exc).__name__}: {exc}), attempt {attempt + 1}")
                if attempt >= self.config.retries:
                    raise TransportError(f"{type(exc).__name__} after {attempt + 1} attempts") from exc
                self._sleep(self.config.backoff_s * 2 ** attempt)
                attempt += 1
                continue
            except (openai.OpenAIError, ValueError) as exc:  # 4xx, bodies that are not JSON: retrying won't help
                self.log(f"vlm request failed ({type(exc).__name__}: {exc})")
                raise TransportError(f"{type(exc).__name__}: {exc}") from exc
            choices = getattr(response, "choices", None)
            if not choices:
                self.log(f"vlm response is not a chat completion: {str(response)[:200]!r}")
                raise TransportError("the server's reply is not a chat completion")
            content = choices[0].message.content
            self.log(f"vlm response: {content!r}")
            return content or ""
