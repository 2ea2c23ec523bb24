"""Hierarchical problems of their own, end to end: IPC 2020 files solved with the encoding and with
aries; a plan that is not a decomposition (empty, cut) is an error whatever the engine."""

from __future__ import annotations

import pytest
from unified_planning.engines import PlanGenerationResult, PlanGenerationResultStatus
from unified_planning.plans import HierarchicalPlan, SequentialPlan

from oceanplan.errors import InputError, InvalidPlanError, NoPlanError
from oceanplan.task import engines
from oceanplan.task.htn_solver import solve_htn
from tests.task.hddl_problems import TRANSPORT_PLAN, read_ipc, walk

needs_aries = pytest.mark.skipif(not engines.ENGINES["aries"].available(), reason="up-aries not installed")


def test_transport_through_the_encoding_with_pyperplan():
    solution = solve_htn(read_ipc("Transport"), "pyperplan")
    assert [str(s) for s in solution.plan.steps] == list(TRANSPORT_PLAN)
    assert solution.plan.valid and solution.stack_depth == 8 and solution.encoded is not None
    assert solution.plan.methods[0] == "m_deliver_ordering_0(city_loc_1, city_loc_0, package_0, truck_0)"


@needs_aries
def test_transport_natively_with_aries():
    solution = solve_htn(read_ipc("Transport"), "aries", timeout=60)
    assert len(solution.plan.steps) == 8 and solution.stack_depth is None and solution.encoded is None


@needs_aries
def test_what_aries_cannot_take_natively_is_refused_with_the_features_named():
    with pytest.raises(InputError, match="aries cannot solve this hierarchical problem natively: it lacks UNIVERSAL"):
        solve_htn(read_ipc("Snake"), "aries")


def test_a_non_recursive_hierarchy_is_tried_at_its_one_bound():
    solution = solve_htn(read_ipc("Towers"), "pyperplan")
    assert [s.action for s in solution.plan.steps] == ["move"]


def test_a_stack_too_shallow_says_a_deeper_one_may_hold_a_plan():
    with pytest.raises(NoPlanError, match=r"stack depth 2; a deeper stack may hold one \(--stack-depth N\)"):
        solve_htn(read_ipc("Transport"), "pyperplan", stack_depth=2)


def test_a_partial_order_is_refused_before_any_search():
    with pytest.raises(InputError, match="partially ordered"):
        solve_htn(walk(ordered=False), "pyperplan")


def test_out_of_time_is_no_plan(monkeypatch):
    def late(engine, found, problem, timeout=None):
        return PlanGenerationResult(PlanGenerationResultStatus.TIMEOUT, None, engine.name)

    monkeypatch.setattr(engines, "solve", late)
    with pytest.raises(NoPlanError, match="no plan within the time limit"):
        solve_htn(walk(), "pyperplan", timeout=1)


def test_a_cut_plan_from_the_encoding_is_rejected(monkeypatch):
    real = engines.solve

    def cut(engine, found, problem, timeout=None):
        result = real(engine, found, problem, timeout)
        plan = SequentialPlan(result.plan.actions[:-1], environment=problem.environment)
        return PlanGenerationResult(result.status, plan, result.engine_name)

    monkeypatch.setattr(engines, "solve", cut)
    with pytest.raises(InvalidPlanError, match="not a decomposition of the task network"):
        solve_htn(read_ipc("Transport"), "pyperplan")


@needs_aries
@pytest.mark.parametrize("keep", [0, 1, 7])
def test_an_empty_or_cut_plan_from_aries_is_rejected(monkeypatch, keep):
    real = engines.solve

    def cut(engine, found, problem, timeout=None):
        result = real(engine, found, problem, timeout)
        flat = SequentialPlan(result.plan.action_plan.actions[:keep], environment=problem.environment)
        return PlanGenerationResult(
            result.status, HierarchicalPlan(flat, result.plan.decomposition), result.engine_name
        )

    monkeypatch.setattr(engines, "solve", cut)
    with pytest.raises(InvalidPlanError, match="not a decomposition of the task network"):
        solve_htn(read_ipc("Transport"), "aries", timeout=60)
