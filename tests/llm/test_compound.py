"""Compound commands: split into parts by their joining words, each part grounded with the care of one
command, and refused whole when a part is, when they are alternatives, or when two name the same target."""

from __future__ import annotations

import json

import pytest

from oceanplan.llm.__main__ import main
from oceanplan.llm.compound import split
from oceanplan.llm.goals import ground_goals, split_goals
from oceanplan.llm.grounding import UngroundableCommand


@pytest.fixture(scope="module")
def grounder(embedded):
    return embedded.grounder


@pytest.mark.parametrize(
    ("command", "parts", "ordered"),
    [
        ("Survey the warship, then find the glider near the coral reef", ["warship", "glider near"], True),
        ("survey the warship and then the reef", ["warship", "reef"], True),
        ("first survey the warship; then the reef", ["warship", "reef"], True),
        ("survey the warship, after that find the glider", ["warship", "glider"], True),
        ("Survey the warship and, after that, find the glider", ["warship", "glider"], True),
        ("survey the warship followed by the reef", ["warship", "reef"], True),
        ("survey the warship before you find the glider", ["warship", "glider"], True),
        ("find the glider near the reef after surveying the warship", ["warship", "glider near"], True),
        ("Before you find the glider, survey the warship", ["warship", "glider"], True),
        ("After surveying the warship, find the glider", ["warship", "glider"], True),
        ("survey the warship, find the glider", ["warship", "glider"], True),  # a list of commands, read in order
        ("find the warship and the glider", ["warship", "glider"], False),
        ("survey both the warship and the glider", ["warship", "glider"], False),
        ("survey the warship as well as the reef", ["warship", "reef"], False),
        ("Survey the warship, the reef and the glider", ["warship", "reef", "glider"], False),
        ("survey the warship and the reef, then the glider", ["warship", "reef", "glider"], True),
    ],
)
def test_joining_words_give_the_parts_and_their_order(command, parts, ordered):
    found = split(command)
    assert len(found.parts) == len(parts) and found.ordered is ordered and not found.alternative
    assert all(word in part for word, part in zip(parts, found.parts)), found.parts


@pytest.mark.parametrize(
    "command",
    [
        "Search the aborted warship",
        "near the reef, find the glider",  # a reference before its object
        "find the glider, which lies near the reef",  # a description after it
        "the glider, sunken near the reef",  # a participle describes it too
        "find the glider, lying near the reef",
        "the warship — go survey it",  # a pronoun
        "close to the reef there should be a glider, inspect it",
        "find the glider between the reef and the wreck",  # "between" keeps its "and"
        "look for the destroyer that sank",
    ],
)
def test_one_command_stays_one_part(command):
    assert split(command).parts == (command,)
    assert split_goals(command).parts[0].text == command


@pytest.mark.parametrize(
    ("command", "targets", "ordered"),
    [
        ("Survey the warship, then find the glider near the coral reef", ["warship", "glider"], True),
        ("find the glider near the reef after surveying the shipwreck", ["warship", "glider"], True),
        ("photograph the reef and the frigate", ["coral_reef", "warship"], False),
        ("Survey the wreck, photograph the reef and then find the glider", ["warship", "coral_reef", "glider"], True),
        ("survey the warship, then look around the reef", ["warship", "coral_reef"], True),
    ],
)
def test_each_part_is_grounded(grounder, command, targets, ordered):
    goals = ground_goals(command, grounder)
    assert [g.target for g in goals.parts] == targets and goals.ordered is ordered and goals.compound
    first = ground_goals("Survey the warship, then find the glider near the coral reef", grounder).parts[1]
    assert first.grounding is not None and first.grounding.reference == "coral_reef"


def test_a_single_command_is_grounded_as_written(grounder):
    goals = ground_goals("Search the glider near the coral reef", grounder)
    assert not goals.compound and goals.parts[0].grounding == grounder.ground("Search the glider near the coral reef")


@pytest.mark.parametrize(
    ("command", "fragment"),
    [
        ("find the warship then the airplane", "part 2 of 2 of the command"),
        ("find the warship then the airplane", "its object 'airplane': 'airplane' is closest to 'airplane'"),
        ("survey the warship or the glider", "joins its targets with 'or'"),
        ("survey either the wreck or the reef", "joins its targets with 'or'"),
        ("find the warship and the frigate", "'find the warship' and 'the frigate' both name the warship"),
        ("find the glider near the reef and the glider by the wreck", "both name the glider"),
        ("survey the warship, then find my keys", "part 2 of 2"),
        ("Survey the warship, then find the glider near the airplane", "its reference 'airplane'"),
    ],
)
def test_a_compound_command_is_refused_whole(grounder, command, fragment):
    with pytest.raises(UngroundableCommand) as err:
        ground_goals(command, grounder)
    assert fragment in str(err.value)


def test_alternatives_are_refused_without_a_model():
    with pytest.raises(UngroundableCommand, match="'or'"):
        split_goals("find the warship or the glider")


def test_the_cli_shows_the_parts(capsys):
    assert main(["ground", "Survey the warship, then find the glider near the coral reef", "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert shown["ordered"] is True
    assert [(p["part"], p["target"]) for p in shown["parts"]] == [
        ("Survey the warship", "warship"),
        ("find the glider near the coral reef", "glider"),
    ]
    assert shown["parts"][1]["reference"] == "coral_reef"
    assert main(["ground", "survey the warship or the glider"]) == 2
    assert "'or'" in capsys.readouterr().err
