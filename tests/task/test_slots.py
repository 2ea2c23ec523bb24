"""A phase's places planned over a fixed pool of areas: one preparation for a whole mission."""

from __future__ import annotations

import pytest

from oceanplan.errors import InvalidPlanError
from oceanplan.task import pddl_io
from oceanplan.task.places import with_places
from oceanplan.task.session import PlanningSession
from oceanplan.task.slots import POOL_STEP, PlacePool
from oceanplan.task.statetext import parse_task
from oceanplan.types import PlanStep


def _base():
    return pddl_io.read_problem(pddl_io.default_domain(), pddl_io.default_problem())


def _phase(base, names: list[str], init: str, goal: str):
    return parse_task(init, goal, with_places(base, names))


def test_the_pool_renames_places_in_and_plans_back_out():
    base = _base()
    pool = PlacePool(base)
    problem, task = pool.enter(
        ("region_4_2", "region_7_7"), _phase(base, ["region_4_2", "region_7_7"], "", "(explored region_7_7)")
    )
    areas = [o.name for o in problem.all_objects if o.type.name == "area"]
    assert len(areas) == POOL_STEP
    assert [str(g) for g in task.s_goal] == ["(explored pool_area_1)"]
    steps, methods = pool.leave(
        (PlanStep("navigate", ("ecomapper", "pool_area_1")),), ("explore_navigate(pool_area_1, ecomapper)",)
    )
    assert steps == (PlanStep("navigate", ("ecomapper", "region_7_7")),)
    assert methods == ("explore_navigate(region_7_7, ecomapper)",)
    with pytest.raises(InvalidPlanError, match="pool_area_5"):  # a pool area this phase did not use
        pool.leave((PlanStep("navigate", ("ecomapper", "pool_area_5")),), ())
    again, _ = pool.enter(("region_1_1",), _phase(base, ["region_1_1"], "", "(explored region_1_1)"))
    assert again is problem  # fewer places: the same problem
    bigger, _ = pool.enter(tuple(f"r{i}" for i in range(POOL_STEP + 1)), _phase(base, ["r0"], "", "(explored r0)"))
    assert bigger is not problem and sum(o.type.name == "area" for o in bigger.all_objects) == 2 * POOL_STEP


@pytest.mark.parametrize("htn", [False, True])
def test_phases_with_new_places_and_goals_reuse_one_preparation(htn):
    base = _base()
    phases = [
        (["region_1_1", "region_2_2"], "", "(explored region_2_2) (detected warship)"),
        (
            ["region_3_3", "region_1_1", "region_9_9"],
            "(explored region_1_1)",
            "(explored region_9_9) (detected glider)",
        ),
        (["region_5_5"], "(detected warship)", "(reported warship)"),
        (["region_6_6", "region_7_7"], "", "(explored region_6_6) (detected warship)"),
    ]
    with PlanningSession(base, htn=htn) as session:
        prepared = None
        for i, (names, init, goal) in enumerate(phases):
            task = _phase(base, names, init, goal)
            plan = session.solve(task, places=tuple(names))
            with PlanningSession(with_places(base, names), htn=htn) as fresh:
                expected = fresh.solve(task)
            assert plan.steps == expected.steps, (i, goal)
            assert plan.valid
            if htn:
                assert plan.methods == expected.methods
            if i == 0:
                prepared = session._prepared
            assert session._prepared is prepared, "a new phase must not prepare the problem again"


@pytest.mark.parametrize("htn", [False, True])
def test_a_goal_any_area_serves_still_goes_to_one_of_the_phases_places(htn):
    base = _base()
    names = ["region_1_1", "region_2_2"]
    with PlanningSession(base, htn=htn) as session:
        session.solve(_phase(base, names, "", "(explored region_2_2) (detected warship)"), places=tuple(names))
        plan = session.solve(_phase(base, names, "(explored region_2_2)", "(reported warship)"), places=tuple(names))
        pooled = session._prepared
        later = session.solve(_phase(base, names, "", "(explored region_1_1) (detected warship)"), places=tuple(names))
    assert plan.steps[0].action == "navigate" and plan.steps[0].args[1] == "region_1_1"
    assert plan.valid and later.valid
    assert session._prepared is pooled  # the pool's preparation outlives the phase solved on its own
