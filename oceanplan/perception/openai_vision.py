"""An OpenAI-compatible vision chat model as perception (OpenAI, vLLM, Ollama, llama.cpp server).

Transport failures (timeouts, connection errors, 429 and 5xx) are retried with exponential backoff; an
answer that fails validation is sent back with the error a bounded number of times; after that the
embedded backend describes the frame instead and `last_source` says so. Prompts go to `log` with the
images left out; the API key is read from the environment variable the config names and never logged.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from oceanplan.chat import ChatClient, TransportError
from oceanplan.config import VLMConfig
from oceanplan.errors import InputError
from oceanplan.perception import vision_prompt
from oceanplan.perception.references import REFERENCE_DIR, load_references
from oceanplan.types import Observation, SceneDescription

if TYPE_CHECKING:  # imported only when the endpoint fails and the fallback is built
    from oceanplan.perception.embedded import EmbeddedPerception


class OpenAIVision:
    """Reference-image question answering on a chat-completions endpoint; `fallback` builds the embedded
    backend on first need."""

    name = "openai"

    def __init__(
        self,
        config: VLMConfig,
        log: Callable[[str], object],
        fallback: Callable[[], EmbeddedPerception],
        sleep: Callable[[float], None] = time.sleep,
    ) -> None:
        self.config = config
        self.refs = load_references(Path(config.references) if config.references else REFERENCE_DIR)
        self._fallback_factory = fallback
        self._fallback: EmbeddedPerception | None = None
        self.chat = ChatClient(config.remote, log, sleep, role="vlm", show=vision_prompt.redact)
        self.log = self.chat.log
        self.last_source = ""

    def describe(
        self,
        rgb: np.ndarray,
        heading_deg: float | None = None,
        seabed: np.ndarray | None = None,
        seabed_pitch_deg: float | None = None,
    ) -> SceneDescription:
        """The model's answer on `rgb` (and its `seabed` frame, for the landscapes), validated; the embedded
        backend's description when the endpoint fails or its answers stay invalid."""
        messages = vision_prompt.messages(self.refs, rgb, self.config.image_size, seabed)
        reason = ""
        try:
            for attempt in range(self.config.remote.reprompts + 1):
                content = self.chat.complete(messages)
                try:
                    scene = vision_prompt.parse_answer(content, heading_deg)
                except InputError as exc:
                    reason = f"invalid answer: {exc}"
                    self.log(f"vlm rejected answer {attempt + 1}: {exc}")
                    messages = [*messages, {"role": "assistant", "content": content}, vision_prompt.correction(exc)]
                    continue
                self.last_source = f"openai model {self.config.remote.model!r}, attempt {attempt + 1}"
                return scene
        except TransportError as exc:
            reason = str(exc)
        self.log(f"vlm falling back to the embedded backend: {reason}")
        if self._fallback is None:
            self._fallback = self._fallback_factory()
        self.last_source = f"embedded (fallback from openai: {reason})"
        return self._fallback.describe(rgb, heading_deg, seabed, seabed_pitch_deg)

    def detect(
        self, rgb: np.ndarray, heading_offset: float = 0.0, pitch_offset: float = 0.0
    ) -> tuple[Observation, ...]:
        return self.describe(rgb).objects
