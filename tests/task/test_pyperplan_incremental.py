"""The incremental pyperplan engine plans exactly as up-pyperplan across state and problem changes."""

from __future__ import annotations

import itertools

from unified_planning.shortcuts import OneshotPlanner

from oceanplan.task.pyperplan_incremental import IncrementalPyperplan
from oceanplan.task.session import PlanningSession
from oceanplan.task.statetext import parse_task

STATES = ["", "(detected warship)", "(detected warship) (approached warship)", "(explored left) (explored right)"]


def test_same_plans_as_up_pyperplan_while_the_state_changes_in_place(auv_problem):
    goals = ["(reported warship)", "(detected glider)"]
    with PlanningSession(auv_problem, "pyperplan") as session, OneshotPlanner(name="pyperplan") as reference:
        assert isinstance(session._engine, IncrementalPyperplan)
        for goal, state in itertools.product(goals, STATES * 2):
            plan = session.solve(parse_task(state, goal, auv_problem))
            result = reference.solve(session._prepared.problem)
            expected = session._prepared.decode(result, session._original)[1]
            assert plan.steps == expected, (goal, state)
