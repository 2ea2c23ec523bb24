"""Facts about a hierarchy: total order (a partial one refused by name), recursion, yields, fresh names."""

from __future__ import annotations

import pytest
from unified_planning.model.htn import HierarchicalProblem, Task

from oceanplan.errors import InputError
from oceanplan.task.hierarchy import NEVER, check_total_order, flat_copy, fresh, min_yield, ordered, recursive_tasks
from tests.task.hddl_problems import read_ipc, walk


def test_ordered_follows_the_ordering_constraints_not_the_listing():
    transport = read_ipc("Transport")
    deliver = next(m for m in transport.methods if m.name == "m_deliver_ordering_0")
    assert [s.task.name for s in ordered(deliver, "m")] == ["get_to", "load", "get_to", "unload"]


def test_a_partial_order_is_refused_with_the_method_named():
    with pytest.raises(InputError, match="method step is partially ordered; oceanplan plans totally ordered HTNs"):
        check_total_order(walk(ordered=False))


def test_recursive_tasks_and_least_yields():
    transport = read_ipc("Transport")
    assert recursive_tasks(transport) == {"get_to"}
    assert recursive_tasks(read_ipc("Childsnack")) == set()
    yields = min_yield(transport)
    assert yields["get_to"] == 1 and yields["deliver"] == 4 and yields["drive"] == 1
    assert min_yield(walk())["goto"] == 0


def test_a_task_without_methods_never_yields():
    bare = HierarchicalProblem("bare")
    bare.add_task(Task("idle"))
    assert min_yield(bare) == {"idle": NEVER}


def test_flat_copy_keeps_actions_objects_and_state():
    htn = read_ipc("Transport")
    flat = flat_copy(htn)
    assert [a.name for a in flat.actions] == [a.name for a in htn.actions]
    assert flat.explicit_initial_values == htn.explicit_initial_values
    assert not flat.kind.has_hierarchical()


def test_fresh_names_avoid_the_taken_ones():
    taken = {"slot", "slot_"}
    assert fresh("slot", taken) == "slot__" and "slot__" in taken
    assert fresh("top", taken) == "top"
