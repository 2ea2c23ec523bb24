"""The object and reference phrases of a command, by word classes alone (no model)."""

from __future__ import annotations

import pytest

from oceanplan.llm.phrases import RELATION, parse


@pytest.mark.parametrize(
    ("command", "obj", "reference"),
    [
        ("Search the aborted warship", "aborted warship", None),
        ("Search the glider near the coral reef", "glider", ("near", "coral reef")),
        ("Find the sunken airplane", "sunken airplane", None),
        ("near the reef, find the glider", "glider", ("near", "reef")),
        ("the warship — go survey it", "warship", None),
        ("the warship - go survey it", "warship", None),
        ("The glider near the reef: find it", "glider", ("near", "reef")),
        ("close to the reef there should be a glider, inspect it", "glider", ("close to", "reef")),
        ("bake a cake", "cake", None),  # an unlisted verb is not the object
        ("serch the warship", "warship", None),
        ("I want you to find the wreck", "wreck", None),
        ("look for the destroyer that sank", "destroyer", None),
        ("Please survey the old wreck lying on the seabed", "old wreck", None),
        ("the airplane, sunken near the reef", "airplane", ("near", "reef")),
        ("report the position of the lost ship", "lost ship", None),
        ("find the wreck of the airplane", "airplane", None),
        ("take a photograph of the reef", "reef", None),
        ("find the wreck site", "wreck", None),
        ("search the area near the reef for the glider", "glider", ("near", "reef")),
        ("search in the canyon for the wreck", "wreck", None),
        ("check on the robotic glider", "robotic glider", None),
        ("find the navy's glider", "glider", None),
        ("find the sunken ship's bell", "bell", None),
        ("find the glider floating above the coral reef", "glider", ("above", "coral reef")),
        ("the glider is next to the wreck", "glider", ("next to", "wreck")),
        ("find the glider near the reef of the navy", "glider", ("near", "reef")),
        ("find the wreck and the glider", "wreck", None),  # the first clause's object
        ("find something sunken", "something", None),  # never the attribute alone
        ("find 2 gliders quickly", "gliders", None),
        ("find the coral_reef", "coral reef", None),
        ("look around the reef", "reef", None),  # no object: the reference is looked at
        ("look at the glider near the reef", "glider", ("near", "reef")),
    ],
)
def test_the_object_is_the_head_noun_phrase(command, obj, reference):
    p = parse(command)
    assert str(p.object) == obj
    assert (p.reference and (p.reference.relation, str(p.reference))) == reference


@pytest.mark.parametrize("command", ["!!!", "", "survey the area", "find it", "explore"])
def test_a_command_without_a_noun_has_no_object(command):
    assert parse(command).object is None


def test_spans_end_at_the_head():
    p = parse("find the big sunken navy ship")
    assert p.object is not None and p.object.head == "ship"
    assert p.object.spans() == ["ship", "navy ship", "sunken navy ship"]


def test_the_reports_relation_words_are_the_parsers():
    assert RELATION.split("the glider close to the reef", maxsplit=1) == ["the glider ", " the reef"]
