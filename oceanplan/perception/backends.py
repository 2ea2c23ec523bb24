"""Perception's one protocol and its backend registry (names -> factories, imported lazily).

    perception = make_perception(config.vlm)                 # embedded: pixels only; find_backend checks a name
    scene = perception.describe(rgb, heading_deg=90.0, seabed=down, seabed_pitch_deg=-60.0)  # a sense view, once
    targets = perception.detect(frame, heading_offset, pitch_offset)  # approach controller, every step

`oracle` reads the simulator's ground truth instead of the pixels (ablations only) and needs the world.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np

from oceanplan.config import VLMConfig
from oceanplan.errors import InputError
from oceanplan.types import Observation, SceneDescription

if TYPE_CHECKING:  # a backend's module is imported only when the backend is built
    from oceanplan.perception.embedded import EmbeddedPerception

LOG = logging.getLogger("oceanplan.perception")


class Perception(Protocol):
    """The paper's VLM role: an RGB frame -> what is where (objects with position categories, landscapes)."""

    name: str

    def describe(
        self,
        rgb: np.ndarray,
        heading_deg: float | None = None,
        seabed: np.ndarray | None = None,
        seabed_pitch_deg: float | None = None,
    ) -> SceneDescription:
        """Objects in `rgb` (a view at compass `heading_deg`) and below it in `seabed` (the same view pitched
        by `seabed_pitch_deg`, looking down at the seabed), and the landscapes in its thirds, read from
        `seabed` when given."""
        ...

    def detect(
        self, rgb: np.ndarray, heading_offset: float = 0.0, pitch_offset: float = 0.0
    ) -> tuple[Observation, ...]:
        """Objects in `rgb`, a frame taken now turned by `heading_offset` and pitched by `pitch_offset` (rad)
        from the nose: pixel backends read only the pixels, the oracle the ground truth of that view."""
        ...


@dataclass(frozen=True)
class PerceptionContext:
    """What every backend is built from; `world` is read by the oracle only, `log` gets remote prompts,
    `knowledge` is the knowledge file whose targets are the object classes (empty: the shipped one)."""

    config: VLMConfig
    world: object | None = None
    log: Callable[[str], object] = LOG.info
    knowledge: str = ""


def _embedded(ctx: PerceptionContext) -> EmbeddedPerception:
    from oceanplan.perception.embedded import EmbeddedPerception

    return EmbeddedPerception(ctx.config, ctx.knowledge)


def _oracle(ctx: PerceptionContext) -> Perception:
    if ctx.world is None:
        raise InputError(
            "the oracle backend reads the simulator's ground truth and needs the world", where="vlm.backend"
        )
    from oceanplan.perception.oracle import GroundTruthPerception

    return GroundTruthPerception(ctx.world, ctx.config, ctx.knowledge)


def _openai(ctx: PerceptionContext) -> Perception:
    from oceanplan.perception.openai_vision import OpenAIVision

    return OpenAIVision(ctx.config, log=ctx.log, fallback=lambda: _embedded(ctx), knowledge=ctx.knowledge)


BACKENDS: dict[str, Callable[[PerceptionContext], Perception]] = {
    "embedded": _embedded,
    "oracle": _oracle,
    "openai": _openai,
}


def find_backend(name: str, where: str = "vlm.backend") -> Callable[[PerceptionContext], Perception]:
    """The factory registered under `name`; an unknown name is an InputError listing the known ones."""
    try:
        return BACKENDS[name]
    except KeyError:
        raise InputError(
            f"unknown perception backend {name!r}; expected one of: {', '.join(BACKENDS)}", where=where
        ) from None


def make_perception(
    config: VLMConfig, world: object | None = None, log: Callable[[str], object] = LOG.info, knowledge: str = ""
) -> Perception:
    """The configured backend (its name checked by `find_backend`), for the targets of `knowledge`."""
    return find_backend(config.backend)(PerceptionContext(config, world, log, knowledge))
