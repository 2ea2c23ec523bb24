"""Is a plan a decomposition of a hierarchical problem's task network? Checked by search, trusting no engine.

A plan of a hierarchical problem is a solution only if the initial task network decomposes into
exactly its actions: a validator that replays the actions sees no hierarchy, so it accepts an empty or
truncated plan. This search is independent of the STRIPS encoding and of the decomposition an engine
reports. It progresses through the network in its total order: a compound task on top is replaced by
the ordered subtasks of one of its methods; a primitive on top must be the plan's next step,
applicable in the current state, which it advances.

Method parameters that the task does not fix are variables. Those that the method's first subtask, a
primitive, takes are bound by the next step, which names them, and its conditions on them are tested
then (in the method's state, which no step has changed yet): a method is not tried once per
combination of objects its actions could take. The others that a precondition or constraint mentions
are bound when the method is applied, to the objects that pass it there (each condition tested as
soon as its parameters are bound), so a recursion on an unbound parameter is cut at once; the rest
are bound when a later step names them. A branch is cut when the tasks on the stack must yield more
primitive steps than the plan has left (`hierarchy.min_yield`), and the whole search after `budget`
expansions (an error: the plan is then unverified, never valid).
"""

from __future__ import annotations

import itertools
import sys
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import TypeAlias

from unified_planning.engines.sequential_simulator import UPSequentialSimulator
from unified_planning.model import Action, FNode, Object, Parameter, Problem, Type
from unified_planning.model.htn import HierarchicalProblem, Task
from unified_planning.model.walkers import StateEvaluator

from oceanplan.errors import InvalidPlanError
from oceanplan.task.hierarchy import methods_of, min_yield, ordered
from oceanplan.types import PlanStep

BUDGET = 1_000_000
"""Task expansions before the check gives up: far more than the shipped and tested problems need."""


@dataclass(frozen=True)
class _Var:
    """A method parameter not yet bound to an object."""

    ident: int
    type: Type


Term: TypeAlias = "Object | _Var"
Binding: TypeAlias = "dict[_Var, Object]"


@dataclass(frozen=True)
class _Check:
    """A test of some terms, run once they are all bound: a condition in its state, or two terms being one."""

    terms: tuple[Term, ...]
    test: Callable[[tuple[Object, ...]], bool]


class _Search:
    """One search for a decomposition of a network into the given steps."""

    def __init__(self, htn: HierarchicalProblem, flat: Problem, steps: Sequence[PlanStep], budget: int, sim) -> None:
        self.flat, self.steps, self.budget, self.sim = flat, tuple(steps), budget, sim
        self.env = flat.environment
        self.methods = methods_of(htn)
        self.yields = min_yield(htn)
        self.evaluator = StateEvaluator(flat)
        self.counter = itertools.count()
        self.mentioned: dict[FNode, list[Parameter]] = {}
        self.trace: list[tuple[str, tuple[Term, ...]]] = []

    # ---- terms and conditions -----------------------------------------------------------------
    def scope(self, parameters: Sequence[Parameter], fixed: dict[Parameter, Term]) -> dict[Parameter, Term]:
        """Each parameter as its fixed term, or as a new variable."""
        return {p: fixed[p] if p in fixed else _Var(next(self.counter), p.type) for p in parameters}

    def push(self, network, scope: dict[Parameter, Term]) -> list[tuple[Task | Action, tuple[Term, ...]]]:
        """A method's (or the initial network's) ordered subtasks with their arguments as terms."""
        pushed = []
        for sub in network:
            args = tuple(scope[a.parameter()] if a.is_parameter_exp() else a.object() for a in sub.parameters)
            pushed.append((sub.task, args))
        return pushed

    def condition(self, expr: FNode, scope: dict[Parameter, Term], state) -> _Check:
        """`expr` over the scope's terms, to be evaluated in `state`."""
        if expr not in self.mentioned:
            found = {e.parameter() for e in _nodes(expr) if e.is_parameter_exp()}
            self.mentioned[expr] = [p for p in scope if p in found]
        params, em = self.mentioned[expr], self.env.expression_manager

        def holds(objects: tuple[Object, ...]) -> bool:
            ground = {em.ParameterExp(p): em.ObjectExp(o) for p, o in zip(params, objects)}
            return self.evaluator.evaluate(self.env.substituter.substitute(expr, ground), state).bool_constant_value()

        return _Check(tuple(scope[p] for p in params), holds)

    @staticmethod
    def _value(term: Term, binding: Binding) -> Object | None:
        return binding.get(term) if isinstance(term, _Var) else term

    def _bind(self, term: Term, obj: Object, binding: Binding) -> Binding | None:
        """`binding` with `term` as `obj`, or None when it is another object or of another type."""
        if isinstance(term, Object):
            return binding if term == obj else None
        if term in binding:
            return binding if binding[term] == obj else None
        return {**binding, term: obj} if term.type.is_compatible(obj.type) else None

    def _solutions(
        self, checks: Sequence[_Check], binding: Binding, lazy: frozenset[_Var] = frozenset()
    ) -> Iterator[tuple[Binding, tuple[_Check, ...]]]:
        """Every extension of `binding` to the checks' terms, but those in `lazy`, that passes every check
        it binds, the objects of each term's type tried in turn; with the checks left for a lazy term."""
        waiting, deferred = [], []
        for check in checks:
            unbound = [t for t in check.terms if isinstance(t, _Var) and t not in binding]
            if not unbound:
                if not check.test(tuple(self._value(t, binding) for t in check.terms)):
                    return
            elif lazy.issuperset(unbound):
                deferred.append(check)
            else:
                waiting.append(check)
        if not waiting:
            yield binding, tuple(deferred)
            return
        var = next(t for t in waiting[0].terms if isinstance(t, _Var) and t not in binding and t not in lazy)
        for obj in self.flat.objects(var.type):
            yield from self._solutions([*waiting, *deferred], {**binding, var: obj}, lazy)

    # ---- the search ---------------------------------------------------------------------------
    def run(self, tasks: Sequence[tuple[Task | Action, tuple[Term, ...]]], checks: Sequence[_Check]) -> Binding | None:
        need = sum(self.yields[t.name] for t, _ in tasks)
        state = self.sim.get_initial_state()
        for binding, _ in self._solutions(checks, {}):
            found = self._expand(tuple(tasks), need, 0, state, binding, ())
            if found is not None:
                return found
        return None

    def _expand(self, stack, need: int, i: int, state, binding: Binding, checks: tuple[_Check, ...]) -> Binding | None:
        """A decomposition of `stack` into steps i.. from `state`; `checks` wait for the next step's terms."""
        self.budget -= 1
        if self.budget < 0:
            raise InvalidPlanError("the refinement check gave up (expansion budget spent): the plan is unverified")
        if need > len(self.steps) - i:
            return None
        if not stack:
            return binding if i == len(self.steps) and not checks else None
        (node, args), rest = stack[0], stack[1:]
        if isinstance(node, Action):
            return self._primitive(node, args, rest, need, i, state, binding, checks)
        for method in self.methods[node.name]:
            fixed: dict[Parameter, Term] = {}
            found_checks = list(checks)
            for param, arg in zip(method.achieved_task.parameters, args):
                if param in fixed:  # a task parameter given twice: both arguments must be one object
                    found_checks.append(_Check((fixed[param], arg), lambda pair: pair[0] == pair[1]))
                fixed.setdefault(param, arg)
            scope = self.scope(method.parameters, fixed)
            conditions = (*method.preconditions, *method.non_temporal_constraints())
            found_checks += [self.condition(c, scope, state) for c in conditions]
            subs = self.push(ordered(method, f"method {method.name}"), scope)
            # what the next step binds is not enumerated: its checks wait for it
            lazy = (
                frozenset(t for t in subs[0][1] if isinstance(t, _Var))
                if subs and isinstance(subs[0][0], Action)
                else frozenset()
            )
            grown = need - self.yields[node.name] + sum(self.yields[t.name] for t, _ in subs)
            for bound, waiting in self._solutions(found_checks, binding, lazy):
                mark = len(self.trace)
                self.trace.append((method.name, tuple(scope[p] for p in method.parameters)))
                found = self._expand((*subs, *rest), grown, i, state, bound, waiting)
                if found is not None:
                    return found
                del self.trace[mark:]
        return None

    def _primitive(
        self, action: Action, args, rest, need: int, i: int, state, binding: Binding, checks
    ) -> Binding | None:
        step = self.steps[i] if i < len(self.steps) else None
        if step is None or step.action != action.name or len(step.args) != len(args):
            return None
        bound: Binding | None = binding
        for term, name in zip(args, step.args):
            if bound is None or not self.flat.has_object(name):
                return None
            bound = self._bind(term, self.flat.object(name), bound)
        if bound is None:
            return None
        objects = [self._value(t, bound) for t in args]
        if not self.sim.is_applicable(state, action, objects):
            return None
        for done, waiting in self._solutions(checks, bound):
            found = self._expand(rest, need - 1, i + 1, self.sim.apply(state, action, objects), done, waiting)
            if found is not None:
                return found
        return None

    def methods_applied(self, binding: Binding) -> tuple[str, ...]:
        """The trace of the decomposition found, a parameter nothing ever bound shown as `?`."""

        def show(term: Term) -> str:
            value = self._value(term, binding)
            return value.name if value is not None else "?"

        return tuple(f"{name}({', '.join(map(show, terms))})" for name, terms in self.trace)


def _nodes(expr: FNode) -> Iterator[FNode]:
    todo = [expr]
    while todo:
        node = todo.pop()
        yield node
        todo.extend(node.args)


def decomposition(
    htn: HierarchicalProblem,
    flat: Problem,
    steps: Sequence[PlanStep],
    network: Sequence[tuple[Task | Action, Sequence[Object]]] | None = None,
    budget: int = BUDGET,
) -> tuple[str, ...] | None:
    """The methods, in the order applied, of a decomposition of `network` (default: the problem's initial
    task network) whose primitive actions are exactly `steps` run from `flat`'s initial state; None if
    there is none. `flat` holds the actions, objects and state (`hierarchy.flat_copy` of `htn`, or the
    flat problem an HTN was built over)."""
    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 20 * len(steps) + 1000))  # one frame per step and per method applied
    try:
        with UPSequentialSimulator(flat, error_on_failed_checks=False) as sim:  # the factory's kind checks cost more
            search = _Search(htn, flat, steps, budget, sim)
            if network is None:
                tn = htn.task_network
                scope = search.scope(tn.variables, {})
                state = sim.get_initial_state()
                checks = tuple(search.condition(c, scope, state) for c in tn.non_temporal_constraints())
                binding = search.run(search.push(ordered(tn, "the initial task network"), scope), checks)
            else:
                binding = search.run([(node, tuple(objects)) for node, objects in network], ())
    finally:
        sys.setrecursionlimit(limit)
    return None if binding is None else search.methods_applied(binding)


def require_decomposition(
    htn: HierarchicalProblem,
    flat: Problem,
    steps: Sequence[PlanStep],
    planner: str,
    network: Sequence[tuple[Task | Action, Sequence[Object]]] | None = None,
) -> tuple[str, ...]:
    """What `decomposition` finds; finding none is an InvalidPlanError naming the planner and the plan."""
    methods = decomposition(htn, flat, steps, network)
    if methods is None:
        shown = ", ".join(map(str, steps[:8])) + (f", ... ({len(steps)} steps)" if len(steps) > 8 else "")
        raise InvalidPlanError(
            f"planner {planner} returned [{shown or 'no action'}], which is not a decomposition of the task network"
        )
    return methods
