"""The paper's HTN methods over the AUV domain, as a unified-planning hierarchical model.

Tasks and their methods (totally ordered):

    mission(t)  -- recover                          when (replanned)
                -- survey(t)                        when the target is detected
                -- search(t), survey(t)             otherwise
    search(t)   -- (nothing)                        when detected
                -- explore(a), sense(auv, t)        when not detected and area a unexplored
    explore(a)  -- navigate(auv, a)                 when a is unexplored
                -- (nothing)                        when explored
    survey(t)   -- approach(t), capture(t), report(t)    when not yet approached
                -- capture(t), report(t)                 when approached, not captured
                -- report(t)                            when captured, not reported
                -- (nothing)                            when reported
    recover     -- rescue(auv)                      when (replanned)

The initial task network comes from the goal: (reported t) → mission(t), (detected t) → search(t),
(explored a) → explore(a), (rescued auv) → recover.
"""

from __future__ import annotations

from unified_planning.model import Problem
from unified_planning.model.htn import HierarchicalProblem, Method, Task

from oceanplan.errors import InputError
from oceanplan.task.problem import goal_of

GOAL_TASKS = {"reported": "mission", "detected": "search", "explored": "explore", "rescued": "recover"}


def _hierarchical_copy(problem: Problem) -> HierarchicalProblem:
    htn = HierarchicalProblem(f"{problem.name}-htn", environment=problem.environment)
    for fluent in problem.fluents:
        htn.add_fluent(fluent, default_initial_value=problem.fluents_defaults.get(fluent))
    htn.add_objects(problem.all_objects)
    htn.add_actions(problem.actions)
    for fluent_exp, value in problem.explicit_initial_values.items():
        htn.set_initial_value(fluent_exp, value)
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
    for task in (mission, search, explore, survey, recover):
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
    _method(htn, "survey_done", survey, ["t"], {"t": "target"}, [lambda p: f["reported"](p["t"])])
    _method(htn, "recover_rescue", recover, [], {"auv": "auv"}, [lambda p: f["replanned"]()], [(a["rescue"], ["auv"])])

    tasks = {t.name: t for t in (mission, search, explore, survey, recover)}
    made = []
    for literal in goal_of(problem):
        task_name = GOAL_TASKS.get(literal.predicate)
        if task_name is None or not literal.positive:
            raise InputError(
                f"the HTN has no task for goal {literal}; goals it decomposes: "
                + ", ".join(f"({p} ...) → {t}" for p, t in GOAL_TASKS.items()),
                where="s_goal",
            )
        args = literal.args if task_name != "recover" else ()
        made.append(htn.task_network.add_subtask(tasks[task_name], *(problem.object(x) for x in args)))
    htn.task_network.set_ordered(*made)
    return htn
