"""Compile a totally ordered HTN into a classical STRIPS problem a classical planner can solve.

After Alford, Kuter and Nau, "Translating HTNs to PDDL" (2009): the task network becomes a stack
of slots. `(top ?s)` marks the slot holding the next task, `(succ ?s1 ?s2)` orders the slots, and
each task `T(x)` waiting in slot `s` is a fact `(task_T x s)` (an action `a` waiting: `(do_a x s)`).

- A method for `T` with subtasks x1..xk is an action `method_<m>` that pops `T` from the top slot and
  pushes xk..x1, so that x1 is on top; its preconditions are the method's.
- A primitive action keeps its name, preconditions and effects, pops its own `do_` fact and moves
  `top` one slot down. No primitive runs unless the hierarchy put it on top of the stack.
- The goal is an empty stack: `(top s0)`. The stack depth is computed from the (non-recursive)
  method hierarchy, or given for recursive ones.

The plan maps back by dropping method actions (kept as the decomposition trace) and slot arguments.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import pairwise

from unified_planning.model import Action, FNode, InstantaneousAction, Object, Problem
from unified_planning.model.htn import HierarchicalProblem, Method, Task
from unified_planning.plans import SequentialPlan
from unified_planning.shortcuts import UserType

from oceanplan.errors import InputError
from oceanplan.types import PlanStep

METHOD_PREFIX = "method_"


@dataclass(frozen=True)
class Decoded:
    """A plan of the encoded problem, split into primitive steps and the methods that produced them."""

    steps: tuple[PlanStep, ...]
    methods: tuple[str, ...]


def stack_depth(htn: HierarchicalProblem, top: Sequence[Task | Action] | None = None) -> int:
    """Slots the stack can need for the network `top` (default: the problem's own): a bound computed
    over the method hierarchy, which must not recurse."""
    heights: dict[str, int] = {}

    def height(node, path: tuple[str, ...]) -> int:
        if isinstance(node, Action):
            return 1
        if node.name in path:
            raise InputError(f"task {node.name} is recursive; give an explicit stack depth", where="htn")
        if node.name not in heights:
            best = 1
            for method in (m for m in htn.methods if m.achieved_task.task == node):
                subs = [s.task for s in method.subtasks]
                for i, sub in enumerate(subs):
                    best = max(best, len(subs) - 1 - i + height(sub, (*path, node.name)))
            heights[node.name] = best
        return heights[node.name]

    if top is None:
        top = [s.task for s in htn.task_network.subtasks]
    return max((len(top) - 1 - i + height(t, ()) for i, t in enumerate(top)), default=0)


class HTNEncoding:
    """The classical problem for a hierarchical one, and the way back from its plans."""

    def __init__(self, htn: HierarchicalProblem, depth: int | None = None) -> None:
        if not htn.task_network.total_order() and len(htn.task_network.subtasks) > 1:
            raise InputError("only totally ordered task networks can be encoded", where="htn")
        self.htn = htn
        self.depth = stack_depth(htn) if depth is None else depth
        self.primitive = {a.name for a in htn.actions}
        self.problem = self._build()

    # ---- building -----------------------------------------------------------------------------
    def _build(self) -> Problem:
        htn, env = self.htn, self.htn.environment
        problem = Problem(f"{htn.name}-strips", environment=env)
        slot = UserType("slot")
        self._slot_type = slot
        for fluent in htn.fluents:
            problem.add_fluent(fluent, default_initial_value=htn.fluents_defaults.get(fluent))
        problem.add_objects(htn.all_objects)
        self._top = problem.add_fluent("top", s=slot, default_initial_value=False)
        self._succ = problem.add_fluent("succ", lower=slot, upper=slot, default_initial_value=False)
        self._pending = {}
        for task in htn.tasks:
            self._pending[task.name] = problem.add_fluent(
                f"task_{task.name}", default_initial_value=False, **{p.name: p.type for p in task.parameters}, s=slot
            )
        for action in htn.actions:
            self._pending[action.name] = problem.add_fluent(
                f"do_{action.name}", default_initial_value=False, **{p.name: p.type for p in action.parameters}, s=slot
            )
            problem.add_action(self._primitive(action))
        for method in htn.methods:
            problem.add_action(self._method(method))

        self._slots = [Object(f"s{i}", slot) for i in range(self.depth + 1)]
        problem.add_objects(self._slots)
        for lower, upper in pairwise(self._slots):
            problem.set_initial_value(self._succ(lower, upper), True)
        for fluent_exp, value in htn.explicit_initial_values.items():
            problem.set_initial_value(fluent_exp, value)
        network = htn.task_network.subtasks
        if len(network) > self.depth:
            raise InputError(f"the task network has {len(network)} tasks but the stack only {self.depth} slots")
        self.network = self._stack([(sub.task.name, tuple(sub.parameters)) for sub in network])
        for fact in self.network:
            problem.set_initial_value(fact, True)
        problem.add_goal(self._top(self._slots[0]))
        return problem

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

    def _primitive(self, action: InstantaneousAction) -> InstantaneousAction:
        params = {p.name: p.type for p in action.parameters}
        encoded = InstantaneousAction(action.name, **params, slot_=self._slot_type, below_=self._slot_type)
        env = self.htn.environment
        subst = {env.expression_manager.ParameterExp(p): encoded.parameter(p.name) for p in action.parameters}
        here, below = encoded.parameter("slot_"), encoded.parameter("below_")
        own = self._pending[action.name](*(encoded.parameter(p.name) for p in action.parameters), here)
        for pre in action.preconditions:
            encoded.add_precondition(env.substituter.substitute(pre, subst))
        encoded.add_precondition(self._top(here))
        encoded.add_precondition(self._succ(below, here))
        encoded.add_precondition(own)
        for eff in action.effects:
            fluent = env.substituter.substitute(eff.fluent, subst)
            encoded.add_effect(fluent, env.substituter.substitute(eff.value, subst))
        encoded.add_effect(own, False)
        encoded.add_effect(self._top(here), False)
        encoded.add_effect(self._top(below), True)
        return encoded

    def _method(self, method: Method) -> InstantaneousAction:
        env = self.htn.environment
        subs = list(method.subtasks)
        fresh = [f"n{i}_" for i in range(1, len(subs))]
        extra = {"slot_": self._slot_type} | {n: self._slot_type for n in fresh}
        if not subs:
            extra["below_"] = self._slot_type
        params = {p.name: p.type for p in method.parameters}
        encoded = InstantaneousAction(f"{METHOD_PREFIX}{method.name}", **params, **extra)
        subst = {env.expression_manager.ParameterExp(p): encoded.parameter(p.name) for p in method.parameters}
        here = encoded.parameter("slot_")
        task_args = [
            env.substituter.substitute(env.expression_manager.ParameterExp(p), subst)
            for p in method.achieved_task.parameters
        ]
        own = self._pending[method.achieved_task.task.name](*task_args, here)
        for pre in method.preconditions:
            encoded.add_precondition(env.substituter.substitute(pre, subst))
        encoded.add_precondition(self._top(here))
        encoded.add_precondition(own)
        chain = [here, *(encoded.parameter(n) for n in fresh)]
        for lower, upper in pairwise(chain):
            encoded.add_precondition(self._succ(lower, upper))
        encoded.add_effect(own, False)
        if not subs:
            below = encoded.parameter("below_")
            encoded.add_precondition(self._succ(below, here))
            encoded.add_effect(self._top(here), False)
            encoded.add_effect(self._top(below), True)
            return encoded
        # x_k goes where the task was, x_1 on the new top.
        for slot_param, sub in zip(chain, reversed(subs)):
            args = [env.substituter.substitute(arg, subst) for arg in sub.parameters]
            encoded.add_effect(self._pending[self._name(sub.task)](*args, slot_param), True)
        if len(chain) > 1:
            encoded.add_effect(self._top(here), False)
            encoded.add_effect(self._top(chain[-1]), True)
        return encoded

    @staticmethod
    def _name(node: Task | Action) -> str:
        return node.name

    # ---- decoding -----------------------------------------------------------------------------
    def decode(self, plan: SequentialPlan) -> Decoded:
        """Primitive steps without slot arguments, and the method trace in the order applied."""
        steps, methods = [], []
        for inst in plan.actions:
            args = tuple(str(p) for p in inst.actual_parameters)
            name = inst.action.name
            if name.startswith(METHOD_PREFIX):
                n_slots = sum(1 for p in inst.action.parameters if p.type == self._slot_type)
                methods.append(f"{name[len(METHOD_PREFIX) :]}({', '.join(args[: len(args) - n_slots])})")
            else:
                steps.append(PlanStep(name, args[:-2]))
        return Decoded(tuple(steps), tuple(methods))
