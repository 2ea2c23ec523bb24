"""Grounding refuses rather than guesses: the head noun decides, attributes only support it."""

from __future__ import annotations

import pytest

from oceanplan.config import LLMConfig
from oceanplan.errors import InputError
from oceanplan.llm.__main__ import main
from oceanplan.llm.grounding import Grounder, UngroundableCommand
from oceanplan.llm.knowledge import parse_knowledge


@pytest.fixture(scope="module")
def grounder(embedded):
    return embedded.grounder


@pytest.mark.parametrize(
    ("command", "target", "reference"),
    [
        ("Search the aborted warship", "warship", None),  # the shipped missions
        ("Search the glider near the coral reef", "glider", "coral_reef"),
        ("look for the sunken ship", "warship", None),  # paraphrases and synonyms
        ("find the wrecked battleship", "warship", None),
        ("locate the underwater glider", "glider", None),
        ("survey the shipwreck", "warship", None),
        ("locate the frigate", "warship", None),
        ("look for the destroyer that sank", "warship", None),
        ("report the position of the lost ship", "warship", None),
        ("investigate the remains of the warship", "warship", None),
        ("Please survey the old wreck lying on the seabed", "warship", None),
        ("check on the robotic glider", "glider", None),
        ("photograph the gliders", "glider", None),
        ("look for the atoll", "coral_reef", None),
        ("inspect the coral colony", "coral_reef", None),  # a head the model does not know, named by "coral"
        ("photograph the reef system", "coral_reef", None),
        ("take pictures of the reef", "coral_reef", None),
        ("near the reef, find the glider", "glider", "coral_reef"),  # other word orders
        ("the warship — go survey it", "warship", None),
        ("Near the shipwreck, search for the underwater glider", "glider", "warship"),
        ("close to the reef there should be a glider, inspect it", "glider", "coral_reef"),
        ("photograph the corals beside the wreck", "coral_reef", "warship"),
        ("search the area near the reef for the glider", "glider", "coral_reef"),
        ("look around the wreck", "warship", None),
    ],
)
def test_accepted_commands(grounder, command, target, reference):
    g = grounder.ground(command)
    assert (g.target, g.reference) == (target, reference)
    assert g.score >= grounder.threshold and not g.typed


@pytest.mark.parametrize(
    ("command", "typed", "read_as", "target"),
    [
        ("find the warshp", "warshp", "warship", "warship"),
        ("search the glidr near the reef", "glidr", "glider", "glider"),
        ("Find the battleshp", "battleshp", "battleship", "warship"),
        ("inspect the vessle", "vessle", "vessel", "warship"),
    ],
)
def test_a_misspelt_head_is_read_as_the_name_it_is_spelled_like(grounder, command, typed, read_as, target):
    g = grounder.ground(command)
    assert (g.target, g.typed, g.span) == (target, typed, read_as)
    assert f"(typed {typed!r})" in str(g)


@pytest.mark.parametrize(
    ("command", "fragment"),
    [
        # a non-target head, with attributes that match a target ("sunken" is 0.82 from "sunken ship")
        ("Find the sunken airplane", "'airplane' is closest to 'airplane' (1.00), which is not a target"),
        ("look for the sunken submarine", "'submarine' is closest to 'submarine'"),
        ("find the naval mine", "'mine' is closest to 'mine'"),
        ("a whale", "'whale' is closest to 'whale'"),
        ("find the dead whale near the wreck", "'whale' is closest to 'whale'"),
        ("find the warship's anchor", "its object 'anchor': 'anchor' is closest to 'anchor'"),
        ("find the ship's bell", "its object 'bell': 'bell' matches no target"),  # the possessor is no head
        ("the airplane, sunken near the reef", "'airplane' is closest to 'airplane'"),
        ("find the airplane sunken by the reef", "its object 'airplane sunken': 'airplane' is closest to 'airplane'"),
        ("find the wreck of the airplane", "'airplane' is closest to 'airplane'"),
        # a target head made a non-target's by its modifier
        ("find the airplane wreck", "'airplane wreck' is closer to 'airplane' (0.76), which is not a target"),
        # unknown things, at sea and nowhere
        ("the oil rig", "'rig' is closest to 'oil rig'"),
        ("find the sunken car", "'car' is closest to 'car'"),
        ("find the sunken statue", "'statue' matches no target and no known thing"),
        ("the purple elephant", "'elephant' is closest to 'whale'"),
        ("find the sunken elephant", "'elephant' is closest to 'whale'"),
        ("my keys", "'keys' matches no target and no known thing"),
        ("find the sunken", "'sunken' describes a target but names no object"),
        ("find something sunken", "'something' matches no target"),
        ("survey the area", "names no object to look for"),
        # near-ties
        ("find the sailboat", "'sailboat' is ambiguous: the warship (0.64) and the glider (0.62)"),
        ("find the titanic", "'titanic' is within 0.05 of 'submarine' (0.62), which is not a target"),
        # references are judged alike: they say which object is meant
        ("find the glider near the pipeline", "its reference 'pipeline' (after 'near'): 'pipeline' is closest"),
        ("find the glider near the sunken airplane", "its reference 'sunken airplane' (after 'near')"),
        ("find the glider near the canyon", "'canyon' matches no target and no known thing"),
        # a misspelt non-target stays a non-target
        ("find the submarin", "'submarine' is closest to 'submarine'"),
    ],
)
def test_refused_commands(grounder, command, fragment):
    with pytest.raises(UngroundableCommand) as err:
        grounder.ground(command)
    message = str(err.value)
    assert fragment in message and isinstance(err.value, InputError) and err.value.exit_code == 2
    assert "the closest known targets: " in message or "known targets: warship, glider, coral reef" in message


def test_the_message_names_the_closest_known_targets(grounder):
    with pytest.raises(UngroundableCommand) as err:
        grounder.ground("Find the sunken airplane")
    assert str(err.value) == (
        "llm: cannot ground the command 'Find the sunken airplane': its object 'sunken airplane': 'airplane' is "
        "closest to 'airplane' (1.00), which is not a target; the closest known targets: glider (0.49), "
        "warship (0.46), coral reef (0.25)"
    )


def test_attributes_support_the_head_but_never_pick_the_target(grounder):
    g = grounder.ground("Search the aborted warship")
    assert (g.span, round(g.score, 2), g.runner_up) == ("aborted warship", 1.0, "submarine")
    assert str(g) == "grounded 'aborted warship' as warship (1.00)"
    assert grounder.ground("find the sunken glider").target == "glider"  # "sunken" alone is 0.82 from a warship
    assert grounder.ground("Search the aborted warship") is g  # cached per command


def test_the_margin_is_the_configured_one(embedded, grounder):
    assert grounder.margin == LLMConfig().ground_margin == 0.05
    guessing = Grounder(embedded.encoder, embedded.knowledge, grounder.threshold, margin=0.0)
    assert guessing.ground("find the sailboat").target == "warship"  # what the margin refuses


TWO_WRECKS = parse_knowledge(
    """<marine_knowledge>
      <target name="warship"><synonym>wreck</synonym></target>
      <target name="liner" label="ocean liner"><synonym>wreck</synonym></target>
      <target name="glider"/>
      <other>whale</other>
    </marine_knowledge>"""
)


@pytest.mark.parametrize(
    ("command", "fragment"),
    [
        ("find the wreck", "its object 'wreck': 'wreck' is ambiguous: the warship (1.00) and the ocean liner (1.00)"),
        ("find the glider near the wreck", "its reference 'wreck' (after 'near'): 'wreck' is ambiguous"),
    ],
)
def test_two_targets_tied_for_the_head_are_ambiguous(embedded, command, fragment):
    grounder = Grounder(embedded.encoder, TWO_WRECKS, 0.55)
    with pytest.raises(UngroundableCommand, match="say which one") as err:
        grounder.ground(command)
    assert fragment in str(err.value)
    assert grounder.ground("find the ocean liner").target == "liner"


def test_the_cli_refuses_the_sunken_airplane_with_exit_2(capsys):
    assert main(["ground", "Find the sunken airplane", "--json"]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and "Traceback" not in captured.err
    assert captured.err.startswith("error: llm: cannot ground the command 'Find the sunken airplane': ")
    assert "'airplane' is closest to 'airplane'" in captured.err
    assert "the closest known targets: glider (0.49), warship (0.46), coral reef (0.25)" in captured.err


def test_one_target_and_no_others_still_ground_and_refuse(embedded):
    grounder = Grounder(
        embedded.encoder, parse_knowledge("<marine_knowledge><target name='glider'/></marine_knowledge>"), 0.55
    )
    g = grounder.ground("find the glider")
    assert (g.target, g.runner_up) == ("glider", "")
    with pytest.raises(UngroundableCommand, match="'keys' matches no target and no known thing"):
        grounder.ground("find my keys")
