"""An OpenAI-compatible vision chat model as perception (OpenAI, vLLM, Ollama, llama.cpp server).

Each completion is bounded in time and size and its transport failures retried (`oceanplan.chat`); an
answer that fails validation is sent back with the error a bounded number of times; after that the
embedded backend describes the frame instead and `last_source` says so. After `max_failures` such
failures in a row the breaker opens and the embedded backend describes every later frame: a hung server
costs a few budgets, not one per view. Prompts go to `log` with the images left out; the API key is read
from the environment variable the config names and never logged.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from oceanplan.chat import Breaker, ChatClient, RemoteFailure
from oceanplan.config import VLMConfig
from oceanplan.perception import vision_prompt
from oceanplan.perception.classes import object_classes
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
        knowledge: str = "",
    ) -> None:
        self.config = config
        self.refs = load_references(
            Path(config.references) if config.references else REFERENCE_DIR, object_classes(knowledge)
        )
        self._fallback_factory = fallback
        self._fallback: EmbeddedPerception | None = None
        self.chat = ChatClient(config.remote, log, sleep, role="vlm", show=vision_prompt.redact)
        self.log = self.chat.log
        self.breaker = Breaker(config.remote.max_failures, "vlm", self.log)
        self.last_source = ""

    def describe(
        self,
        rgb: np.ndarray,
        heading_deg: float | None = None,
        seabed: np.ndarray | None = None,
        seabed_pitch_deg: float | None = None,
    ) -> SceneDescription:
        """The model's answer on `rgb` (and its `seabed` frame, for the landscapes), validated; the embedded
        backend's description when the endpoint fails, its answers stay invalid or the breaker is open."""
        if self.breaker.open:
            self.last_source = f"embedded ({self.breaker.verdict})"
            return self._embedded().describe(rgb, heading_deg, seabed, seabed_pitch_deg)
        messages = vision_prompt.messages(self.refs, rgb, self.config.image_size, seabed)
        try:
            scene, attempt = self.chat.ask(
                messages,
                lambda text: vision_prompt.parse_answer(text, heading_deg, self.refs.names),
                vision_prompt.correction,
            )
        except RemoteFailure as exc:
            reason = str(exc)
            self.breaker.failure(reason)
            if not self.breaker.open:
                self.log(f"vlm falling back to the embedded backend: {reason}")
            self.last_source = f"embedded (fallback from openai: {reason})"
            return self._embedded().describe(rgb, heading_deg, seabed, seabed_pitch_deg)
        self.breaker.success()
        self.last_source = f"openai model {self.config.remote.model!r}, attempt {attempt}"
        return scene

    def detect(
        self, rgb: np.ndarray, heading_offset: float = 0.0, pitch_offset: float = 0.0
    ) -> tuple[Observation, ...]:
        return self.describe(rgb).objects

    def _embedded(self) -> EmbeddedPerception:
        if self._fallback is None:
            self._fallback = self._fallback_factory()
        return self._fallback
