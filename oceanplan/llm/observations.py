"""Reading scene descriptions from text: the `--seen` and `--landscape` arguments of the LLM CLI.

The types themselves (`Observation`, `LandscapeDescriptor`, `SceneDescription`) live in
`oceanplan.types`: perception produces them, the LLM planner and the motion executors read them.
"""

from __future__ import annotations

from oceanplan.errors import InputError
from oceanplan.types import LandscapeDescriptor, Observation, object_name

_AREA_WORDS = {
    "left": "left",
    "right": "right",
    "front": "front",
    "ahead": "front",
    "center": "front",
    "back": "back",
    "behind": "back",
}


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
