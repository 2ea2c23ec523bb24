"""Compile a totally ordered HTN into a classical problem that a classical planner can solve.

After Alford, Kuter and Nau, "Translating HTNs to PDDL" (2009): the task network becomes a stack
of slots s1..sD above the bottom s0. `(top ?s)` marks the slot holding the next task, and each task
`T(x)` waiting in slot `s` is a fact `(task_T x s)` (an action `a` waiting: `(do_a x s)`).

- A method `m` for `T` with subtasks x1..xk is an action `method_m_s<i>` for each slot i it fits
  in: it pops `T` from slot i and pushes xk..x1 into slots i..i+k-1, so that x1 is on top; its
  preconditions are the method's, its constraints included.
- A primitive action `a` is an action `a_s<i>` per slot: its own preconditions and effects, and it
  pops its own `do_a` fact from the top slot i, moving `top` to i-1. No primitive runs unless the
  hierarchy put it on top of the stack.
- The goal is an empty stack, `(top s0)`, with the problem's own goal if it has one.

The slot is part of the action's name, not a parameter chained by a successor relation: a slot
parameter per pushed subtask would only multiply what a grounder enumerates (pyperplan's tries every
combination of parameter values), while the slot an action touches is fixed by where it starts.
An initial task network with variables or constraints is pushed as one root task whose only method
binds them. The stack depth is computed from a non-recursive hierarchy, or given (`depths`).

The plan maps back by dropping method actions (kept as the decomposition trace) and slot suffixes.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass

from unified_planning.model import Action, Fluent, FNode, InstantaneousAction, Object, Parameter, Problem
from unified_planning.model.htn import HierarchicalProblem, Subtask, Task
from unified_planning.plans import SequentialPlan
from unified_planning.shortcuts import BoolType, UserType

from oceanplan.errors import InputError
from oceanplan.task.compilation import add_effect
from oceanplan.task.hierarchy import check_total_order, fresh, names_in, ordered, recursive_tasks
from oceanplan.task.limits import FIRST_DEPTH, LAST_DEPTH
from oceanplan.types import PlanStep


@dataclass(frozen=True)
class Decoded:
    """A plan of the encoded problem, split into primitive steps and the methods that produced them."""

    steps: tuple[PlanStep, ...]
    methods: tuple[str, ...]


@dataclass(frozen=True)
class _Expansion:
    """A method as the encoding builds it: the task it pops, its parameters, conditions, ordered subtasks."""

    name: str
    task: str
    task_args: tuple[Parameter, ...]
    parameters: tuple[Parameter, ...]
    conditions: tuple[FNode, ...]
    subtasks: tuple[Subtask, ...]
    kind: str = "method"
    """"method", or "root": the initial task network's own, left out of the decomposition trace."""


def stack_depth(htn: HierarchicalProblem, top: Sequence[Task | Action] | None = None, cut: bool = False) -> int:
    """Slots the stack can need for the network `top` (default: the problem's own): a bound over the
    method hierarchy, which must not recurse; with `cut`, a recursive call counts one slot (a lower
    bound to start deepening from)."""
    heights: dict[str, int] = {}

    def height(node, path: tuple[str, ...]) -> int:
        if isinstance(node, Action):
            return 1
        if node.name in path:
            if cut:
                return 1
            raise InputError(f"task {node.name} is recursive; give an explicit stack depth", where="htn")
        if node.name not in heights:
            best = 1
            for method in (m for m in htn.methods if m.achieved_task.task == node):
                subs = [s.task for s in ordered(method, f"method {method.name}")]
                for i, sub in enumerate(subs):
                    best = max(best, len(subs) - 1 - i + height(sub, (*path, node.name)))
            heights[node.name] = best
        return heights[node.name]

    if top is None:
        top = [s.task for s in ordered(htn.task_network, "the initial task network")]
    return max((len(top) - 1 - i + height(t, ()) for i, t in enumerate(top)), default=0)


def depths(htn: HierarchicalProblem, given: int | None = None) -> list[int]:
    """The stack depths to try in turn: `given`; else the bound of a non-recursive hierarchy; else
    FIRST_DEPTH (or the bound with recursion cut, if deeper), doubled up to LAST_DEPTH."""
    if given is not None:
        return [given]
    if not recursive_tasks(htn):
        return [stack_depth(htn)]
    depth, tried = max(FIRST_DEPTH, stack_depth(htn, cut=True)), list[int]()
    while depth <= LAST_DEPTH or not tried:
        tried.append(depth)
        depth *= 2
    return tried


class HTNEncoding:
    """The classical problem for a hierarchical one, and the way back from its plans."""

    def __init__(self, htn: HierarchicalProblem, depth: int | None = None) -> None:
        check_total_order(htn)
        self.htn = htn
        self.depth = stack_depth(htn) if depth is None else depth
        self._names = names_in(htn)
        self._origin: dict[str, tuple[str, str]] = {}
        """Encoded action name → ("method" | "action" | "root", the method's or action's own name)."""
        self.problem = self._build()

    # ---- building -----------------------------------------------------------------------------
    def _build(self) -> Problem:
        htn, taken = self.htn, self._names
        problem = Problem(f"{htn.name}-strips", environment=htn.environment)
        self._slot_type = slot = UserType(fresh("slot", taken))
        for fluent in htn.fluents:
            problem.add_fluent(fluent, default_initial_value=htn.fluents_defaults.get(fluent))
        problem.add_objects(htn.all_objects)
        self._top = problem.add_fluent(fresh("top", taken), s=slot, default_initial_value=False)
        self._slots = [Object(fresh(f"s{i}", taken), slot) for i in range(self.depth + 1)]
        problem.add_objects(self._slots)
        self._pending: dict[str, Fluent] = {}
        for node, prefix in [*((t, "task") for t in htn.tasks), *((a, "do") for a in htn.actions)]:
            self._pending[node.name] = self._pending_fluent(problem, f"{prefix}_{node.name}", node.parameters)
        expansions = [self._expansion(m) for m in htn.methods]
        network, tn = ordered(htn.task_network, "the initial task network"), htn.task_network
        if tn.variables or tn.non_temporal_constraints():
            root = fresh("root", taken)
            self._pending[root] = self._pending_fluent(problem, f"task_{root}", ())
            constraints = tuple(tn.non_temporal_constraints())
            expansions.append(_Expansion(root, root, (), tuple(tn.variables), constraints, tuple(network), "root"))
            network_tasks: list[tuple[str, tuple]] = [(root, ())]
        else:
            network_tasks = [(sub.task.name, tuple(sub.parameters)) for sub in network]
        if len(network_tasks) > self.depth:
            raise InputError(
                f"the task network has {len(network_tasks)} tasks but the stack only {self.depth} slots", where="htn"
            )
        for action in htn.actions:
            if not isinstance(action, InstantaneousAction):
                raise InputError(f"action {action.name} is not instantaneous; the encoding is classical", where="htn")
            for i in range(1, self.depth + 1):
                problem.add_action(self._primitive(action, i))
        for expansion in expansions:
            last = self.depth - max(len(expansion.subtasks), 1) + 1
            for i in range(1, last + 1):
                problem.add_action(self._method(expansion, i))
        for fluent_exp, value in htn.explicit_initial_values.items():
            problem.set_initial_value(fluent_exp, value)
        self.network = self._stack(network_tasks)
        for fact in self.network:
            problem.set_initial_value(fact, True)
        problem.add_goal(self._top(self._slots[0]))
        for goal in htn.goals:
            problem.add_goal(goal)
        return problem

    def _expansion(self, method) -> _Expansion:
        return _Expansion(
            method.name,
            method.achieved_task.task.name,
            tuple(method.achieved_task.parameters),
            tuple(method.parameters),
            (*method.preconditions, *method.non_temporal_constraints()),
            tuple(ordered(method, f"method {method.name}")),
        )

    def _pending_fluent(self, problem: Problem, name: str, parameters: Sequence[Parameter]) -> Fluent:
        """The fluent `(name args slot)`: a task or action waiting in a slot."""
        signature = OrderedDict((p.name, p.type) for p in parameters)
        signature[fresh("s", set(signature))] = self._slot_type
        fluent = Fluent(fresh(name, self._names), BoolType(), signature, self.htn.environment)
        return problem.add_fluent(fluent, default_initial_value=False)

    def _stack(self, network: Sequence[tuple[str, tuple]]) -> tuple[FNode, ...]:
        """The initial facts that put `network` (task names and arguments) on the stack, first task on top."""
        facts = [
            self._pending[name](*args, self._slots[position])
            for position, (name, args) in enumerate(reversed(network), start=1)
        ]
        return (*facts, self._top(self._slots[len(network)]))

    def network_facts(self, network: Sequence[tuple[str, tuple[str, ...]]]) -> tuple[FNode, ...] | None:
        """The initial facts for another task network of the same hierarchy (task names, object names),
        so a new goal rewrites the state instead of a new encoding; None when the stack is too shallow."""
        nodes = {t.name: t for t in self.htn.tasks}
        if stack_depth(self.htn, [nodes[name] for name, _ in network]) > self.depth:
            return None
        objects = self.problem.object
        return self._stack([(name, tuple(objects(a) for a in args)) for name, args in network])

    def _action(self, name: str, parameters: Sequence[Parameter], kind: str, origin: str) -> InstantaneousAction:
        action = InstantaneousAction(
            fresh(name, self._names), OrderedDict((p.name, p.type) for p in parameters), self.htn.environment
        )
        self._origin[action.name] = (kind, origin)
        return action

    def _primitive(self, action: InstantaneousAction, i: int) -> InstantaneousAction:
        encoded = self._action(f"{action.name}_s{i}", action.parameters, "action", action.name)
        env = self.htn.environment
        subst = {env.expression_manager.ParameterExp(p): encoded.parameter(p.name) for p in action.parameters}
        here, below = self._slots[i], self._slots[i - 1]
        own = self._pending[action.name](*(encoded.parameter(p.name) for p in action.parameters), here)
        for pre in action.preconditions:
            encoded.add_precondition(env.substituter.substitute(pre, subst))
        encoded.add_precondition(self._top(here))
        encoded.add_precondition(own)
        for eff in action.effects:
            fluent, value, condition = (
                env.substituter.substitute(e, subst) for e in (eff.fluent, eff.value, eff.condition)
            )
            add_effect(encoded, eff, fluent, value, condition)
        encoded.add_effect(own, False)
        encoded.add_effect(self._top(here), False)
        encoded.add_effect(self._top(below), True)
        return encoded

    def _method(self, expansion: _Expansion, i: int) -> InstantaneousAction:
        encoded = self._action(f"method_{expansion.name}_s{i}", expansion.parameters, expansion.kind, expansion.name)
        env = self.htn.environment
        em = env.expression_manager
        subst = {em.ParameterExp(p): encoded.parameter(p.name) for p in expansion.parameters}
        task_args = [env.substituter.substitute(em.ParameterExp(p), subst) for p in expansion.task_args]
        here = self._slots[i]
        own = self._pending[expansion.task](*task_args, here)
        for pre in expansion.conditions:
            encoded.add_precondition(env.substituter.substitute(pre, subst))
        encoded.add_precondition(self._top(here))
        encoded.add_precondition(own)
        subs = expansion.subtasks
        pushed = [
            self._pending[sub.task.name](*(env.substituter.substitute(a, subst) for a in sub.parameters), slot)
            for slot, sub in zip(self._slots[i:], reversed(subs))
        ]
        if own not in pushed:  # a task that re-pushes itself in place stays
            encoded.add_effect(own, False)
        for fact in pushed:  # x_k goes where the task was, x_1 on the new top
            encoded.add_effect(fact, True)
        new_top = i - 1 if not subs else i + len(subs) - 1
        if new_top != i:
            encoded.add_effect(self._top(here), False)
            encoded.add_effect(self._top(self._slots[new_top]), True)
        return encoded

    # ---- decoding -----------------------------------------------------------------------------
    def decode(self, plan: SequentialPlan) -> Decoded:
        """Primitive steps without slots, and the method trace in the order applied (the root left out)."""
        steps, methods = [], []
        for inst in plan.actions:
            args = tuple(str(p) for p in inst.actual_parameters)
            kind, name = self._origin[inst.action.name]
            if kind == "action":
                steps.append(PlanStep(name, args))
            elif kind == "method":
                methods.append(f"{name}({', '.join(args)})")
        return Decoded(tuple(steps), tuple(methods))
