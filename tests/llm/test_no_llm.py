"""The no-LLM ablation: survey when the target is in view, a random unexplored direction otherwise."""

from __future__ import annotations

import pytest

from oceanplan.config import LLMConfig
from oceanplan.llm.grounding import UngroundableCommand
from oceanplan.llm.planner import make_planner
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.map.places import Place
from oceanplan.types import Observation, SceneDescription

AROUND = tuple(
    Place(f"region_{i}_0", 25.0 + 50 * i, 25.0, "direction", 2500.0, 0.0, 36.0, 0.0, f"the area {words}")
    for i, words in enumerate(("ahead", "to the left", "to the right", "behind"))
)
MAP = SemanticMap(places=AROUND)


@pytest.fixture
def planner():
    return make_planner(LLMConfig(backend="no-llm", seed=3))


def test_target_in_view_is_surveyed(planner):
    scene = SceneDescription((Observation("warship", "center-far"),))
    h = planner.plan("Search the aborted warship", scene, SemanticMap())
    assert (h.target, h.s_goal) == ("warship", "(reported warship)")


def test_directions_are_random_among_unexplored_places(planner):
    explored = SemanticMap(explored=frozenset({"region_3_0", "region_1_0"}), places=AROUND)
    areas = {planner.plan("Search the aborted warship", SceneDescription(), explored).area for _ in range(40)}
    assert areas == {"region_0_0", "region_2_0"}
    h = planner.plan("Search the aborted warship", SceneDescription(), explored)
    assert h.s_goal == f"(explored {h.area}) (detected warship)" and h.text.endswith("(random direction)")
    assert planner.prior_weights("Search the aborted warship", ("narrow canyon",)) == {}  # no knowledge


def test_only_exact_names_ground(planner):
    assert planner.plan("find the glider", SceneDescription(), MAP).target == "glider"
    with pytest.raises(UngroundableCommand):
        planner.plan("look for the underwater drone", SceneDescription(), MAP)


def test_a_target_is_surveyed_only_beside_the_object_the_command_names(planner):
    """Mission 2's decoy: a glider by the warship is not 'the glider near coral reef'."""
    command = "Search the glider near coral reef"
    by_wreck = SceneDescription(
        (Observation("glider", "left-far"), Observation("warship", "left-far"), Observation("coral_reef", "right-far"))
    )
    assert not planner.plan(command, by_wreck, MAP).text.startswith("Survey")
    by_reef = SceneDescription((Observation("glider", "right-far"), Observation("coral_reef", "right-far")))
    h = planner.plan(command, by_reef, SemanticMap())
    assert h.text == "Survey the glider near the coral reef in view" and h.reference == "coral_reef"
    at_reef = SceneDescription((Observation("glider", "left-far"), Observation("coral_reef", "close")))
    assert planner.plan(command, at_reef, SemanticMap()).s_goal == "(reported glider)"
