"""The planning session: the paper's plans, flag-2 rescue, fast in-place re-solves, validation."""

from __future__ import annotations

import pytest

from oceanplan.errors import InvalidPlanError, NoPlanError
from oceanplan.task.problem import rescue_task, state_of
from oceanplan.task.session import PlanningSession
from oceanplan.task.statetext import parse_task
from oceanplan.types import Literal

PAPER_PLAN = ["approach(warship)", "capture(warship)", "report(warship)"]


@pytest.mark.parametrize("htn", [False, True])
def test_mission1_phase5_gives_exactly_the_papers_plan(auv_problem, htn):
    task = parse_task(
        "(not (approached warship)) (detected warship) (not (reported warship))", "(reported warship)", auv_problem
    )
    with PlanningSession(auv_problem, htn=htn) as session:
        plan = session.solve(task)
    assert [str(s) for s in plan.steps] == PAPER_PLAN
    assert plan.valid


def test_undetected_target_is_explored_then_sensed_first(auv_problem):
    with PlanningSession(auv_problem) as session:
        plan = session.solve(parse_task("", "(reported warship)", auv_problem))
    assert [s.action for s in plan.steps] == ["navigate", "sense", "approach", "capture", "report"]


@pytest.mark.parametrize("htn", [False, True])
def test_flag_two_rewrite_yields_rescue(auv_problem, htn):
    with PlanningSession(auv_problem, htn=htn) as session:
        session.solve(parse_task("", "(reported warship)", auv_problem))
        state = parse_task("(navigated ecomapper) (explored front)", "(reported warship)", auv_problem).s_init
        plan = session.solve(rescue_task(state))
    assert [str(s) for s in plan.steps] == ["rescue(ecomapper)"]


def test_state_changes_are_applied_in_place(auv_problem):
    goal = "(reported warship)"
    with PlanningSession(auv_problem) as session:
        first = session.solve(parse_task("(detected warship)", goal, auv_problem))
        prepared = session._prepared
        later = session.solve(parse_task("(detected warship) (approached warship)", goal, auv_problem))
        back = session.solve(parse_task("(detected warship)", goal, auv_problem))
        assert session._prepared is prepared, "a state change must not recompile"
    assert [str(s) for s in later.steps] == PAPER_PLAN[1:]
    assert first.steps == back.steps
    assert later.timings.compile_s < first.timings.compile_s


def test_goal_change_recompiles(auv_problem):
    with PlanningSession(auv_problem) as session:
        session.solve(parse_task("(detected warship)", "(reported warship)", auv_problem))
        plan = session.solve(parse_task("(detected glider)", "(reported glider)", auv_problem))
    assert [str(s) for s in plan.steps] == ["approach(glider)", "capture(glider)", "report(glider)"]
    assert state_of(session._original) == (Literal("detected", ("glider",)),)


def test_unreachable_goal_is_no_plan(auv_problem):
    task = parse_task("(replanned)", "(reported warship)", auv_problem)
    with PlanningSession(auv_problem) as session, pytest.raises(NoPlanError) as err:
        session.solve(task)
    assert not err.value.proven  # pyperplan never proves unsolvability


def test_an_invalid_plan_is_an_error_never_a_result(auv_problem, monkeypatch):
    with PlanningSession(auv_problem) as session:
        good = session.solve(parse_task("", "(reported warship)", auv_problem))
        assert good.valid
        engine = session._engine
        real = engine.solve

        def drop_first_step(problem):
            result = real(problem)
            result.plan._actions = result.plan.actions[1:]
            return result

        monkeypatch.setattr(engine, "solve", drop_first_step)
        with pytest.raises(InvalidPlanError, match="invalid plan"):
            session.solve(parse_task("(explored left)", "(reported warship)", auv_problem))
