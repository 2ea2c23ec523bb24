"""The embedded planner on the paper's missions, paraphrases, unknown targets and the semantic map."""

from __future__ import annotations

import pytest

from oceanplan.llm.grounding import UngroundableCommand
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.types import LandscapeDescriptor as Land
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
    assert session.solve(h.task).steps == (PlanStep("approach", ("warship",)), PlanStep("capture", ("warship",)),
                                           PlanStep("report", ("warship",)))


def test_close_target_is_already_approached(embedded, session):
    h = embedded.plan("inspect the shipwreck", Scene((Obs("warship", "close"),)), EMPTY)
    assert h.s_init == "(approached warship) (detected warship) (not (reported warship))"
    assert steps(session.solve(h.task)) == ["capture(warship)", "report(warship)"]


@pytest.mark.parametrize(("command", "target", "reference"), [
    ("Search the aborted warship", "warship", None),
    ("inspect the shipwreck", "warship", None),
    ("survey the sunken vessel", "warship", None),
    ("locate the frigate", "warship", None),
    ("find the underwater glider close to the reef", "glider", "coral_reef"),
    ("Search the glider near coral reef", "glider", "coral_reef"),
    ("look for coral", "coral_reef", None),
    ("photograph the corals beside the wreck", "coral_reef", "warship"),
])
def test_paraphrases_and_synonyms_ground(embedded, command, target, reference):
    g = embedded.ground(command)
    assert (g.target, g.reference) == (target, reference)


@pytest.mark.parametrize(("command", "fragment"), [
    ("find the submarine", "'submarine' is closest to 'submarine'"),
    ("bake a cake", "cannot ground the command 'bake a cake'"),
    ("find my keys", "known targets: warship, glider, coral reef"),
    ("!!!", "has no words to ground"),
])
def test_unknown_targets_are_reported(embedded, command, fragment):
    with pytest.raises(UngroundableCommand) as err:
        embedded.plan(command, Scene(), EMPTY)
    assert fragment in str(err.value)
    assert err.value.exit_code == 2


def test_bright_plain_steers_the_coral_search_and_plans_navigate_first(embedded, session):
    scene = Scene((), (Land("bright plain", "left"), Land("dark rocky hill", "right")))
    h = embedded.plan("look for coral", scene, EMPTY)
    assert h.text.startswith("Explore the bright plain on the left: coral reefs grow on bright shallow plains")
    assert h.area == "left" and h.scores[0][0] == "the bright plain on the left"
    assert h.s_goal == "(explored left) (detected coral_reef)"
    plan = steps(session.solve(h.task))
    assert plan[0] == "navigate(ecomapper, left)" and plan[-1] == "sense(ecomapper, coral_reef)"


def test_canyon_is_preferred_for_the_warship(embedded):
    scene = Scene((), (Land("bright plain", "left"), Land("narrow canyon", "right")))
    h = embedded.plan("Search the aborted warship", scene, EMPTY)
    assert h.area == "right" and "canyons" in h.explanation


def test_mission2_phase1_searches_elsewhere_for_the_other_glider(embedded):
    scene = Scene((Obs("warship", "right-far"), Obs("glider", "right-far")))
    m1 = EMPTY.update(scene)
    h = embedded.plan("Search the glider near coral reef", scene, m1)
    assert h.text == "Search the left area for the other glider near the coral reef"
    assert h.area == "left" and h.s_goal == "(explored left) (detected glider)"
    assert "A glider is near the warship on the right (phase 1)" in m1.relations()


def test_mission2_phase2_uses_the_xml_hint(embedded, session):
    m = EMPTY.update(Scene((Obs("warship", "right-far"), Obs("glider", "right-far"))), explored=["left"])
    scene = Scene((), (Land("bright plain", "front"), Land("dark rocky hill", "back")))
    h = embedded.plan("Search the glider near coral reef", scene, m.update(scene))
    assert h.area == "front"
    assert "ample sunlight" in h.text and "(explored left)" in h.s_init
    assert steps(session.solve(h.task))[0] == "navigate(ecomapper, front)"


def test_seen_related_object_steers_toward_its_area(embedded):
    h = embedded.plan("find the underwater glider", Scene((Obs("warship", "left-far"),)), EMPTY)
    assert h.area == "left" and "near wrecks" in h.text


def test_semantic_map_remembers_where_the_target_was_seen(embedded, session):
    m = EMPTY.update(Scene((Obs("warship", "right-far"), Obs("glider", "right-far"))), explored=["right"])
    h = embedded.plan("Survey the glider", Scene(), m)
    assert h.area == "right" and h.text.startswith("Return to the right area")
    assert "(explored right)" not in h.s_init  # the planner may navigate back there
    assert steps(session.solve(h.task))[0] == "navigate(ecomapper, right)"


def test_explored_areas_are_not_chosen_again(embedded):
    scene = Scene((), (Land("bright plain", "left"),))
    h = embedded.plan("look for coral", scene, EMPTY.update(Scene(), explored=["left", "front"]))
    assert h.area in ("right", "back") and "(explored left) (explored front)" in h.s_init


def test_probabilities_are_a_distribution(embedded):
    h = embedded.plan("look for coral", Scene((), (Land("bright plain", "left"),)), EMPTY)
    probs = [p for _, p in h.scores]
    assert abs(sum(probs) - 1.0) < 1e-6 and probs == sorted(probs, reverse=True)


def test_model_is_loaded_once_and_unknown_objects_are_tolerated(embedded, auv_problem, knowledge):
    from oceanplan.llm.embedded import EmbeddedPlanner

    again = EmbeddedPlanner(auv_problem, knowledge)
    assert again.encoder.process_id == embedded.encoder.process_id and again.load_s == embedded.load_s > 0
    h = again.plan("look for coral", Scene((Obs("rock", "left-far"),), (Land("bright plain", "right"),)), EMPTY)
    assert h.area == "right" and "the rock on the left" in dict(h.scores)


def test_a_remembered_canyon_behind_beats_the_plain_around(embedded, session):
    m = EMPTY.update(Scene(), explored=["back"])
    around = tuple(Land("bright plain", a) for a in ("left", "front", "right"))
    canyon = Land("narrow canyon", "back", distance_m=80.0, seen_phase=3)
    h = embedded.plan("Search the aborted warship", Scene((), (*around, canyon)), m)
    assert h.area == "back" and h.text.startswith("Head for the narrow canyon behind, 80 m away, seen in phase 3")
    assert "(explored back)" not in h.s_init  # going back across explored ground is allowed
    assert steps(session.solve(h.task))[0] == "navigate(ecomapper, back)"


def test_a_far_remembered_canyon_costs_more_than_a_near_one(embedded):
    far, near = Land("narrow canyon", "left", distance_m=250.0), Land("narrow canyon", "right", distance_m=60.0)
    h = embedded.plan("Search the aborted warship", Scene((), (far, near)), EMPTY)
    assert h.area == "right"
    assert dict(h.scores)["the narrow canyon on the left, 250 m away"] < dict(h.scores)[
        "the narrow canyon on the right, 60 m away"]


def test_a_heuristic_says_when_nothing_around_matches_the_knowledge(embedded):
    around = tuple(Land("bright plain", a) for a in ("left", "front", "right", "back"))
    h = embedded.plan("Search the aborted warship", Scene((), around), EMPTY)
    assert h.text == "Search the left area for the warship: nothing around is where a warship is likely to be"
    assert h.explanation.startswith("no knowledge hint favours")


def test_a_reference_in_view_is_approached_first(embedded, session):
    h = embedded.plan("Search the glider near coral reef", Scene((Obs("coral_reef", "left-far"),)), EMPTY)
    assert h.text == "Approach the coral reef on the left to look for the glider near it"
    assert h.s_goal == "(approached coral_reef)"
    assert steps(session.solve(h.task)) == ["approach(coral_reef)"]


def test_beside_a_close_reference_any_target_in_view_is_near_it(embedded):
    scene = Scene((Obs("coral_reef", "close"), Obs("glider", "left-far")))
    h = embedded.plan("Search the glider near coral reef", scene, EMPTY)
    assert h.text == "Directly survey the glider"


def test_an_earlier_sighting_is_placed_by_its_compass_heading(embedded):
    m = EMPTY.update(Scene((Obs("warship", "center-far", heading_deg=90.0),), heading_deg=90.0))
    h = embedded.plan("Survey the warship", Scene(heading_deg=0.0), m)  # turned right since: north is left
    assert h.area == "left" and h.text.startswith("Return to the left area")


def test_a_sighting_not_confirmed_after_one_look_back_is_dropped(embedded):
    m = EMPTY.update(Scene((Obs("warship", "right-far"),)))  # phase 1: seen (perhaps falsely)
    assert embedded.plan("Survey the warship", Scene(), m.update(Scene())).text.startswith("Return to")  # phase 2
    h = embedded.plan("Survey the warship", Scene(), m.update(Scene()).update(Scene()))  # phase 3: not again
    assert not h.text.startswith("Return to")


def test_a_close_reference_is_searched_alongside_not_driven_into(embedded, session):
    """Beside the reef it just approached, the glider is looked for on either side of it: a navigate
    into the reef ahead would hit it (Mission 2 seed 302 did). The far sighting that led there is the
    same reef, now close."""
    m = EMPTY.update(Scene((Obs("coral_reef", "center-far", heading_deg=0.0),), heading_deg=0.0))
    h = embedded.plan("Search the glider near coral reef", Scene((Obs("coral_reef", "close"),), heading_deg=0.0), m)
    scored = dict(h.scores)
    assert "the coral reef in front" not in scored
    assert {"the coral reef close in front, passing it on the left",
            "the coral reef close in front, passing it on the right"} <= set(scored)
    assert h.text.startswith("Search near the coral reef close in front, passing it on the left")
    assert steps(session.solve(h.task))[0] == "navigate(ecomapper, left)"
    # seen close in the left view too (seed 302's sweep): neither the left nor the front is a way past it
    left_view = EMPTY.update(Scene((Obs("coral_reef", "close", heading_deg=90.0),), heading_deg=0.0))
    h = embedded.plan("Search the glider near coral reef", Scene((Obs("coral_reef", "close"),), heading_deg=0.0),
                      left_view)
    assert h.area in ("right", "back")
    assert not any(c.startswith("the coral reef") and c.endswith(("on the left", "in front")) for c in dict(h.scores))
