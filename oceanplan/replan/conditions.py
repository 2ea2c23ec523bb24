"""Beyond the paper: a plan step's PDDL preconditions and effects, ground against the perceived state.

The perceived state is the set of true atoms that perception and the executors report. One grounding
serves the three uses, so what the replanner checks is exactly what the loop applies: the
preconditions are checked before a step is dispatched (flag 2 when the world contradicts them), the
effects after it ran (flag 1 when one did not come true), and the effects are what the state gains
when the step succeeded.
"""

from __future__ import annotations

from collections.abc import Iterable, Set
from dataclasses import dataclass

from unified_planning.model import FNode, Problem

from oceanplan.types import Literal, PlanStep


@dataclass(frozen=True)
class Grounded:
    """A step's action with its parameters bound to the step's arguments, literals in the domain's order."""

    preconditions: tuple[Literal, ...]
    effects: tuple[Literal, ...]


def _literals(expr: FNode, positive: bool = True) -> Iterable[Literal]:
    """The literals of a ground conjunction of (negated) atoms."""
    if expr.is_and():
        for arg in expr.args:
            yield from _literals(arg, positive)
    elif expr.is_not():
        yield from _literals(expr.arg(0), not positive)
    elif expr.is_fluent_exp():
        yield Literal(expr.fluent().name, tuple(a.object().name for a in expr.args), positive)
    elif not expr.is_true():
        raise ValueError(f"condition {expr} is not a conjunction of literals")


def ground(problem: Problem, step: PlanStep) -> Grounded:
    """The step's preconditions and effects with the action's parameters replaced by its arguments."""
    em, subst = problem.environment.expression_manager, problem.environment.substituter
    action = problem.action(step.action)
    binding = {em.ParameterExp(p): em.ObjectExp(problem.object(a)) for p, a in zip(action.parameters, step.args)}
    pre = tuple(lit for c in action.preconditions for lit in _literals(subst.substitute(c, binding)))
    eff = tuple(
        lit
        for e in action.effects
        for lit in _literals(subst.substitute(e.fluent, binding), e.value.bool_constant_value())
    )
    return Grounded(pre, eff)


def unmet(literals: Iterable[Literal], state: Set[Literal]) -> list[Literal]:
    """The literals the state contradicts: a positive atom it lacks, a negated one it holds."""
    return [lit for lit in literals if (Literal(lit.predicate, lit.args) in state) != lit.positive]


def apply_effects(problem: Problem, step: PlanStep, state: Set[Literal]) -> set[Literal]:
    """The state after `step` succeeded: each effect in the domain's order, so a later one wins."""
    after = set(state)
    for lit in ground(problem, step).effects:
        atom = Literal(lit.predicate, lit.args)
        if lit.positive:
            after.add(atom)
        else:
            after.discard(atom)
    return after
