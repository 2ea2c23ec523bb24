"""Compiling for an engine: only what it lacks, equality as a static fluent, plans mapped back."""

from __future__ import annotations

import pytest
from unified_planning.shortcuts import (
    BoolType,
    Equals,
    Fluent,
    InstantaneousAction,
    IntType,
    Not,
    Object,
    OneshotPlanner,
    Problem,
    UserType,
)

from oceanplan.errors import InputError
from oceanplan.task.compilation import Compiled, for_engine, without_equalities


def swap_problem() -> Problem:
    """Move a token between two distinct cells: `(not (= ?a ?b))` is the only way to tell them apart."""
    cell = UserType("cell")
    token = Fluent("token", BoolType(), c=cell)
    move = InstantaneousAction("move", a=cell, b=cell)
    move.add_precondition(token(move.a))
    move.add_precondition(Not(Equals(move.a, move.b)))
    move.add_effect(token(move.a), False)
    move.add_effect(token(move.b), True)
    problem = Problem("swap")
    problem.add_fluent(token, default_initial_value=False)
    problem.add_action(move)
    x, y = Object("x", cell), Object("y", cell)
    problem.add_objects([x, y])
    problem.set_initial_value(token(x), True)
    problem.add_goal(token(y))
    return problem


def test_equality_becomes_a_static_fluent():
    compiled, _ = without_equalities(swap_problem())
    assert not compiled.kind.has_equalities()
    equal = compiled.fluent("equal_cell")
    assert compiled.initial_value(equal(compiled.object("x"), compiled.object("x"))).is_true()
    assert compiled.initial_value(equal(compiled.object("x"), compiled.object("y"))).is_false()


def test_pyperplan_solves_after_equality_and_negation_are_compiled_away():
    problem = swap_problem()
    with OneshotPlanner(name="pyperplan") as engine:
        compiled = for_engine(problem, engine, "pyperplan")
        back = compiled.back
        assert back is not None and engine.supports(compiled.problem.kind)
        assert compiled.applied == ("equality", "negative conditions")
        plan = engine.solve(compiled.problem).plan
    (step,) = [back(a) for a in plan.actions]
    assert step.action is problem.action("move") and [str(p) for p in step.actual_parameters] == ["x", "y"]


def test_a_supported_problem_is_left_as_it_is():
    problem = swap_problem()
    with OneshotPlanner(name="fast-downward") as engine:
        assert for_engine(problem, engine, "fast-downward") == Compiled(problem)


def test_what_no_compiler_removes_is_refused_with_the_features_named():
    problem = swap_problem()
    problem.add_fluent("fuel", IntType(), default_initial_value=3)
    problem.action("move").add_decrease_effect(problem.fluent("fuel")(), 1)
    with OneshotPlanner(name="pyperplan") as engine, pytest.raises(InputError, match="planner pyperplan cannot"):
        for_engine(problem, engine, "pyperplan")
