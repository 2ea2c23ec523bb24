"""Named places of the map as PDDL `area` objects, created per phase.

The belief map names fixed patches of seabed (`region_12_7`); each phase offers a few of them, and
the problem the LLM planner's s_init/s_goal is parsed against and the task planner solves holds
exactly those as its areas. Few objects keep grounding cheap; stable names keep `(explored
region_12_7)` meaning the same ground in every phase.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Sequence

from unified_planning.model import Problem

from oceanplan.task.problem import with_objects

AREA_TYPE = "area"
_CACHE: OrderedDict[tuple[int, tuple[str, ...]], tuple[Problem, Problem]] = OrderedDict()
_KEEP = 32


def with_places(base: Problem, names: Sequence[str]) -> Problem:
    """`base` with `names` as its only area objects (its other objects, fluents, actions, state and goals
    kept). The same base and names give the same problem object, so every stage of a phase shares it."""
    key = (id(base), tuple(names))
    hit = _CACHE.get(key)
    if hit is not None and hit[0] is base:
        _CACHE.move_to_end(key)
        return hit[1]
    area = base.user_type(AREA_TYPE)
    problem = with_objects(base, AREA_TYPE, names, "places")
    for fact, value in base.explicit_initial_values.items():
        if all(a.object().type != area for a in fact.args):
            problem.set_initial_value(fact, value)
    for goal in base.goals:
        problem.add_goal(goal)
    _CACHE[key] = (base, problem)
    if len(_CACHE) > _KEEP:
        _CACHE.popitem(last=False)
    return problem
