"""A classical problem compiled to what one engine supports, and the way back for its plans.

An HTN encoding carries whatever its methods and actions say: quantified, disjunctive and negative
conditions, and equality between parameters. Fast Downward takes them all; pyperplan none. Each is
compiled away only when the engine lacks it, in an order that leaves the next step something it can
read: quantifiers first (unified-planning's compiler grounds them over the objects), then equality
(a static fluent, below: unified-planning has no compiler for it), then disjunctions and negative
conditions (unified-planning's).
"""

from __future__ import annotations

from collections.abc import Callable

from unified_planning.engines import CompilationKind, Engine
from unified_planning.model import Effect, FNode, InstantaneousAction, Problem, ProblemKind
from unified_planning.plans import ActionInstance
from unified_planning.shortcuts import Compiler

from oceanplan.errors import InputError

MapBack = Callable[[ActionInstance], ActionInstance]

_STEPS: tuple[tuple[tuple[str, ...], CompilationKind | None], ...] = (
    (("EXISTENTIAL_CONDITIONS", "UNIVERSAL_CONDITIONS"), CompilationKind.QUANTIFIERS_REMOVING),
    (("EQUALITIES",), None),
    (("DISJUNCTIVE_CONDITIONS",), CompilationKind.DISJUNCTIVE_CONDITIONS_REMOVING),
    (("NEGATIVE_CONDITIONS",), CompilationKind.NEGATIVE_CONDITIONS_REMOVING),
)


def for_engine(problem: Problem, engine: Engine, planner: str) -> tuple[Problem, MapBack | None]:
    """`problem` compiled for `engine` (itself when it is supported), and the map from the compiled
    problem's action instances back to `problem`'s (None when nothing was compiled)."""
    backs: list[MapBack] = []
    supported, have = type(engine).supported_kind().features, problem.kind
    for features, kind in _STEPS:
        if type(engine).supports(have):
            break
        if not any(f in have.features and f not in supported for f in features):
            continue
        if kind is None:
            problem, step_back = without_equalities(problem)
        else:
            with Compiler(problem_kind=have, compilation_kind=kind) as compiler:
                result = compiler.compile(problem, kind)
            problem, step_back = result.problem, result.map_back_action_instance
        backs.append(step_back)
        have = problem.kind
    if not type(engine).supports(have):
        raise unsupported(engine, have, planner, "this problem")
    if not backs:
        return problem, None

    def back(instance: ActionInstance) -> ActionInstance:
        for step in reversed(backs):
            instance = step(instance)
        return instance

    return problem, back


def unsupported(engine: Engine, kind: ProblemKind, planner: str, what: str) -> InputError:
    """The refusal naming the features of `kind` that `engine` lacks."""
    missing = sorted(f for f in kind.features if f not in type(engine).supported_kind().features)
    return InputError(f"planner {planner} cannot solve {what}: it lacks {', '.join(missing)}", where="planner")


def add_effect(action: InstantaneousAction, effect: Effect, fluent: FNode, value: FNode, condition: FNode) -> None:
    """Add to `action` an effect of `effect`'s kind (assign, increase, decrease) and quantifier."""
    if effect.is_increase():
        action.add_increase_effect(fluent, value, condition, effect.forall)
    elif effect.is_decrease():
        action.add_decrease_effect(fluent, value, condition, effect.forall)
    else:
        action.add_effect(fluent, value, condition, effect.forall)


def without_equalities(problem: Problem) -> tuple[Problem, MapBack]:
    """`problem` with each `(= a b)` between objects read as a static fluent `(equal_T a b)`, true of
    every object with itself (T the root of their types; objects of unrelated types are never equal)."""
    env, em = problem.environment, problem.environment.expression_manager
    out = problem.clone()
    out.name = f"{problem.name}-eq"
    equal: dict[object, FNode] = {}

    def root(t):
        while t.father is not None:
            t = t.father
        return t

    def fluent_for(t):
        if t not in equal:
            name = f"equal_{t.name}"
            while out.has_name(name):
                name += "_"
            fl = out.add_fluent(name, default_initial_value=False, a=t, b=t)
            for obj in out.objects(t):
                out.set_initial_value(fl(obj, obj), True)
            equal[t] = fl
        return equal[t]

    def rewrite(expr: FNode) -> FNode:
        found = {}
        todo = [expr]
        while todo:
            node = todo.pop()
            todo.extend(node.args)
            if node.is_equals() and all(a.type.is_user_type() for a in node.args):
                left, right = (root(a.type) for a in node.args)
                found[node] = fluent_for(left)(*node.args) if left == right else em.FALSE()
        return env.substituter.substitute(expr, found) if found else expr

    for action in out.actions:
        if not isinstance(action, InstantaneousAction):
            raise InputError(f"action {action.name} is not instantaneous", where="planner")
        preconditions, effects = list(action.preconditions), list(action.effects)
        action.clear_preconditions()
        for pre in preconditions:
            action.add_precondition(rewrite(pre))
        action.clear_effects()
        for eff in effects:
            add_effect(action, eff, eff.fluent, eff.value, rewrite(eff.condition))
    goals = list(out.goals)
    out.clear_goals()
    for goal in goals:
        out.add_goal(rewrite(goal))

    def back(instance: ActionInstance) -> ActionInstance:
        return ActionInstance(problem.action(instance.action.name), instance.actual_parameters)

    return out, back
