"""Solve a hierarchical problem of its own (an HDDL pair): natively, or through the STRIPS encoding.

aries searches the hierarchy itself (a problem it does not support is refused, naming the features
it lacks). Every other engine solves `HTNEncoding`'s classical problem, compiled to what it supports
(`compilation.for_engine`). The encoding needs a stack depth: a non-recursive hierarchy has an exact
bound, so one depth is tried and a failure there is final; a recursive one has none, so the depths of
`htn_encoding.depths` (8, 16, 32, ... up to 128) are tried in turn until a plan, the time limit, or
the last depth (or just the one given). Whatever the engine,
a plan is returned only if it runs (`SequentialPlanValidator` on the primitive actions) and is a
decomposition of the initial task network (`refinement`), so an empty or cut plan is an error.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

from unified_planning.engines import Engine, PlanGenerationResultStatus, ValidationResultStatus
from unified_planning.engines.results import POSITIVE_OUTCOMES
from unified_planning.model import Problem
from unified_planning.model.htn import HierarchicalProblem
from unified_planning.plans import ActionInstance, SequentialPlan
from unified_planning.shortcuts import PlanValidator

from oceanplan.errors import InvalidPlanError, NoPlanError
from oceanplan.task import engines
from oceanplan.task.compilation import for_engine, unsupported
from oceanplan.task.hierarchy import check_total_order, flat_copy, recursive_tasks
from oceanplan.task.htn_encoding import HTNEncoding, depths
from oceanplan.task.refinement import require_decomposition
from oceanplan.types import Plan, PlanStep, Timings

UNSOLVED = (PlanGenerationResultStatus.UNSOLVABLE_PROVEN, PlanGenerationResultStatus.UNSOLVABLE_INCOMPLETELY)
"""The statuses after which a deeper stack is worth a try."""


@dataclass(frozen=True)
class HTNSolution:
    """A validated plan of a hierarchical problem; the stack depth and classical problem of the encoding
    that gave it (None when the engine solved the hierarchy natively)."""

    plan: Plan
    stack_depth: int | None = None
    encoded: Problem | None = None


def solve_htn(
    htn: HierarchicalProblem,
    planner: str,
    *,
    stack_depth: int | None = None,
    timeout: float | None = None,
    parse_s: float = 0.0,
) -> HTNSolution:
    """A validated plan for `htn` with `planner`; no plan raises NoPlanError, a wrong one InvalidPlanError."""
    check_total_order(htn)
    found = engines.spec(planner)
    deadline = None if timeout is None else time.perf_counter() + timeout
    flat = flat_copy(htn)
    with engines.open_engine(planner) as engine:
        if found.hierarchical:
            kind = htn.kind
            if not type(engine).supports(kind):
                raise unsupported(engine, kind, planner, "this hierarchical problem natively")
            engine.skip_checks = True
            t0 = time.perf_counter()
            result = engines.solve(engine, found, htn, timeout)
            search_s = time.perf_counter() - t0
            if result.status not in POSITIVE_OUTCOMES:
                raise engines.refusal(result, planner) or _no_plan(planner, result.status, "")
            plan = _validated(htn, flat, planner, result.plan.action_plan.actions, Timings(parse_s, 0.0, search_s))
            return HTNSolution(plan)
        return _encoded(htn, flat, engine, found, planner, stack_depth, deadline, parse_s)


def _encoded(
    htn: HierarchicalProblem,
    flat: Problem,
    engine: Engine,
    found: engines.EngineSpec,
    planner: str,
    stack_depth: int | None,
    deadline: float | None,
    parse_s: float,
) -> HTNSolution:
    """Solve the encoding at each stack depth in turn until a plan (see the module's docstring)."""
    compile_s = search_s = 0.0
    status, tried = PlanGenerationResultStatus.UNSOLVABLE_INCOMPLETELY, list[int]()
    for depth in depths(htn, stack_depth):
        left = None if deadline is None else deadline - time.perf_counter()
        if left is not None and left <= 0:
            status = PlanGenerationResultStatus.TIMEOUT
            break
        t0 = time.perf_counter()
        encoding = HTNEncoding(htn, depth)
        compiled = for_engine(encoding.problem, engine, planner)
        problem, back = compiled.problem, compiled.back
        engine.skip_checks = True  # for_engine checked the kind; UP would recompute it per solve
        t1 = time.perf_counter()
        result = engines.solve(engine, found, problem, left)
        t2 = time.perf_counter()
        compile_s, search_s, status = compile_s + t1 - t0, search_s + t2 - t1, result.status
        tried.append(depth)
        if status in POSITIVE_OUTCOMES:
            solved = result.plan if back is None else result.plan.replace_action_instances(back)
            steps = encoding.decode(solved).steps
            actions = [ActionInstance(flat.action(s.action), [flat.object(a) for a in s.args]) for s in steps]
            plan = _validated(htn, flat, planner, actions, Timings(parse_s, compile_s, search_s))
            return HTNSolution(plan, depth, encoding.problem)
        error = engines.refusal(result, planner)
        if error is not None:
            raise error
        if status not in UNSOLVED:
            break
    bound = not recursive_tasks(htn) and stack_depth is None
    where = f"stack depth {tried[-1]}" if len(tried) == 1 else f"stack depths {', '.join(map(str, tried))}"
    deeper = "" if bound or not tried else "; a deeper stack may hold one (--stack-depth N)"
    raise _no_plan(planner, status, f" at {where}{deeper}" if tried else "", proven=bound)


def _no_plan(planner: str, status: PlanGenerationResultStatus, where: str, proven: bool = False) -> NoPlanError:
    proven = proven and status == PlanGenerationResultStatus.UNSOLVABLE_PROVEN
    if status == PlanGenerationResultStatus.TIMEOUT:
        why = "no plan within the time limit"
    elif proven:
        why = "the task network has no decomposition (proven)"
    else:
        why = "search ended without a plan and without a proof"
    return NoPlanError(f"{why} (planner {planner}, status {status.name}{where})", proven=proven)


def _validated(htn: HierarchicalProblem, flat: Problem, planner: str, actions, timings: Timings) -> Plan:
    """The plan, once it runs on the primitive problem and decomposes the initial task network; its
    methods are the decomposition the check found (in the order applied), whatever the engine reported."""
    t0 = time.perf_counter()
    plan = SequentialPlan(list(actions), environment=flat.environment)
    with PlanValidator(name="sequential_plan_validator") as validator:
        verdict = validator.validate(flat, plan)
    if verdict.status != ValidationResultStatus.VALID:
        raise InvalidPlanError(f"planner {planner} returned a plan that does not run: {verdict.reason}")
    steps = tuple(PlanStep(a.action.name, tuple(str(p) for p in a.actual_parameters)) for a in plan.actions)
    methods = require_decomposition(htn, flat, steps, planner)
    validate_s = time.perf_counter() - t0
    return Plan(steps, planner, True, dataclasses.replace(timings, validate_s=validate_s), methods)
