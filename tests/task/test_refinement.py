"""The refinement check accepts a decomposition and rejects empty, cut, reordered and hierarchy-skipping plans."""

from __future__ import annotations

import pytest

from oceanplan.errors import InvalidPlanError
from oceanplan.task.hierarchy import flat_copy
from oceanplan.task.htn import auv_htn
from oceanplan.task.problem import with_task
from oceanplan.task.refinement import decomposition, require_decomposition
from oceanplan.task.statetext import parse_task
from oceanplan.types import PlanStep
from tests.task.hddl_problems import TRANSPORT_PLAN, read_ipc, walk


def steps(texts) -> tuple[PlanStep, ...]:
    out = []
    for text in texts:
        name, args = text.rstrip(")").split("(")
        out.append(PlanStep(name, tuple(a.strip() for a in args.split(",") if a.strip())))
    return tuple(out)


@pytest.fixture(scope="module")
def transport():
    htn = read_ipc("Transport")
    return htn, flat_copy(htn)


def test_a_decomposition_is_found_with_its_methods(transport):
    methods = decomposition(*transport, steps(TRANSPORT_PLAN))
    assert methods is not None and len(methods) == 10
    assert methods[0] == "m_deliver_ordering_0(city_loc_1, city_loc_0, package_0, truck_0)"


@pytest.mark.parametrize("length", [0, 1, 4, 7])
def test_an_empty_or_cut_plan_is_no_decomposition(transport, length):
    assert decomposition(*transport, steps(TRANSPORT_PLAN[:length])) is None


def test_a_plan_that_runs_in_another_order_is_no_decomposition(transport):
    # package 1 first: every action applies, but the network says package 0 first
    swapped = TRANSPORT_PLAN[:1] + TRANSPORT_PLAN[5:6] + TRANSPORT_PLAN[1:5] + TRANSPORT_PLAN[6:]
    assert decomposition(*transport, steps(swapped)) is None


def test_require_decomposition_names_the_planner_and_the_plan(transport):
    with pytest.raises(InvalidPlanError, match=r"planner aries returned \[no action\], which is not a decomposition"):
        require_decomposition(*transport, (), "aries")


def test_the_search_gives_up_loudly_past_its_budget(transport):
    with pytest.raises(InvalidPlanError, match="gave up"):
        decomposition(*transport, steps(TRANSPORT_PLAN), budget=3)


def test_a_network_with_variables_is_bound_by_its_constraints():
    htn = walk(network_variable=True)
    flat = flat_copy(htn)
    assert decomposition(htn, flat, steps(["move(a, b)", "move(b, c)"])) == (
        "step(a, b, c)",
        "step(b, c, c)",
        "there(c)",
    )
    assert decomposition(htn, flat, steps(["move(a, b)"])) is None, "x = b breaks the constraint x != b"


def test_the_auv_plan_that_skips_the_hierarchy_is_rejected(auv_problem):
    flat = with_task(auv_problem, parse_task("", "(reported warship)", auv_problem))
    htn = auv_htn(flat)
    cheat = steps(["navigate(ecomapper, left)", "sense(ecomapper, warship)", "approach(warship)", "report(warship)"])
    honest = cheat[:3] + steps(["capture(warship)", "report(warship)"])
    assert decomposition(htn, flat, cheat) is None
    assert decomposition(htn, flat, honest) is not None


def test_a_given_network_replaces_the_problems_own(auv_problem):
    flat = with_task(auv_problem, parse_task("(detected warship)", "(reported warship)", auv_problem))
    htn = auv_htn(flat)
    survey = next(t for t in htn.tasks if t.name == "survey")
    network = [(survey, [flat.object("warship")])]
    assert decomposition(htn, flat, steps(["approach(warship)", "capture(warship)", "report(warship)"]), network)
