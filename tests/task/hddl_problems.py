"""Small hierarchical problems for the tests: IPC 2020 files (the copies unified-planning's package installs
with its own tests), and ones built in code."""

from __future__ import annotations

from pathlib import Path

import unified_planning
from unified_planning.model.htn import HierarchicalProblem, Method, Task
from unified_planning.shortcuts import BoolType, Fluent, InstantaneousAction, Not, Object, UserType

from oceanplan.task.pddl_io import read_problem

HDDL = Path(unified_planning.__file__).parent / "test" / "hddl"
TRANSPORT_PLAN = (
    "drive(truck_0, city_loc_2, city_loc_1)",
    "pick_up(truck_0, city_loc_1, package_0, capacity_0, capacity_1)",
    "drive(truck_0, city_loc_1, city_loc_0)",
    "drop(truck_0, city_loc_0, package_0, capacity_0, capacity_1)",
    "drive(truck_0, city_loc_0, city_loc_1)",
    "pick_up(truck_0, city_loc_1, package_1, capacity_0, capacity_1)",
    "drive(truck_0, city_loc_1, city_loc_2)",
    "drop(truck_0, city_loc_2, package_1, capacity_0, capacity_1)",
)


def ipc(domain: str) -> tuple[Path, Path]:
    """The domain and first problem files of one IPC 2020 total-order domain."""
    folder = HDDL / f"2020-to-{domain}"
    return folder / "domain.hddl", folder / "instance.1.pb.hddl"


def read_ipc(domain: str) -> HierarchicalProblem:
    htn = read_problem(*ipc(domain))
    assert isinstance(htn, HierarchicalProblem)
    return htn


def walk(ordered: bool = True, network_variable: bool = False) -> HierarchicalProblem:
    """A walker on a line a - b - c and a task `goto(l)`; its `step` method's two subtasks are
    ordered or not; the initial task network is `goto(c)`, or `goto(?x)` with `?x != a` and `?x != b`."""
    htn = HierarchicalProblem("walk")
    place = UserType("place")
    at, road = Fluent("at", BoolType(), l=place), Fluent("road", BoolType(), a=place, b=place)
    htn.add_fluent(at, default_initial_value=False)
    htn.add_fluent(road, default_initial_value=False)
    a, b, c = (Object(n, place) for n in "abc")
    htn.add_objects([a, b, c])
    move = InstantaneousAction("move", x=place, y=place)
    move.add_precondition(at(move.x))
    move.add_precondition(road(move.x, move.y))
    move.add_effect(at(move.x), False)
    move.add_effect(at(move.y), True)
    htn.add_action(move)
    goto = Task("goto", l=place)
    htn.add_task(goto)
    there = Method("there", l=place)
    there.set_task(goto, there.l)
    there.add_precondition(at(there.l))
    htn.add_method(there)
    step = Method("step", x=place, y=place, l=place)
    step.set_task(goto, step.l)
    step.add_precondition(Not(at(step.l)))
    first, rest = step.add_subtask(move, step.x, step.y), step.add_subtask(goto, step.l)
    if ordered:
        step.set_ordered(first, rest)
    htn.add_method(step)
    htn.set_initial_value(at(a), True)
    for x, y in ((a, b), (b, c)):
        htn.set_initial_value(road(x, y), True)
    if network_variable:
        x = htn.task_network.add_variable("x", place)
        htn.task_network.add_subtask(goto, x)
        htn.task_network.add_constraint(Not(htn.environment.expression_manager.Equals(x, a)))
        htn.task_network.add_constraint(Not(htn.environment.expression_manager.Equals(x, b)))
    else:
        htn.task_network.add_subtask(goto, c)
    return htn
