"""The agenda of a compound command: which goal a phase pursues, when each is done, and the outline that
plans the whole command as one HTN task network."""

from __future__ import annotations

import pytest

from oceanplan.llm.goals import Command, Goal
from oceanplan.llm.grounding import Grounding
from oceanplan.llm.heuristic import Heuristic
from oceanplan.mission.agenda import Agenda, outline
from oceanplan.task.session import PlanningSession
from oceanplan.types import Literal, PlanningTask

WARSHIP = Goal("survey the warship", Grounding("survey the warship", "warship", "warship", 1.0))
GLIDER = Goal("find the glider", Grounding("find the glider", "glider", "glider", 1.0))


def heuristic(target: str, predicate: str) -> Heuristic:
    """A heuristic whose goal is `predicate`: reported (in view), approached (its reference in view), detected."""
    return Heuristic(f"{predicate} {target}", target, PlanningTask((), (Literal(predicate, (target,)),)))


def test_an_ordered_command_keeps_its_order_whatever_is_in_view():
    agenda = Agenda(Command("survey the warship, then find the glider", (WARSHIP, GLIDER), ordered=True))
    seen = {"warship": "detected", "glider": "reported"}  # the glider is in view, the warship is not
    choice = agenda.choose(lambda g: heuristic(g.target, seen[g.target]))
    assert choice.goal is WARSHIP and choice.why == "the command's order"
    assert agenda.start(10.0) and not agenda.start(20.0)
    assert agenda.others("warship") == ("glider",)
    assert agenda.update({Literal("reported", ("glider",))}, 30.0)[0].goal is GLIDER  # reported on the way
    assert [p.goal for p in agenda.open] == [WARSHIP] and agenda.others("warship") == ()
    assert agenda.update({Literal("reported", ("warship",))}, 40.0)[0].reported_s == 40.0
    assert agenda.open == []


def test_the_next_goal_is_the_current_one_once_a_goal_is_reported():
    agenda = Agenda(Command("survey the warship, then find the glider", (WARSHIP, GLIDER), ordered=True))
    agenda.choose(lambda g: heuristic(g.target, "reported"))
    agenda.update({Literal("reported", ("warship",))}, 50.0)
    assert agenda.current.goal is GLIDER  # the next phase's places are ranked by the glider's prior
    assert agenda.outline() == PlanningTask((), (Literal("reported", ("glider",)),))


@pytest.mark.parametrize(
    ("seen", "chosen", "why"),
    [
        ({"warship": "detected", "glider": "reported"}, GLIDER, "unordered: its target is in view"),
        ({"warship": "detected", "glider": "approached"}, GLIDER, "unordered: its reference is in view"),
        ({"warship": "reported", "glider": "reported"}, WARSHIP, "unordered: its target is in view"),  # a tie
        ({"warship": "detected", "glider": "detected"}, WARSHIP, "unordered: a search"),
    ],
)
def test_an_unordered_command_pursues_the_goal_the_heuristic_brings_nearest(seen, chosen, why):
    agenda = Agenda(Command("find the warship and the glider", (WARSHIP, GLIDER), ordered=False))
    choice = agenda.choose(lambda g: heuristic(g.target, seen[g.target]))
    assert (choice.goal, choice.why) == (chosen, why)
    assert choice.heuristic.target == chosen.target


def test_an_unordered_tie_keeps_the_goal_already_pursued():
    agenda = Agenda(Command("find the warship and the glider", (WARSHIP, GLIDER), ordered=False))
    agenda.choose(lambda g: heuristic(g.target, "reported" if g is GLIDER else "detected"))
    assert agenda.choose(lambda g: heuristic(g.target, "detected")).goal is GLIDER  # no back and forth
    assert agenda.outline().s_goal == (Literal("reported", ("glider",)), Literal("reported", ("warship",)))


def test_a_goal_named_by_no_model_takes_the_planners_target():
    agenda = Agenda(Command("survey the warship, then find the glider", (Goal("a"), Goal("b")), ordered=True))
    assert agenda.others("") == ("", "")
    agenda.choose(lambda g: heuristic("warship", "reported"))
    assert agenda.current.target == "warship" and agenda.others("warship") == ("",)


def test_the_outline_is_the_htn_network_of_the_whole_command(auv_problem):
    agenda = Agenda(Command("survey the warship, then find the glider", (WARSHIP, GLIDER), ordered=True))
    with PlanningSession(auv_problem, "pyperplan", htn=True) as session:
        event = outline(agenda, session, ("left", "right", "front", "back"))
        unnamed = Agenda(Command("a, then b", (Goal("a"), Goal("b")), ordered=True))
        assert "not known" in outline(unnamed, session, ("left",))["error"]
    assert event["goal"] == "(reported warship) (reported glider)" and event["ordered"] is True
    missions = [m for m in event["methods"] if m.startswith("mission_")]
    assert missions == ["mission_search(warship)", "mission_search(glider)"]
    assert [s for s in event["plan"] if s.startswith("report")] == ["report(warship)", "report(glider)"]
