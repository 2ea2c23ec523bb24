"""Building planning problems from a base problem (objects and actions) and a PlanningTask."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from unified_planning.model import FNode, Object, Problem

from oceanplan.errors import InputError
from oceanplan.types import Literal, PlanningTask

RESCUE_GOAL = "rescued"
REPLANNED = "replanned"


def with_objects(base: Problem, type_name: str, names: Iterable[str], suffix: str) -> Problem:
    """`base`'s domain (fluents with their defaults, actions) and objects, with those of `type_name`
    replaced by `names`; no state and no goal."""
    problem = Problem(f"{base.name}-{suffix}", environment=base.environment)
    for fluent in base.fluents:
        problem.add_fluent(fluent, default_initial_value=base.fluents_defaults.get(fluent))
    problem.add_actions(base.actions)
    kind = base.user_type(type_name)
    problem.add_objects([o for o in base.all_objects if o.type != kind])
    problem.add_objects([Object(name, kind) for name in dict.fromkeys(names)])
    return problem


def with_targets(base: Problem, names: Sequence[str]) -> Problem:
    """`base` with `names` (the knowledge file's targets) as its `target` objects, no state and no goal; `base`
    itself when they already are its targets, so the shipped problem runs as it is."""
    if [o.name for o in base.all_objects if o.type.name == "target"] == list(names):
        return base
    return with_objects(base, "target", names, "targets")


def atom(problem: Problem, literal: Literal) -> FNode:
    """The UP expression of a literal's atom (its sign is not applied)."""
    fluent = problem.fluent(literal.predicate)
    return fluent(*(problem.object(a) for a in literal.args))


def condition(problem: Problem, literal: Literal) -> FNode:
    """The UP expression of a literal, negated where the literal is negative."""
    expr = atom(problem, literal)
    return expr if literal.positive else problem.environment.expression_manager.Not(expr)


def with_task(base: Problem, task: PlanningTask) -> Problem:
    """A copy of `base` whose state is exactly the task's positive s_init literals and whose goal is s_goal.

    The state is closed-world, as in PDDL: what s_init does not assert true is false.
    """
    problem = base.clone()
    problem.name = f"{base.name}-task"
    problem.clear_goals()
    for fluent_exp, value in base.explicit_initial_values.items():
        if value.is_true():
            problem.set_initial_value(fluent_exp, False)
    for literal in task.s_init:
        problem.set_initial_value(atom(problem, literal), literal.positive)
    for literal in task.s_goal:
        problem.add_goal(condition(problem, literal))
    return problem


def state_of(problem: Problem) -> tuple[Literal, ...]:
    """The true atoms of a problem's initial state, as literals (sorted, for stable output)."""
    facts = []
    for fluent_exp, value in problem.explicit_initial_values.items():
        if fluent_exp.type.is_bool_type() and value.is_true():
            args = tuple(a.object().name for a in fluent_exp.args)
            facts.append(Literal(fluent_exp.fluent().name, args))
    return tuple(sorted(facts, key=str))


def goal_of(problem: Problem) -> tuple[Literal, ...]:
    """A problem's goal as literals; only conjunctions of (negated) atoms are expressible."""
    literals = []
    for goal in problem.goals:
        parts = goal.args if goal.is_and() else (goal,)
        for part in parts:
            positive = not part.is_not()
            inner = part if positive else part.arg(0)
            if not inner.is_fluent_exp():
                raise InputError(f"goal {part} is not a literal; s_goal holds (negated) atoms only")
            literals.append(Literal(inner.fluent().name, tuple(a.object().name for a in inner.args), positive))
    return tuple(literals)


def rescue_task(state: Iterable[Literal], auv: str = "ecomapper") -> PlanningTask:
    """The replanner's flag 2: keep the current facts, add `replanned`, and make the vehicle's safety the goal."""
    facts = tuple(lit for lit in state if lit.positive and lit.predicate != REPLANNED)
    return PlanningTask((*facts, Literal(REPLANNED)), (Literal(RESCUE_GOAL, (auv,)),))
