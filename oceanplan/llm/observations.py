"""What perception hands the LLM planner: objects with a relative-position category, and landscapes.

Perception (the paper's VLM role) produces a `SceneDescription` per phase; the CLI builds one from
`--seen "warship center-far"` and `--landscape "bright plain left"`. Positions are the paper's
categories (approach-action appendix); areas are the domain's `area` objects, in the vehicle's frame.
"""

from __future__ import annotations

from dataclasses import dataclass

from oceanplan.errors import InputError

POSITIONS = ("left-far", "right-far", "center-far", "top-far", "bottom-far", "close")
AREAS = ("left", "right", "front", "back")
# Where an object in each position category lies, as a navigable area.
POSITION_AREA = {"left-far": "left", "right-far": "right", "center-far": "front", "top-far": "front",
                 "bottom-far": "front", "close": "front"}
_AREA_WORDS = {"left": "left", "right": "right", "front": "front", "ahead": "front", "center": "front",
               "back": "back", "behind": "back"}
AREA_PHRASE = {"left": "on the left", "right": "on the right", "front": "in front", "back": "behind"}


def object_name(label: str) -> str:
    """The domain object for a label as people write it: 'coral reef' -> 'coral_reef'."""
    return "_".join(label.lower().replace("-", " ").split())


@dataclass(frozen=True)
class Observation:
    """One detected object: its class (a domain target; 'coral reef' is stored as 'coral_reef'), position
    category, and detector confidence."""

    label: str
    position: str
    confidence: float = 1.0
    heading_deg: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "label", object_name(self.label))
        if self.position not in POSITIONS:
            raise InputError(f"unknown position {self.position!r}; expected one of: {', '.join(POSITIONS)}",
                             where="observation")
        if not 0.0 <= self.confidence <= 1.0:
            raise InputError(f"confidence {self.confidence!r} is not within [0, 1]", where="observation")

    @property
    def area(self) -> str:
        return POSITION_AREA[self.position]

    @property
    def text(self) -> str:
        return f"a {self.label.replace('_', ' ')} {self.position}"


@dataclass(frozen=True)
class LandscapeDescriptor:
    """One landscape in view, e.g. kind 'bright plain', area 'left', text 'a bright plain on the left'."""

    kind: str
    area: str
    text: str = ""
    confidence: float = 1.0

    def __post_init__(self) -> None:
        if self.area not in AREAS:
            raise InputError(f"unknown area {self.area!r}; expected one of: {', '.join(AREAS)}", where="landscape")
        if not self.kind.strip():
            raise InputError("a landscape needs a kind such as 'bright plain'", where="landscape")
        if not self.text:
            object.__setattr__(self, "text", f"a {self.kind} {AREA_PHRASE[self.area]}")


@dataclass(frozen=True)
class SceneDescription:
    """Everything perception reports for one phase."""

    objects: tuple[Observation, ...] = ()
    landscapes: tuple[LandscapeDescriptor, ...] = ()
    heading_deg: float | None = None

    def seen(self, label: str) -> tuple[Observation, ...]:
        return tuple(o for o in self.objects if o.label == label)


def parse_seen(text: str, confidence: float = 1.0) -> Observation:
    """'warship center-far' or 'coral reef close' -> Observation (label first, position last)."""
    words = text.split()
    if len(words) < 2:
        raise InputError(f"expected 'LABEL POSITION' such as 'warship center-far', got {text!r}", where="--seen")
    return Observation(object_name(" ".join(words[:-1])), words[-1].lower(), confidence)


def parse_landscape(text: str) -> LandscapeDescriptor:
    """'bright plain left' -> LandscapeDescriptor('bright plain', 'left'); the area word comes last."""
    words = text.lower().split()
    if len(words) < 2 or words[-1] not in _AREA_WORDS:
        allowed = ", ".join(_AREA_WORDS)
        raise InputError(f"expected 'KIND AREA' with AREA one of {allowed}, got {text!r}", where="--landscape")
    return LandscapeDescriptor(" ".join(words[:-1]), _AREA_WORDS[words[-1]])
