"""The embedded planner on the paper's missions, paraphrases, unknown targets, the map's places and the prior."""

from __future__ import annotations

import dataclasses

import pytest

from oceanplan.errors import InputError
from oceanplan.llm.grounding import UngroundableCommand
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.map.belief import DEPTH_TRENDS, LANDSCAPE_KINDS
from oceanplan.map.places import Place
from oceanplan.task.places import with_places
from oceanplan.types import Observation as Obs
from oceanplan.types import PlanStep
from oceanplan.types import SceneDescription as Scene

EMPTY = SemanticMap()


def steps(plan):
    return [str(s) for s in plan.steps]


def test_mission1_phase5_is_the_papers_task_and_plan(embedded, session):
    h = embedded.plan("Search the aborted warship", Scene((Obs("warship", "center-far", 0.9),)), EMPTY)
    assert h.text == "Directly survey the warship"
    assert h.target == "warship"
    assert h.s_init == "(not (approached warship)) (detected warship) (not (reported warship))"
    assert h.s_goal == "(reported warship)"
    assert session.solve(h.task).steps == (
        PlanStep("approach", ("warship",)),
        PlanStep("capture", ("warship",)),
        PlanStep("report", ("warship",)),
    )


def test_close_target_is_already_approached(embedded, session):
    h = embedded.plan("inspect the shipwreck", Scene((Obs("warship", "close"),)), EMPTY)
    assert h.s_init == "(approached warship) (detected warship) (not (reported warship))"
    assert steps(session.solve(h.task)) == ["capture(warship)", "report(warship)"]


@pytest.mark.parametrize(
    ("command", "target", "reference"),
    [
        ("Search the aborted warship", "warship", None),
        ("inspect the shipwreck", "warship", None),
        ("survey the sunken vessel", "warship", None),
        ("locate the frigate", "warship", None),
        ("find the underwater glider close to the reef", "glider", "coral_reef"),
        ("Search the glider near coral reef", "glider", "coral_reef"),
        ("look for coral", "coral_reef", None),
        ("photograph the corals beside the wreck", "coral_reef", "warship"),
    ],
)
def test_paraphrases_and_synonyms_ground(embedded, command, target, reference):
    g = embedded.ground(command)
    assert (g.target, g.reference) == (target, reference)


@pytest.mark.parametrize(
    ("command", "fragment"),
    [
        ("find the submarine", "'submarine' is closest to 'submarine'"),
        ("bake a cake", "cannot ground the command 'bake a cake'"),
        ("find my keys", "'keys' matches no target and no known thing"),
        ("!!!", "has no words to ground"),
    ],
)
def test_unknown_targets_are_reported(embedded, command, fragment):
    with pytest.raises(UngroundableCommand) as err:
        embedded.plan(command, Scene(), EMPTY)
    assert fragment in str(err.value)
    assert err.value.exit_code == 2


def _place(name: str, text: str, score: float, kind: str = "frontier") -> Place:
    return Place(name, 100.0, 100.0, kind, 2500.0, 0.1, 80.0, 45.0, text, score)


PLACES = (
    _place("region_4_2", "an unexplored narrow canyon on deepening seabed about 80 m north-east, 2 ha", 3.0),
    _place("region_1_1", "an unexplored bright plain about 60 m west, 1 ha", 1.0),
)


@pytest.mark.parametrize(
    ("command", "best", "worst"),
    [
        ("Search the aborted warship", "narrow canyon", "bright plain"),
        ("look for coral", "bright plain", "narrow canyon"),
        ("Search the glider near coral reef", "bright plain", "narrow canyon"),
    ],
)
def test_the_knowledge_prior_weighs_the_landscapes_the_hints_point_to(embedded, command, best, worst):
    classes = (*LANDSCAPE_KINDS, *DEPTH_TRENDS)
    w = embedded.prior_weights(command, classes)
    assert set(w) == set(classes) and max(w.values()) == pytest.approx(1.0)
    assert w[best] > 2 * w[worst]


def test_the_wreck_prior_favours_deepening_seabed(embedded):
    w = embedded.prior_weights("Search the aborted warship", DEPTH_TRENDS)
    assert w["deeper seabed"] > w["shallower seabed"]


def test_the_best_place_is_searched_through_navigate_then_sense(embedded, session, auv_problem):
    m = EMPTY.update(Scene(), PLACES)
    h = embedded.plan("Search the aborted warship", Scene(), m)
    assert h.area == "region_4_2"
    assert h.text.startswith("Search an unexplored narrow canyon on deepening seabed about 80 m north-east")
    assert "canyons" in h.text  # the hint the place's description matches
    assert h.s_goal == "(explored region_4_2) (detected warship)"
    problem = with_places(auv_problem, [p.name for p in PLACES])
    assert steps(session.solve(h.task, base=problem)) == [
        "navigate(ecomapper, region_4_2)",
        "sense(ecomapper, warship)",
    ]
    assert sum(p for _, p in h.scores) == pytest.approx(1.0)
    assert h.scores[0][0].startswith("region_4_2")


def test_the_hint_is_matched_against_the_places_words_not_its_distance(embedded, monkeypatch):
    """A place's text changes every phase (distance, probability); its words recur, so the encoder has them
    cached: the match, and so the hint quoted, depend on the words only."""
    words = "an unexplored narrow canyon on deepening seabed"
    asked: list[list[str]] = []
    similarity = embedded.encoder.similarity
    monkeypatch.setattr(embedded.encoder, "similarity", lambda a, b: asked.append(list(a)) or similarity(a, b))
    near, far = (
        dataclasses.replace(PLACES[0], words=words, text=f"{words} about {d} m north-east, 2 ha, {pc} %")
        for d, pc in ((80, 12), (310, 3.4))
    )
    first, second = (
        embedded.plan("Search the aborted warship", Scene(), EMPTY.update(Scene(), (p,))) for p in (near, far)
    )
    assert [words] in asked and not any(p.text in subjects for p in (near, far) for subjects in asked)
    assert first.text.split(": ", 1)[1] == second.text.split(": ", 1)[1] and "canyons" in first.text
    assert first.explanation.split("(match ")[1] == second.explanation.split("(match ")[1]


def test_explored_places_are_not_chosen_again(embedded):
    m = EMPTY.update(Scene(), PLACES, explored=["region_4_2"])
    h = embedded.plan("Search the aborted warship", Scene(), m)
    assert h.area == "region_1_1" and "(explored region_4_2)" in h.s_init


def test_a_target_class_seen_away_from_the_reference_is_the_other_one(embedded):
    m = EMPTY.update(Scene((Obs("warship", "right-far"), Obs("glider", "right-far"))), PLACES)
    seen = Scene((Obs("warship", "right-far"), Obs("glider", "right-far")))
    h = embedded.plan("Search the glider near coral reef", seen, m)
    assert "for the other glider near the coral reef" in h.text
    assert "A glider is near the warship on the right (phase 1)" in str(m)


def test_a_place_behind_an_object_close_by_is_passed_over(embedded):
    """Beside the reef it has just approached, the glider is looked for elsewhere than through the reef: a
    navigate into it would hit it. The reef is close in the view looking north (ENU 90 deg); the best place
    lies north-east (compass 45 deg), the next one west."""
    west = Place("region_0_1", 0.0, 100.0, "frontier", 2500.0, 0.1, 60.0, 270.0, "an unexplored bright plain", 1.0)
    m = EMPTY.update(Scene(), (PLACES[0], west))
    at_reef = Scene((Obs("coral_reef", "close", heading_deg=90.0),), heading_deg=90.0)
    assert embedded.plan("Search the glider near coral reef", at_reef, m).area == "region_0_1"
    elsewhere = Scene((Obs("coral_reef", "close", heading_deg=-90.0),), heading_deg=90.0)  # seen close to the south
    assert embedded.plan("Search the glider near coral reef", elsewhere, m).area == "region_4_2"


def test_no_place_to_search_is_a_clear_error(embedded):
    with pytest.raises(InputError, match="no place to search"):
        embedded.plan("Search the aborted warship", Scene(), EMPTY)


def test_a_reference_in_view_is_approached_first(embedded, session):
    h = embedded.plan("Search the glider near coral reef", Scene((Obs("coral_reef", "left-far"),)), EMPTY)
    assert h.text == "Approach the coral reef on the left to look for the glider near it"
    assert h.s_goal == "(approached coral_reef)"
    assert steps(session.solve(h.task)) == ["approach(coral_reef)"]


def test_beside_a_close_reference_any_target_in_view_is_near_it(embedded):
    scene = Scene((Obs("coral_reef", "close"), Obs("glider", "left-far")))
    h = embedded.plan("Search the glider near coral reef", scene, EMPTY)
    assert h.text == "Directly survey the glider"


def test_a_target_seen_before_is_searched_for_where_it_was_seen_a_few_times(embedded):
    """A compound command's later target, seen while the mission searched for an earlier one, is looked for
    where the map saw it; with a reference, where the reference was seen (another glider may be the decoy)."""
    from oceanplan.llm.embedded import MAX_RETURNS

    best = _place("region_31_1", "an unexplored narrow canyon", 1.0)
    seen = Place("region_31_9", 0.0, 0.0, "sighting", 2500.0, 0.01, 80.0, 45.0, "the warship seen", 0.01, "warship")
    m = EMPTY.update(Scene(), (best, seen))
    areas = [embedded.plan("survey the warship", Scene(), m).area for _ in range(MAX_RETURNS + 1)]
    assert areas == ["region_31_9"] * MAX_RETURNS + ["region_31_1"]  # then it is given up
    here = dataclasses.replace(seen, name="region_31_8", distance_m=5.0)
    assert embedded.plan("survey the warship", Scene(), EMPTY.update(Scene(), (best, here))).area == "region_31_1"
    glider = dataclasses.replace(seen, name="region_31_7", label="glider")
    reef = dataclasses.replace(seen, name="region_31_6", label="coral_reef")
    command = "find the glider near the coral reef"
    assert embedded.plan(command, Scene(), EMPTY.update(Scene(), (best, glider))).area == "region_31_1"
    assert embedded.plan(command, Scene(), EMPTY.update(Scene(), (best, glider, reef))).area == "region_31_6"
