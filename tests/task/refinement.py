"""An HTN refinement checker independent of the STRIPS encoding, used by the tests.

It searches for a decomposition of the initial task network whose primitive actions are exactly the
given plan, checking method preconditions and action applicability in the state as it evolves.
"""

from __future__ import annotations

import itertools

from unified_planning.model import Problem
from unified_planning.model.htn import HierarchicalProblem
from unified_planning.model.walkers import StateEvaluator
from unified_planning.shortcuts import SequentialSimulator

from oceanplan.types import PlanStep


def is_refinement(htn: HierarchicalProblem, flat: Problem, steps: tuple[PlanStep, ...]) -> bool:
    env = flat.environment
    evaluator = StateEvaluator(flat)
    with SequentialSimulator(flat) as sim:

        def holds(expr, binding, state) -> bool:
            ground = env.substituter.substitute(expr, binding)
            return evaluator.evaluate(ground, state).bool_constant_value()

        def expand(stack: list, i: int, state) -> bool:
            if not stack:
                return i == len(steps)
            (node, args), rest = stack[0], stack[1:]
            if node.name in {a.name for a in flat.actions}:
                if i >= len(steps) or steps[i] != PlanStep(node.name, tuple(o.name for o in args)):
                    return False
                action = flat.action(node.name)
                if not sim.is_applicable(state, action, args):
                    return False
                return expand(rest, i + 1, sim.apply(state, action, args))
            for method in (m for m in htn.methods if m.achieved_task.task.name == node.name):
                bound = dict(zip(method.achieved_task.parameters, args))
                free = [p for p in method.parameters if p not in bound]
                for values in itertools.product(*(list(flat.objects(p.type)) for p in free)):
                    binding_objs = {**bound, **dict(zip(free, values))}
                    binding = {
                        env.expression_manager.ParameterExp(p): env.expression_manager.ObjectExp(o)
                        for p, o in binding_objs.items()
                    }
                    if not all(holds(pre, binding, state) for pre in method.preconditions):
                        continue
                    subs = [(s.task, [binding_objs[a.parameter()] for a in s.parameters]) for s in method.subtasks]
                    if expand(subs + rest, i, state):
                        return True
            return False

        network = [(s.task, [a.object() for a in s.parameters]) for s in htn.task_network.subtasks]
        return expand(network, 0, sim.get_initial_state())
