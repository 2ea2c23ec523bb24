"""Hierarchical decomposition of a many-target survey into one small sub-problem per target.

The paper's argument for the hierarchy: a flat problem that reports N targets grows the search
with every target (pyperplan needs about a minute for 100), while the HTN's `mission(t)` tasks
do not interact once the targets are detected. Each target is planned alone in a one-target
sub-problem (kept in one session, so only its state changes between targets); the composed plan
is validated once against the full flat problem.
"""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Sequence

from unified_planning.model import Problem
from unified_planning.plans import ActionInstance, SequentialPlan

from oceanplan.task.problem import with_objects, with_task
from oceanplan.task.session import PlanningSession
from oceanplan.types import Literal, Plan, PlanningTask, PlanStep, Timings


def _one_target(base: Problem, slot: str) -> Problem:
    """`base` with all target objects replaced by a single one named `slot`."""
    return with_objects(base, "target", [slot], "one-target")


def survey_targets(base: Problem, task: PlanningTask, planner: str = "pyperplan") -> Plan:
    """Plan `task` (goal: report several targets) target by target; the whole plan is validated."""
    t0 = time.perf_counter()
    targets = [g.args[0] for g in task.s_goal if g.predicate == "reported"]
    slot = "target_slot"
    sub = _one_target(base, slot)
    steps: list[PlanStep] = []
    search_s = 0.0
    names = {o.name for o in base.objects(base.user_type("target"))}
    shared = tuple(lit for lit in task.s_init if not names.intersection(lit.args))
    own: dict[str, list[Literal]] = defaultdict(list)
    for lit in task.s_init:
        for arg in names.intersection(lit.args):
            own[arg].append(_rename(lit, arg, slot))
    with PlanningSession(sub, planner, validate=False) as session:
        for target in targets:
            plan = session.solve(PlanningTask((*shared, *own[target]), (Literal("reported", (slot,)),)))
            search_s += plan.timings.search_s
            steps += [PlanStep(s.action, tuple(target if a == slot else a for a in s.args)) for s in plan.steps]
        compile_s = time.perf_counter() - t0 - search_s
        t1 = time.perf_counter()
        full = with_task(base, task)
        session.check(full, _instances(full, steps))
    return Plan(
        tuple(steps),
        planner,
        True,
        Timings(0.0, compile_s, search_s, time.perf_counter() - t1),
        tuple(f"mission({t})" for t in targets),
    )


def _rename(literal: Literal, target: str, slot: str) -> Literal:
    return Literal(literal.predicate, tuple(slot if a == target else a for a in literal.args), literal.positive)


def _instances(problem: Problem, steps: Sequence[PlanStep]) -> SequentialPlan:
    return SequentialPlan(
        [ActionInstance(problem.action(s.action), [problem.object(a) for a in s.args]) for s in steps],
        environment=problem.environment,
    )
