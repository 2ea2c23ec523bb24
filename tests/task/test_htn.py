"""The AUV HTN model, its STRIPS encoding, and agreement with aries."""

from __future__ import annotations

import itertools

import pytest

from oceanplan.task.engines import ENGINES
from oceanplan.task.htn import auv_htn
from oceanplan.task.htn_encoding import HTNEncoding, stack_depth
from oceanplan.task.problem import rescue_task, with_task
from oceanplan.task.refinement import decomposition
from oceanplan.task.session import PlanningSession
from oceanplan.task.statetext import parse_task

STATES = [
    "",
    "(detected warship)",
    "(detected warship) (approached warship)",
    "(detected warship) (approached warship) (captured warship)",
    "(explored left) (explored right)",
    "(detected glider) (explored front)",
]
GOALS = [
    "(reported warship)",
    "(reported glider)",
    "(detected coral_reef)",
    "(explored left)",
    "(reported warship) (reported glider)",
    "(approached coral_reef)",
    "(explored left) (detected warship)",
]


@pytest.mark.parametrize(("init", "goal"), list(itertools.product(STATES, GOALS)))
def test_encoded_plans_are_refinements_of_the_htn(auv_problem, init, goal):
    task = parse_task(init, goal, auv_problem)
    flat = with_task(auv_problem, task)
    with PlanningSession(auv_problem, "pyperplan", htn=True) as session:
        plan = session.solve(task)
    assert plan.methods, "an HTN plan records its decomposition"
    assert decomposition(auv_htn(flat), flat, plan.steps) is not None


def test_flag_two_state_decomposes_into_rescue(auv_problem):
    task = rescue_task(parse_task("(explored front) (navigated ecomapper)", "(reported warship)", auv_problem).s_init)
    with PlanningSession(auv_problem, "pyperplan", htn=True) as session:
        plan = session.solve(task)
    assert [str(s) for s in plan.steps] == ["rescue(ecomapper)"]
    assert plan.methods == ("recover_rescue(ecomapper)",)


def test_stack_depth_is_computed_from_the_hierarchy(auv_problem):
    flat = with_task(auv_problem, parse_task("", "(reported warship)", auv_problem))
    # mission → [search, survey]; search → [explore, sense]; explore → [navigate]: 3 slots at most.
    assert stack_depth(auv_htn(flat)) == 3
    names = {a.name for a in HTNEncoding(auv_htn(flat)).problem.actions}
    assert {"navigate_s1", "navigate_s3", "method_mission_search_s1", "method_survey_full_s1"} <= names
    assert "method_survey_full_s2" not in names, "three subtasks pushed from slot 2 would need a fourth slot"


@pytest.mark.skipif(not ENGINES["aries"].available(), reason="up-aries not installed (pip install 'oceanplan[aries]')")
@pytest.mark.parametrize(
    ("init", "goal"),
    [
        ("", "(reported warship)"),
        ("(detected warship)", "(reported warship)"),
        ("(detected glider) (approached glider)", "(reported glider)"),
    ],
)
def test_aries_agrees_with_the_encoding(auv_problem, init, goal):
    task = parse_task(init, goal, auv_problem)
    flat = with_task(auv_problem, task)
    with (
        PlanningSession(auv_problem, "aries", htn=True) as native,
        PlanningSession(auv_problem, "pyperplan", htn=True) as encoded,
    ):
        ours, theirs = encoded.solve(task), native.solve(task)
    assert decomposition(auv_htn(flat), flat, theirs.steps) is not None
    assert [s.action for s in ours.steps] == [s.action for s in theirs.steps]


def test_searching_a_named_place_senses_there_not_at_another_area(auv_problem):
    task = parse_task("", "(explored left) (detected warship)", auv_problem)
    with PlanningSession(auv_problem, "pyperplan", htn=True) as session:
        plan = session.solve(task)
    assert [str(s) for s in plan.steps] == ["navigate(ecomapper, left)", "sense(ecomapper, warship)"]
    assert plan.methods[0] == "look_explore(warship, left, ecomapper)"


@pytest.mark.parametrize(
    ("init", "targets"),
    [
        ("", ("warship", "glider")),
        ("", ("glider", "warship")),
        ("(detected glider)", ("warship", "glider")),  # the order holds though the second is in view
        ("(explored left)", ("coral_reef", "warship", "glider")),
    ],
)
def test_a_compound_goal_is_one_mission_per_target_in_its_order(auv_problem, init, targets):
    goal = " ".join(f"(reported {t})" for t in targets)
    task = parse_task(init, goal, auv_problem)
    flat = with_task(auv_problem, task)
    with PlanningSession(auv_problem, "pyperplan", htn=True) as session:
        plan = session.solve(task)  # validated against the flat problem
    assert decomposition(auv_htn(flat), flat, plan.steps) is not None
    assert [s.args[0] for s in plan.steps if s.action == "report"] == list(targets)
    assert [m for m in plan.methods if m.startswith("mission_")] == [
        f"mission_{'survey' if f'(detected {t})' in init else 'search'}({t})" for t in targets
    ]
