"""Action costs (`:action-costs`, `(:metric minimize (total-cost))`) for engines that take fewer of them.

unified-planning reads a cost function as a real-valued fluent, and leaves unset groundings undefined;
Fast Downward takes integer costs only, with every value defined. `with_integer_costs` re-declares the
cost fluents as integers when every value given is a whole number (an unset grounding then costs 0: it
is only ever read if the plan uses that action, and the plan's cost is computed on the problem as read,
which refuses it). Pyperplan takes no costs at all: `without_costs` drops the metric, so the plan is the
one its search finds for plan length, and its cost is still reported (`plan_cost`).
"""

from __future__ import annotations

from fractions import Fraction

from unified_planning.model import Fluent, FNode, Problem
from unified_planning.model.metrics import MinimizeActionCosts

from oceanplan.errors import InputError

COST_KINDS = frozenset(
    {
        "INT_NUMBERS_IN_ACTIONS_COST",
        "REAL_NUMBERS_IN_ACTIONS_COST",
        "STATIC_FLUENTS_IN_ACTIONS_COST",
        "FLUENTS_IN_ACTIONS_COST",
    }
)
"""The features of a problem's action costs, all gone with them (`without_costs`)."""
INTEGRAL = ("REAL_NUMBERS_IN_ACTIONS_COST", "UNDEFINED_INITIAL_NUMERIC")
"""The features of a problem's costs as read that `with_integer_costs` removes."""


def cost_metric(problem: Problem) -> MinimizeActionCosts | None:
    """The problem's action-cost metric, if it minimises one."""
    found = [m for m in problem.quality_metrics if m.is_minimize_action_costs()]
    return found[0] if found else None


def _cost_fluents(problem: Problem, metric: MinimizeActionCosts) -> set[Fluent]:
    env = problem.environment
    values = [*metric.costs.values(), *([] if metric.default is None else [metric.default])]
    return {f.fluent() for c in values for f in env.free_vars_extractor.get(c)}


def _whole(value: FNode, where: str) -> int:
    number = Fraction(value.constant_value())
    if number.denominator != 1:
        raise InputError(
            f"the action cost {where} = {float(number):g} is not a whole number, and the engines that take "
            "costs here take whole numbers only (pyperplan plans without them)",
            where="costs",
        )
    return int(number)


def _rebuilt(problem: Problem, fluents: dict[Fluent, Fluent | None], metric: MinimizeActionCosts | None) -> Problem:
    """`problem` with each fluent of `fluents` replaced by its integer twin (None: dropped, with its
    values), and `metric` as its only quality metric. unified-planning cannot retype or remove a
    fluent of a problem, so the problem is built anew around the same actions, objects and goals (a
    problem with more than those, timed or constrained, is refused rather than rebuilt without it)."""
    extra = problem.trajectory_constraints or problem.state_invariants or problem.timed_effects or problem.timed_goals
    if extra:
        raise InputError("action costs of a problem with timed or trajectory constraints: not supported", where="costs")
    out = Problem(problem.name, problem.environment)
    defaults = problem.fluents_defaults
    for fluent in problem.fluents:
        if fluent not in fluents:
            out.add_fluent(fluent, default_initial_value=defaults.get(fluent))
        elif (twin := fluents[fluent]) is not None:
            out.add_fluent(twin, default_initial_value=0)
    out.add_objects(problem.all_objects)
    out.add_actions(problem.actions)
    for fact, value in problem.explicit_initial_values.items():
        fluent = fact.fluent()
        if fluent not in fluents:
            out.set_initial_value(fact, value)
        elif (twin := fluents[fluent]) is not None:
            out.set_initial_value(twin(*fact.args), _whole(value, str(fact)))
    for goal in problem.goals:
        out.add_goal(goal)
    if metric is not None:
        out.add_quality_metric(metric)
    return out


def without_costs(problem: Problem) -> Problem:
    """`problem` with no action costs, nor the fluents only they read: what an engine that only counts
    steps can take."""
    metric = cost_metric(problem)
    if metric is None:
        return problem
    read = {f.fluent() for action in problem.actions for f in _read_by(problem, action)}
    return _rebuilt(problem, {f: None for f in _cost_fluents(problem, metric) - read}, None)


def _read_by(problem: Problem, action) -> set[FNode]:
    get = problem.environment.free_vars_extractor.get
    found: set[FNode] = set()
    for pre in action.preconditions:
        found |= get(pre)
    for effect in action.effects:
        found |= get(effect.fluent) | get(effect.value) | get(effect.condition)
    return found


def with_integer_costs(problem: Problem) -> Problem:
    """`problem` with its action costs as integers: cost fluents re-declared as integer fluents (default 0),
    constant costs as integer constants. A cost that is not a whole number is an InputError."""
    metric = cost_metric(problem)
    if metric is None:
        return problem
    env = problem.environment
    ints = {f: Fluent(f.name, env.type_manager.IntType(), f.signature, env) for f in _cost_fluents(problem, metric)}

    def integral(cost: FNode) -> FNode:
        if cost.is_constant():
            return env.expression_manager.Int(_whole(cost, "constant"))
        mapping = {f: ints[f.fluent()](*f.args) for f in env.free_vars_extractor.get(cost)}
        return env.substituter.substitute(cost, mapping)

    default = None if metric.default is None else integral(metric.default)
    costs = {action: integral(cost) for action, cost in metric.costs.items()}
    return _rebuilt(problem, dict(ints), MinimizeActionCosts(costs, default=default, environment=env))


def plan_cost(evaluations: dict | None) -> int | float | None:
    """The plan's action cost from a validator's metric evaluations (None without an action-cost metric)."""
    for metric, value in (evaluations or {}).items():
        if metric.is_minimize_action_costs():
            number = Fraction(value)
            return int(number) if number.denominator == 1 else float(number)
    return None
