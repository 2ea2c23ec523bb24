"""What the encoding and the refinement check both need to know of a hierarchical problem.

Both walk task networks in their total order, so a partially ordered method or initial task network
is refused here, once, with a message naming it: oceanplan plans totally ordered HTNs only (aries
could search a partial order, but no plan of it could be checked as a decomposition).
"""

from __future__ import annotations

from collections.abc import Iterable

from unified_planning.model import Fluent, Problem
from unified_planning.model.htn import HierarchicalProblem, Method, Subtask, Task
from unified_planning.model.htn.task_network import AbstractTaskNetwork

from oceanplan.errors import InputError

NEVER = 1 << 30
"""The yield of a task that cannot be decomposed at all: more than any plan has steps."""


def ordered(network: AbstractTaskNetwork, what: str) -> list[Subtask]:
    """The subtasks of a method or task network in their total order; a partial order is an InputError."""
    subtasks = network.subtasks
    if len(subtasks) <= 1:
        return list(subtasks)
    order = network.total_order()
    if order is None:
        raise InputError(
            f"{what} is partially ordered; oceanplan plans totally ordered HTNs only "
            "(the STRIPS encoding and the refinement check follow one order)",
            where="htn",
        )
    by_id = {s.identifier: s for s in subtasks}
    return [by_id[i] for i in order]


def check_total_order(htn: HierarchicalProblem) -> None:
    """Refuse, naming the first culprit, a hierarchy with a partially ordered network or method."""
    ordered(htn.task_network, "the initial task network")
    for method in htn.methods:
        ordered(method, f"method {method.name}")


def methods_of(htn: HierarchicalProblem) -> dict[str, list[Method]]:
    """The methods of each compound task, by task name, in the file's order."""
    found: dict[str, list[Method]] = {t.name: [] for t in htn.tasks}
    for method in htn.methods:
        found[method.achieved_task.task.name].append(method)
    return found


def recursive_tasks(htn: HierarchicalProblem) -> set[str]:
    """The compound tasks that can reach themselves through their methods (so no stack bound exists)."""
    below: dict[str, set[str]] = {t.name: set() for t in htn.tasks}
    for method in htn.methods:
        below[method.achieved_task.task.name] |= {s.task.name for s in method.subtasks if isinstance(s.task, Task)}
    reach = {name: set(subs) for name, subs in below.items()}
    changed = True
    while changed:
        changed = False
        for seen in reach.values():
            more = set().union(*(reach[s] for s in seen)) - seen
            if more:
                seen |= more
                changed = True
    return {name for name, seen in reach.items() if name in seen}


def min_yield(htn: HierarchicalProblem) -> dict[str, int]:
    """The fewest primitive actions each task can decompose into, method preconditions ignored: a
    bound the refinement check prunes with (a stack that must yield more than the plan has left).
    A task no method can ever finish keeps `NEVER`."""
    best: dict[str, int] = {a.name: 1 for a in htn.actions} | {t.name: NEVER for t in htn.tasks}
    changed = True
    while changed:
        changed = False
        for method in htn.methods:
            name = method.achieved_task.task.name
            cost = min(NEVER, sum(best[s.task.name] for s in method.subtasks))
            if cost < best[name]:
                best[name], changed = cost, True
    return best


def copy_classical(source: Problem, target: Problem) -> None:
    """Give `target` the fluents (with their defaults), objects, actions and initial state of `source`: the
    classical part a flat problem and a hierarchical one share."""
    for fluent in source.fluents:
        target.add_fluent(fluent, default_initial_value=source.fluents_defaults.get(fluent))
    target.add_objects(source.all_objects)
    target.add_actions(source.actions)
    for fluent_exp, value in source.explicit_initial_values.items():
        target.set_initial_value(fluent_exp, value)


def flat_copy(htn: HierarchicalProblem) -> Problem:
    """The classical problem under the hierarchy: its fluents, objects, actions, state and goal."""
    flat = Problem(f"{htn.name}-primitive", environment=htn.environment)
    copy_classical(htn, flat)
    for goal in htn.goals:
        flat.add_goal(goal)
    return flat


def names_in(htn: HierarchicalProblem) -> set[str]:
    """Every name the problem defines, parameters included, so an encoding can pick fresh ones (a
    constant named like a parameter is read as the parameter by pyperplan's grounder)."""
    groups: Iterable[Iterable] = (htn.fluents, htn.actions, htn.tasks, htn.methods, htn.all_objects, htn.user_types)
    names = {item.name for group in groups for item in group}
    for node in (*htn.actions, *htn.tasks, *htn.methods, *htn.fluents):
        names |= {p.name for p in (node.signature if isinstance(node, Fluent) else node.parameters)}
    return names | {v.name for v in htn.task_network.variables}


def fresh(name: str, taken: set[str]) -> str:
    """`name`, or `name_`, `name__`, ... : the first not in `taken` (which it joins)."""
    while name in taken:
        name += "_"
    taken.add(name)
    return name
