"""One grounding of a step: its preconditions checked before dispatch, its effects checked and applied after."""

from __future__ import annotations

from oceanplan.config import ReplanConfig
from oceanplan.replan.conditions import apply_effects, ground
from oceanplan.replan.flags import Flag
from oceanplan.replan.replanner import Replanner
from oceanplan.types import Literal, PlanStep

DETECTED = Literal("detected", ("warship",))
REPLANNER = Replanner(ReplanConfig(), clock=lambda: 0.0)


def test_grounding_binds_the_steps_arguments_in_the_domains_order(auv_problem):
    g = ground(auv_problem, PlanStep("navigate", ("ecomapper", "front")))
    assert [str(lit) for lit in g.preconditions] == ["(not (replanned))", "(not (explored front))"]
    assert [str(lit) for lit in g.effects] == ["(navigated ecomapper)", "(explored front)", "(not (env_sensed))"]


def test_preconditions_hold_or_name_what_does_not(auv_problem):
    approach = PlanStep("approach", ("warship",))
    assert REPLANNER.before(auv_problem, approach, {DETECTED}) is None
    missing = REPLANNER.before(auv_problem, approach, set())
    assert missing.flag is Flag.TASK and missing.cause == "precondition_violated"
    assert missing.detail == "approach(warship): (detected warship) does not hold"
    done = REPLANNER.before(auv_problem, approach, {DETECTED, Literal("approached", ("warship",))})
    assert "(not (approached warship))" in done.detail


def test_missing_effect_after_sense_is_flag_one(auv_problem):
    sense = PlanStep("sense", ("ecomapper", "warship"))
    after = {Literal("navigated", ("ecomapper",)), Literal("env_sensed")}
    trigger = REPLANNER.after(auv_problem, sense, after, failed=False)
    assert (trigger.flag, trigger.cause) == (Flag.LLM, "effect_missing")
    assert trigger.detail == "sense(ecomapper, warship): expected (detected warship) after it"
    assert REPLANNER.after(auv_problem, sense, after | {DETECTED}, failed=False) is None


def test_a_failed_action_is_flag_one_after_its_missing_effects(auv_problem):
    capture = PlanStep("capture", ("warship",))
    assert REPLANNER.after(auv_problem, capture, set(), failed=True).cause == "effect_missing"
    captured = {Literal("captured", ("warship",))}
    assert REPLANNER.after(auv_problem, capture, captured, failed=True).cause == "action_failed"
    assert REPLANNER.after(None, capture, set(), failed=True).cause == "action_failed"  # an unchecked sequence


def test_an_unchecked_sequence_is_not_held_to_its_conditions(auv_problem):
    approach = PlanStep("approach", ("warship",))
    assert REPLANNER.before(None, approach, set()) is None
    assert REPLANNER.after(None, approach, set(), failed=False) is None


def test_applied_effects_are_what_the_check_expects(auv_problem):
    navigate = PlanStep("navigate", ("ecomapper", "front"))
    state = apply_effects(auv_problem, navigate, {Literal("env_sensed"), DETECTED})
    assert state == {Literal("navigated", ("ecomapper",)), Literal("explored", ("front",)), DETECTED}
    assert REPLANNER.after(auv_problem, navigate, state, failed=False) is None
