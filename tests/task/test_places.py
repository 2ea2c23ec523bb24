"""Named places as PDDL areas: the phase's problem holds exactly them, and plans go there."""

import pytest

from oceanplan.errors import InputError
from oceanplan.task import pddl_io
from oceanplan.task.places import with_places
from oceanplan.task.session import PlanningSession
from oceanplan.task.statetext import parse_task


def _base():
    return pddl_io.read_problem(pddl_io.default_domain(), pddl_io.default_problem())


def test_places_replace_the_areas_and_keep_the_rest():
    base = _base()
    problem = with_places(base, ["region_3_4", "region_9_1"])
    areas = [o.name for o in problem.all_objects if o.type.name == "area"]
    assert areas == ["region_3_4", "region_9_1"]
    assert {o.name for o in problem.all_objects if o.type.name == "target"} == {"warship", "glider", "coral_reef"}
    assert [a.name for a in problem.actions] == [a.name for a in base.actions]
    assert with_places(base, ["region_3_4", "region_9_1"]) is problem  # every stage of a phase shares it
    assert with_places(base, ["region_3_4"]) is not problem


def test_a_plan_navigates_to_the_named_place_and_the_session_follows_new_places():
    base = _base()
    with PlanningSession(base) as session:
        for names, goal in ((["region_1_1", "region_2_2"], "region_2_2"), (["region_5_5"], "region_5_5")):
            problem = with_places(base, names)
            task = parse_task(
                "(not (detected warship)) (explored region_1_1)"
                if "region_1_1" in names
                else "(not (detected warship))",
                f"(explored {goal}) (detected warship)",
                problem,
            )
            plan = session.solve(task, base=problem)
            assert [str(s) for s in plan.steps] == [f"navigate(ecomapper, {goal})", "sense(ecomapper, warship)"]
            assert plan.valid


def test_an_unknown_place_is_refused_by_the_parser():
    problem = with_places(_base(), ["region_1_1"])
    with pytest.raises(InputError, match="region_9_9"):
        parse_task("", "(explored region_9_9)", problem)
