"""Preconditions before dispatch and effects after, against the perceived state."""

from __future__ import annotations

from oceanplan.replan.conditions import check_effects, check_preconditions
from oceanplan.replan.flags import Flag
from oceanplan.types import Literal, PlanStep

DETECTED = Literal("detected", ("warship",))


def test_preconditions_hold_or_name_what_does_not(auv_problem):
    approach = PlanStep("approach", ("warship",))
    assert check_preconditions(auv_problem, approach, frozenset({DETECTED})) is None
    missing = check_preconditions(auv_problem, approach, frozenset())
    assert missing.flag is Flag.TASK and "(detected warship) does not hold" in missing.detail
    done = check_preconditions(auv_problem, approach, frozenset({DETECTED, Literal("approached", ("warship",))}))
    assert "(not (approached warship))" in done.detail


def test_missing_effect_after_sense_is_flag_one(auv_problem):
    sense = PlanStep("sense", ("ecomapper", "warship"))
    after = frozenset({Literal("navigated", ("ecomapper",)), Literal("env_sensed")})
    trigger = check_effects(auv_problem, sense, after)
    assert trigger.flag is Flag.LLM and trigger.cause == "effect_missing" and "(detected warship)" in trigger.detail
    assert check_effects(auv_problem, sense, after | {DETECTED}) is None
