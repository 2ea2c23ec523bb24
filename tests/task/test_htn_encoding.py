"""The generic HTN → STRIPS encoding: stack depths, fresh names, a network with variables, refusals."""

from __future__ import annotations

import pytest
from unified_planning.model.htn import HierarchicalProblem
from unified_planning.shortcuts import UserType

from oceanplan.errors import InputError
from oceanplan.task.htn_encoding import HTNEncoding, depths, stack_depth
from oceanplan.task.limits import FIRST_DEPTH, LAST_DEPTH
from tests.task.hddl_problems import read_ipc, walk


def test_depths_are_the_bound_or_doubling_for_a_recursion():
    assert depths(read_ipc("Childsnack")) == [stack_depth(read_ipc("Childsnack"))]
    assert depths(read_ipc("Transport")) == [8, 16, 32, 64, 128]
    assert depths(read_ipc("Transport"), given=5) == [5]
    assert FIRST_DEPTH == 8 and LAST_DEPTH == 128


def test_a_recursive_hierarchy_has_no_computed_bound():
    with pytest.raises(InputError, match="task get_to is recursive"):
        stack_depth(read_ipc("Transport"))
    assert stack_depth(read_ipc("Transport"), cut=True) >= 2


def test_actions_are_ground_in_their_slot():
    encoding = HTNEncoding(read_ipc("Transport"), 4)
    names = {a.name for a in encoding.problem.actions}
    assert {"drive_s1", "drive_s4", "method_m_deliver_ordering_0_s1"} <= names
    assert "method_m_deliver_ordering_0_s2" not in names, "four subtasks from slot 2 need slot 5"
    assert all(p.type.name != "slot" for a in encoding.problem.actions for p in a.parameters)


def test_names_the_domain_uses_are_not_reused():
    htn = walk()
    htn.add_object("s1", htn.user_type("place"))  # an object named like a slot
    encoding = HTNEncoding(htn, 2)
    slots = [o.name for o in encoding.problem.all_objects if o.type.name.startswith("slot")]
    assert "s1" not in slots and "s1_" in slots


def test_a_type_named_slot_gets_another_slot_type():
    htn = HierarchicalProblem("clash")
    htn.add_object("x", UserType("slot"))
    assert HTNEncoding(htn, 1).problem.user_type("slot_") is not None


def test_an_initial_network_with_variables_is_one_root_task():
    encoding = HTNEncoding(walk(network_variable=True), 3)
    assert any(a.name.startswith("method_root_s1") for a in encoding.problem.actions)
    assert len(encoding.network) == 2  # the root task in slot 1, and top


def test_the_network_must_fit_the_stack():
    htn = read_ipc("Transport")
    with pytest.raises(InputError, match="the task network has 2 tasks but the stack only 1 slots"):
        HTNEncoding(htn, 1)


def test_a_partial_order_is_refused():
    with pytest.raises(InputError, match="partially ordered"):
        HTNEncoding(walk(ordered=False), 3)
