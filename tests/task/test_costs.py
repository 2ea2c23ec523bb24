"""Action costs made integral for Fast Downward, dropped for pyperplan, and the plan's cost from the metric."""

from __future__ import annotations

from pathlib import Path

import pytest
from unified_planning.engines import ValidationResultStatus
from unified_planning.plans import ActionInstance, SequentialPlan
from unified_planning.shortcuts import PlanValidator

from oceanplan.errors import InputError
from oceanplan.task.costs import cost_metric, plan_cost, with_integer_costs, without_costs
from oceanplan.task.pddl_io import read_problem

FEATURES = Path(__file__).parents[1] / "data" / "features"


def costs_problem(text: str | None = None, tmp_path: Path | None = None):
    problem = FEATURES / "costs_problem.pddl"
    if text is not None and tmp_path is not None:
        problem = tmp_path / "p.pddl"
        problem.write_text(text)
    return read_problem(FEATURES / "costs_domain.pddl", problem)


def test_integer_costs_keep_the_values_and_leave_no_real_or_undefined_number():
    problem = costs_problem()
    assert {"REAL_NUMBERS_IN_ACTIONS_COST", "UNDEFINED_INITIAL_NUMERIC"} <= set(problem.kind.features)
    integral = with_integer_costs(problem)
    features = set(integral.kind.features)
    assert "INT_NUMBERS_IN_ACTIONS_COST" in features
    assert not features & {"REAL_NUMBERS_IN_ACTIONS_COST", "UNDEFINED_INITIAL_NUMERIC"}
    length = integral.fluent("length")
    a, c = integral.object("a"), integral.object("c")
    assert integral.initial_value(length(a, c)).constant_value() == 10


def test_without_costs_drops_the_metric_and_the_fluents_only_it_reads():
    plain = without_costs(costs_problem())
    assert cost_metric(plain) is None and not plain.has_fluent("length")


def test_a_fractional_cost_is_refused(tmp_path):
    text = (FEATURES / "costs_problem.pddl").read_text().replace("(= (length a b) 2)", "(= (length a b) 2.5)")
    with pytest.raises(InputError, match=r"not a whole number"):
        with_integer_costs(costs_problem(text, tmp_path))


def test_the_plan_cost_is_the_metric_evaluated_on_the_plan():
    problem = costs_problem()
    drive, o = problem.action("drive"), problem.object
    plan = SequentialPlan([ActionInstance(drive, (o("a"), o("b"))), ActionInstance(drive, (o("b"), o("c")))])
    with PlanValidator(name="sequential_plan_validator") as validator:
        validator.skip_checks = True
        verdict = validator.validate(problem, plan)
    assert verdict.status == ValidationResultStatus.VALID and plan_cost(verdict.metric_evaluations) == 5
    assert plan_cost(None) is None
