"""The vision model's answer parser under arbitrary input: a valid SceneDescription or an InputError that says
'vision answer', never another exception, never a hang."""

from __future__ import annotations

import json

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oceanplan.errors import InputError
from oceanplan.perception.classes import object_classes
from oceanplan.perception.landscape import KIND_WORDS
from oceanplan.perception.vision_prompt import parse_answer
from oceanplan.types import POSITIONS

CLASSES = tuple(c.name for c in object_classes())
FUZZ = settings(max_examples=200, deadline=5000, suppress_health_check=[HealthCheck.too_slow])
WORDS = st.sampled_from(
    [*CLASSES, "coral reef", "whale", *POSITIONS, "ahead", "center", "up", *KIND_WORDS.values(), "lava", "left"]
)
SCALARS = (
    st.none()
    | st.booleans()
    | st.integers(-(10**6), 10**6)
    | st.floats(allow_nan=True, allow_infinity=True)
    | WORDS
    | st.text(max_size=6)
)
JSON = st.recursive(
    SCALARS,
    lambda inner: (
        st.lists(inner, max_size=4)
        | st.dictionaries(
            st.sampled_from(["objects", "landscapes", "label", "position", "kind", "area", "confidence"])
            | st.text(max_size=4),
            inner,
            max_size=5,
        )
    ),
    max_leaves=20,
)
ITEM = st.fixed_dictionaries(
    {"label": WORDS, "position": WORDS}, optional={"confidence": SCALARS, "kind": WORDS, "area": WORDS}
)
SHAPED = st.fixed_dictionaries(
    {}, optional={"objects": st.lists(ITEM, max_size=3), "landscapes": st.lists(ITEM, max_size=3)}
)
WRAP = st.sampled_from(["{}", "```json\n{}\n```", "Sure! {} Hope this helps.", "```\n{}", "{}```", "[{}]"])


def _parsed_or_named(text: str) -> None:
    try:
        scene = parse_answer(text, heading_deg=90.0)
    except InputError as exc:
        assert str(exc).startswith("vision answer: ")
        return
    assert {o.label for o in scene.objects} <= set(CLASSES) and all(o.position in POSITIONS for o in scene.objects)
    assert all(0.0 <= o.confidence <= 1.0 for o in scene.objects)
    assert all(d.area in ("left", "front", "right") and 0.0 <= d.confidence <= 1.0 for d in scene.landscapes)


@FUZZ
@given(text=st.text(max_size=400))
def test_any_text_is_a_scene_or_a_named_rejection(text):
    _parsed_or_named(text)


@FUZZ
@given(value=SHAPED | JSON, wrap=WRAP, allow_nan=st.booleans())
def test_any_json_answer_is_a_scene_or_a_named_rejection(value, wrap, allow_nan):
    try:
        body = json.dumps(value, allow_nan=allow_nan)
    except ValueError:  # NaN refused by this encoder: the model sends it as text instead
        body = json.dumps(value).replace("NaN", "nan")
    _parsed_or_named(wrap.replace("{}", body))


@FUZZ
@given(depth=st.integers(0, 3000), opener=st.sampled_from(["[", '{"objects": [', '{"a": ']), tail=st.text(max_size=20))
def test_deep_answers_are_refused_without_a_recursion_error(depth, opener, tail):
    _parsed_or_named(opener * depth + tail)


@pytest.mark.parametrize("digits", [4301, 20000])
def test_a_number_too_long_to_read_is_a_rejection(digits):
    with pytest.raises(InputError, match="vision answer: the JSON holds a number too long to read"):
        parse_answer('{"objects": [{"label": "glider", "position": "close", "confidence": 1' + "0" * digits + "}]}")
