"""A classical problem compiled to what one engine supports, and the way back for its plans.

A problem read from PDDL (or an HTN encoding) may carry action costs, quantified conditions and
effects, equality, conditional effects, disjunctive and negative conditions. Each is compiled away
only when the engine lacks it, in an order that leaves the next step something it can read: action
costs first (made integral, or dropped for an engine that only counts steps: `costs`), then
quantifiers (unified-planning's compiler grounds them over the objects, a `forall` effect into
conditional ones), equality (a static fluent, below: unified-planning has no compiler for it),
conditional effects, disjunctions and negative conditions (unified-planning's compilers). Whatever
is left that the engine lacks is refused in one line that names it and the engines that take it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from unified_planning.engines import CompilationKind, Engine, OptimalityGuarantee
from unified_planning.exceptions import UPNoSuitableEngineAvailableException
from unified_planning.model import Effect, FNode, InstantaneousAction, Problem, ProblemKind
from unified_planning.plans import ActionInstance
from unified_planning.shortcuts import Compiler

from oceanplan.errors import InputError
from oceanplan.task import costs
from oceanplan.task.engines import ENGINES, installed, optimal_for_costs, taking

MapBack = Callable[[ActionInstance], ActionInstance]
Step = Callable[[Problem], tuple[Problem, MapBack]]


def _up(kind: CompilationKind) -> Step:
    """unified-planning's compiler of `kind`, as a step."""

    def step(problem: Problem) -> tuple[Problem, MapBack]:
        with Compiler(problem_kind=problem.kind, compilation_kind=kind) as compiler:
            result = compiler.compile(problem, kind)
        return result.problem, result.map_back_action_instance

    return step


def _same_actions(rebuild: Callable[[Problem], Problem]) -> Step:
    """A step whose problem keeps `problem`'s actions (or namesakes of them)."""

    def step(problem: Problem) -> tuple[Problem, MapBack]:
        return rebuild(problem), same_action(problem)

    return step


_STEPS: tuple[tuple[str, tuple[str, ...], Step], ...] = (
    ("action costs dropped", ("ACTIONS_COST",), _same_actions(costs.without_costs)),
    ("integer action costs", costs.INTEGRAL, _same_actions(costs.with_integer_costs)),
    (
        "quantifiers",
        ("EXISTENTIAL_CONDITIONS", "UNIVERSAL_CONDITIONS", "FORALL_EFFECTS"),
        _up(CompilationKind.QUANTIFIERS_REMOVING),
    ),
    ("equality", ("EQUALITIES",), lambda problem: without_equalities(problem)),
    ("conditional effects", ("CONDITIONAL_EFFECTS",), _up(CompilationKind.CONDITIONAL_EFFECTS_REMOVING)),
    ("disjunctive conditions", ("DISJUNCTIVE_CONDITIONS",), _up(CompilationKind.DISJUNCTIVE_CONDITIONS_REMOVING)),
    ("negative conditions", ("NEGATIVE_CONDITIONS",), _up(CompilationKind.NEGATIVE_CONDITIONS_REMOVING)),
)
COMPILABLE = frozenset(f for _, features, _ in _STEPS for f in features) | costs.COST_KINDS
"""The features some step above compiles away (dropping action costs drops every kind of them)."""


@dataclass(frozen=True)
class Compiled:
    """A problem as one engine takes it: `back` maps the compiled problem's action instances to the
    original's (None when nothing was compiled), `applied` names the compilations in order, `notes`
    says what the engine's answer will not mean (e.g. costs it did not minimise)."""

    problem: Problem
    back: MapBack | None = None
    applied: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()


def for_engine(problem: Problem, engine: Engine, planner: str) -> Compiled:
    """`problem` compiled for `engine` (itself when it is supported)."""
    backs: list[MapBack] = []
    applied: list[str] = []
    lacks = _lacks(engine, planner)
    have = problem.kind
    if lacks(have) - COMPILABLE:  # nothing below would help: refuse before compiling anything
        raise unsupported(engine, have, planner, "this problem")
    for name, features, step in _STEPS:
        if not lacks(have):
            break
        if any(f in lacks(have) for f in features):
            try:
                problem, step_back = step(problem)
            except UPNoSuitableEngineAvailableException as exc:  # no compiler of unified-planning takes it
                raise unsupported(engine, have, planner, "this problem") from exc
            backs.append(step_back)
            applied.append(name)
            have = problem.kind
    if lacks(have):
        raise unsupported(engine, have, planner, "this problem")
    notes = _cost_notes(engine, planner, "action costs dropped" in applied, have)
    if not backs:
        return Compiled(problem, notes=notes)

    def back(instance: ActionInstance) -> ActionInstance:
        for step_back in reversed(backs):
            instance = step_back(instance)
        return instance

    return Compiled(problem, back, tuple(applied), notes)


def _lacks(engine: Engine, planner: str) -> Callable[[ProblemKind], set[str]]:
    """The features of a kind that `engine` does not take (its registry entry's overstated ones included)."""
    overstated = ENGINES[planner].overstated if planner in ENGINES else frozenset()

    def lacks(kind: ProblemKind) -> set[str]:
        if type(engine).supports(kind) and not kind.features & overstated:
            return set()
        supported = type(engine).supported_kind().features
        return {f for f in kind.features if f not in supported or f in overstated}

    return lacks


def same_action(original: Problem) -> MapBack:
    """The way back from a problem whose actions are `original`'s own (or namesakes)."""

    def back(instance: ActionInstance) -> ActionInstance:
        return ActionInstance(original.action(instance.action.name), instance.actual_parameters)

    return back


def _cost_notes(engine: Engine, planner: str, dropped: bool, kind: ProblemKind) -> tuple[str, ...]:
    """What a plan's cost means: costs the engine could not take, or took without minimising them."""
    if not dropped and ("ACTIONS_COST" not in kind.features or _optimal(type(engine))):
        return ()
    names = [n for n in optimal_for_costs() if n != planner]
    better = (
        f"{', '.join(names)} minimise{'s' if len(names) == 1 else ''} them" if names else "none here minimises them"
    )
    if dropped:
        return (f"{planner} does not take action costs: it planned as if every step cost 1 ({better})",)
    return (f"{planner} does not guarantee a cost-minimal plan ({better})",)


def _optimal(engine: type[Engine]) -> bool:
    return engine.satisfies(OptimalityGuarantee.SOLVED_OPTIMALLY)


def choose(problem: Problem) -> tuple[str, str]:
    """`--planner auto`: the first installed engine of the registry that takes `problem` once what can
    be compiled away is (for a problem with action costs, the first that minimises them, if any takes
    it), and why it was chosen."""
    features = set(problem.kind.features)
    if problem.kind.has_hierarchical():  # every engine plans it, through its classical encoding if not natively
        first = installed()[0]
        return first, f"{first}, the first engine of the registry (a hierarchy is planned by every one)"
    if "ACTIONS_COST" in features:
        minimisers = [n for n in optimal_for_costs() if n in taking(features, COMPILABLE - {"ACTIONS_COST"})]
        if minimisers:
            return minimisers[0], f"{minimisers[0]}, the first engine that takes this problem and minimises its costs"
    found = taking(features, COMPILABLE)
    if not found:
        raise InputError(
            f"no engine here takes this problem (its features: {', '.join(sorted(features))})", where="--planner auto"
        )
    lacking = sorted(features - ENGINES[found[0]].supported_features())
    how = f" once {', '.join(lacking)} are compiled away" if lacking else ""
    return found[0], f"{found[0]}, the first engine that takes this problem{how}"


def unsupported(engine: Engine, kind: ProblemKind, planner: str, what: str) -> InputError:
    """The one-line refusal naming the features of `kind` that `engine` lacks, and the engines that take them."""
    missing = sorted(_lacks(engine, planner)(kind))
    others = [name for name in taking(kind.features, COMPILABLE) if name != planner]
    where = f"; {', '.join(others)} can" if others else "; no engine here can"
    return InputError(f"planner {planner} cannot solve {what}: it lacks {', '.join(missing)}{where}", where="planner")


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

    return out, same_action(problem)
