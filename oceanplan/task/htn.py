"""The paper's HTN methods over the AUV domain, as a unified-planning hierarchical model.

Tasks and their methods (totally ordered):

    mission(t)  -- recover                          when (replanned)
                -- survey(t)                        when the target is detected
                -- search(t), survey(t)             otherwise
    search(t)   -- (nothing)                        when detected
                -- explore(a), sense(auv, t)        when not detected and area a unexplored
    look(t, a)  -- explore(a)                       when detected
                -- explore(a), sense(auv, t)        when not detected, a unexplored (the heuristic's place)
                -- search(t)                        when not detected, a explored already
    explore(a)  -- navigate(auv, a)                 when a is unexplored
                -- (nothing)                        when explored
    survey(t)   -- approach(t), capture(t), report(t)    when not yet approached
                -- capture(t), report(t)                 when approached, not captured
                -- report(t)                            when captured, not reported
                -- (nothing)                            when reported
    reach(t)    -- (nothing)                        when approached
                -- approach(t)                      when detected, not approached
                -- search(t), approach(t)           when not detected
    recover     -- rescue(auv)                      when (replanned)

The initial task network comes from the goal, a task per literal in the goal's order: (reported t) →
mission(t), (detected t) → search(t), (approached t) → reach(t), (explored a) → explore(a), (rescued
auv) → recover. A compound command's outline, (reported t1) (reported t2), is thus the ordered
network mission(t1), mission(t2) (`oceanplan.mission.agenda`). But a goal pairing
one place with a target, (explored a) (detected t) — the LLM planner's "search place a for t" — is
look(t, a): the target is sensed for at that place, not at whichever unexplored area `search` would
pick after it.
"""

from __future__ import annotations

from collections.abc import Sequence

from unified_planning.model import Problem
from unified_planning.model.htn import HierarchicalProblem, Method, Task

from oceanplan.errors import InputError
from oceanplan.task.hierarchy import copy_classical
from oceanplan.task.problem import goal_of
from oceanplan.types import Literal

GOAL_TASKS = {
    "reported": "mission",
    "detected": "search",
    "approached": "reach",
    "explored": "explore",
    "rescued": "recover",
}


def _hierarchical_copy(problem: Problem) -> HierarchicalProblem:
    htn = HierarchicalProblem(f"{problem.name}-htn", environment=problem.environment)
    copy_classical(problem, htn)
    return htn


def _method(htn: HierarchicalProblem, name: str, task: Task, task_args: list[str], params: dict, pre=(), subs=()):
    """A totally ordered method; `pre` and `subs` are callables of the method's parameters."""
    method = Method(name, **{p: htn.user_type(t) for p, t in params.items()})
    method.set_task(task, *(method.parameter(a) for a in task_args))
    p = {n: method.parameter(n) for n in params}
    for cond in pre:
        method.add_precondition(cond(p))
    made = [method.add_subtask(target, *(p[a] for a in args)) for target, args in subs]
    method.set_ordered(*made)
    htn.add_method(method)


def auv_htn(problem: Problem) -> HierarchicalProblem:
    """The hierarchical version of `problem`: same fluents, objects, actions and state; goal → task network."""
    htn = _hierarchical_copy(problem)
    f = {fl.name: fl for fl in problem.fluents}
    a = {ac.name: ac for ac in problem.actions}
    em = problem.environment.expression_manager
    not_ = em.Not

    target, area = htn.user_type("target"), htn.user_type("area")
    mission, search, survey = Task("mission", t=target), Task("search", t=target), Task("survey", t=target)
    explore, recover = Task("explore", area=area), Task("recover")
    look, reach = Task("look", t=target, area=area), Task("reach", t=target)
    for task in (mission, search, look, reach, explore, survey, recover):
        htn.add_task(task)

    _method(htn, "mission_recover", mission, ["t"], {"t": "target"}, [lambda p: f["replanned"]()], [(recover, [])])
    _method(
        htn,
        "mission_survey",
        mission,
        ["t"],
        {"t": "target"},
        [lambda p: not_(f["replanned"]()), lambda p: f["detected"](p["t"])],
        [(survey, ["t"])],
    )
    _method(
        htn,
        "mission_search",
        mission,
        ["t"],
        {"t": "target"},
        [lambda p: not_(f["replanned"]()), lambda p: not_(f["detected"](p["t"]))],
        [(search, ["t"]), (survey, ["t"])],
    )
    _method(htn, "search_seen", search, ["t"], {"t": "target"}, [lambda p: f["detected"](p["t"])])
    _method(
        htn,
        "search_explore",
        search,
        ["t"],
        {"t": "target", "a": "area", "auv": "auv"},
        [lambda p: not_(f["detected"](p["t"])), lambda p: not_(f["explored"](p["a"]))],
        [(explore, ["a"]), (a["sense"], ["auv", "t"])],
    )
    _method(
        htn,
        "look_seen",
        look,
        ["t", "area"],
        {"t": "target", "area": "area"},
        [lambda p: f["detected"](p["t"])],
        [(explore, ["area"])],
    )
    _method(
        htn,
        "look_explore",
        look,
        ["t", "area"],
        {"t": "target", "area": "area", "auv": "auv"},
        [lambda p: not_(f["detected"](p["t"])), lambda p: not_(f["explored"](p["area"]))],
        [(explore, ["area"]), (a["sense"], ["auv", "t"])],
    )
    _method(
        htn,
        "look_elsewhere",
        look,
        ["t", "area"],
        {"t": "target", "area": "area"},
        [lambda p: not_(f["detected"](p["t"])), lambda p: f["explored"](p["area"])],
        [(search, ["t"])],
    )
    _method(
        htn,
        "explore_navigate",
        explore,
        ["area"],
        {"area": "area", "auv": "auv"},
        [lambda p: not_(f["explored"](p["area"]))],
        [(a["navigate"], ["auv", "area"])],
    )
    _method(htn, "explore_done", explore, ["area"], {"area": "area"}, [lambda p: f["explored"](p["area"])])
    _method(
        htn,
        "survey_full",
        survey,
        ["t"],
        {"t": "target"},
        [lambda p: not_(f["approached"](p["t"]))],
        [(a["approach"], ["t"]), (a["capture"], ["t"]), (a["report"], ["t"])],
    )
    _method(
        htn,
        "survey_close",
        survey,
        ["t"],
        {"t": "target"},
        [lambda p: f["approached"](p["t"]), lambda p: not_(f["captured"](p["t"]))],
        [(a["capture"], ["t"]), (a["report"], ["t"])],
    )
    _method(
        htn,
        "survey_captured",
        survey,
        ["t"],
        {"t": "target"},
        [lambda p: f["captured"](p["t"]), lambda p: not_(f["reported"](p["t"]))],
        [(a["report"], ["t"])],
    )
    _method(htn, "reach_done", reach, ["t"], {"t": "target"}, [lambda p: f["approached"](p["t"])])
    _method(
        htn,
        "reach_approach",
        reach,
        ["t"],
        {"t": "target"},
        [lambda p: f["detected"](p["t"]), lambda p: not_(f["approached"](p["t"]))],
        [(a["approach"], ["t"])],
    )
    _method(
        htn,
        "reach_search",
        reach,
        ["t"],
        {"t": "target"},
        [lambda p: not_(f["detected"](p["t"]))],
        [(search, ["t"]), (a["approach"], ["t"])],
    )
    _method(htn, "survey_done", survey, ["t"], {"t": "target"}, [lambda p: f["reported"](p["t"])])
    _method(htn, "recover_rescue", recover, [], {"auv": "auv"}, [lambda p: f["replanned"]()], [(a["rescue"], ["auv"])])

    tasks = {t.name: t for t in (mission, search, look, reach, explore, survey, recover)}
    made = [
        htn.task_network.add_subtask(tasks[name], *(problem.object(x) for x in args))
        for name, args in goal_network(goal_of(problem))
    ]
    htn.task_network.set_ordered(*made)
    return htn


def goal_network(goals: Sequence[Literal]) -> list[tuple[str, tuple[str, ...]]]:
    """The initial task network a goal decomposes into, as (task, argument names) in order."""
    places = [g.args[0] for g in goals if g.predicate == "explored" and g.positive]
    searched = [g for g in goals if g.predicate == "detected" and g.positive]
    network: list[tuple[str, tuple[str, ...]]] = []
    if len(places) == 1 and searched:  # "search place a for t": sense at a, then the rest of the goal
        network = [("look", (g.args[0], places[0])) for g in searched]
        goals = [g for g in goals if g.predicate not in ("explored", "detected") or not g.positive]
    for literal in goals:
        task_name = GOAL_TASKS.get(literal.predicate)
        if task_name is None or not literal.positive:
            raise InputError(
                f"the HTN has no task for goal {literal}; goals it decomposes: "
                + ", ".join(f"({p} ...) → {t}" for p, t in GOAL_TASKS.items()),
                where="s_goal",
            )
        network.append((task_name, literal.args if task_name != "recover" else ()))
    return network
