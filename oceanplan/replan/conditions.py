"""Beyond the paper: check each action's PDDL preconditions before dispatch and its effects after.

The perceived state (what perception and the executors report, as true atoms) is compared with the
domain's action schema; a mismatch is a replanning trigger with a named cause, so a plan built on a
belief the world contradicts is not executed blindly.
"""

from __future__ import annotations

from collections.abc import Iterable

from unified_planning.model import FNode, Problem

from oceanplan.replan.flags import Flag, Trigger
from oceanplan.types import Literal, PlanStep


def _ground(problem: Problem, step: PlanStep) -> dict[FNode, FNode]:
    em = problem.environment.expression_manager
    action = problem.action(step.action)
    return {em.ParameterExp(p): em.ObjectExp(problem.object(a)) for p, a in zip(action.parameters, step.args)}


def _literals(problem: Problem, expr: FNode, positive: bool = True) -> Iterable[Literal]:
    """The literals of a conjunction of (negated) atoms, ground."""
    if expr.is_and():
        for arg in expr.args:
            yield from _literals(problem, arg, positive)
    elif expr.is_not():
        yield from _literals(problem, expr.arg(0), not positive)
    elif expr.is_fluent_exp():
        yield Literal(expr.fluent().name, tuple(a.object().name for a in expr.args), positive)
    elif not expr.is_true():
        raise ValueError(f"condition {expr} is not a conjunction of literals")


def _violations(literals: Iterable[Literal], state: frozenset[Literal]) -> list[str]:
    bad = []
    for lit in literals:
        holds = Literal(lit.predicate, lit.args) in state
        if holds != lit.positive:
            bad.append(str(lit))
    return bad


def check_preconditions(problem: Problem, step: PlanStep, state: frozenset[Literal]) -> Trigger | None:
    """A trigger naming the preconditions of `step` that the perceived state contradicts."""
    binding = _ground(problem, step)
    subst = problem.environment.substituter
    action = problem.action(step.action)
    literals = [lit for pre in action.preconditions for lit in _literals(problem, subst.substitute(pre, binding))]
    bad = _violations(literals, state)
    if not bad:
        return None
    return Trigger(Flag.TASK, "precondition_violated", f"{step}: {' '.join(bad)} does not hold")


def check_effects(problem: Problem, step: PlanStep, state: frozenset[Literal]) -> Trigger | None:
    """A trigger naming the effects of `step` that did not come true (e.g. sense did not detect)."""
    binding = _ground(problem, step)
    subst = problem.environment.substituter
    action = problem.action(step.action)
    literals = [lit for e in action.effects
                for lit in _literals(problem, subst.substitute(e.fluent, binding), e.value.bool_constant_value())]
    bad = _violations(literals, state)
    if not bad:
        return None
    return Trigger(Flag.LLM, "effect_missing", f"{step}: expected {' '.join(bad)} after it")
