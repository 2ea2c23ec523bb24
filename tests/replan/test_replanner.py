"""Each flag fires on its trigger and only then: synthetic sensor traces, plan endings, owners."""

from __future__ import annotations

import pytest

from oceanplan.config import ReplanConfig
from oceanplan.errors import NoPlanError
from oceanplan.replan.feedback import Feedback
from oceanplan.replan.flag1_llm import MAX_TASK_REPLANS
from oceanplan.replan.flags import Flag, Trigger
from oceanplan.replan.replanner import Replanner
from oceanplan.types import Literal

CFG = ReplanConfig()


def trace(n=60, dt=0.5, speed=1.5, lateral=0.0, laser=20.0, hit=False, **changes):
    """n samples of cruise; `changes` maps a sample index to overrides from then on."""
    samples, state = [], {"speed": speed, "lateral": lateral, "laser": laser, "hit": hit}
    for i in range(n):
        state.update(changes.get(f"at{i}", {}))
        samples.append(Feedback(i * dt, state["speed"], 1.5, state["lateral"], state["laser"], state["hit"]))
    return samples


def flags(samples, action="navigate"):
    """What the replanner raises after each sample while `action` runs (None: all is normal)."""
    replanner = Replanner(CFG, clock=lambda: 0.0)
    out = []
    for sample in samples:
        replanner.observe(sample)
        out.append(replanner.during(action))
    return out


def raised(samples, action="navigate"):
    return {t.flag for t in flags(samples, action) if t is not None}


def test_normal_cruise_raises_nothing():
    assert raised(trace()) == set()


def test_sustained_speed_drop_is_flag_two_only_after_the_sustain_time():
    result = flags(trace(at20={"speed": 0.2}))
    first = next(i for i, t in enumerate(result) if t is not None)
    assert first == 20 + int(CFG.speed_drop_sustain_s / 0.5)
    assert (result[first].flag, result[first].cause) == (Flag.TASK, "speed_drop")


def test_a_short_slowdown_is_not_a_speed_drop():
    samples = trace(at20={"speed": 0.2}, at23={"speed": 1.5})
    assert raised(samples) == set()


@pytest.mark.parametrize(("push", "side"), [(2.5, "left"), (-2.5, "right")])
def test_radical_lateral_acceleration_is_flag_three_with_its_direction(push, side):
    result = flags(trace(at10={"lateral": push}, at12={"lateral": 0.0}))
    assert [i for i, t in enumerate(result) if t is not None] == [10, 11]
    assert (result[10].flag, result[10].cause, result[10].direction) == (Flag.MOTION, "lateral_acceleration", side)


def test_moderate_lateral_acceleration_from_manoeuvres_is_normal():
    assert raised(trace(lateral=0.6)) == set()


def test_obstacle_in_the_laser_is_flag_three_but_not_while_approaching_the_target():
    samples = trace(at30={"laser": 4.0, "hit": True})
    assert flags(samples)[30].cause == "obstacle_ahead"
    assert raised(samples, "approach") == set()
    far = trace(at30={"laser": 12.0, "hit": True})
    assert raised(far) == set()


def test_a_speed_drop_outranks_a_push_and_is_not_raised_again_during_rescue():
    samples = [Feedback(i * 0.5, 0.1, 1.5, 3.0, 20.0, False) for i in range(12)]  # slow and pushed throughout
    assert flags(samples)[-1].flag is Flag.TASK
    assert flags(samples, "rescue")[-1] is None


def test_the_plan_ending_is_flag_zero_once_the_target_is_reported_else_flag_one():
    replanner = Replanner(CFG, clock=lambda: 42.0)
    goal = (Literal("detected", ("warship",)),)
    done = replanner.plan_ended(goal, {Literal("reported", ("warship",))}, "warship")
    assert (done.flag, done.cause, done.time_s) == (Flag.DONE, "mission_done", 42.0)
    assert done.detail == "(reported warship) holds"
    reached = replanner.plan_ended(goal, set(goal), "warship")
    assert (reached.flag, reached.cause) == (Flag.LLM, "heuristic_exhausted")
    assert reached.detail == "the heuristic's goal holds but the target is not reported yet"
    assert replanner.plan_ended(goal, set(), "warship").detail.startswith("the plan ended and")


def test_flag_zero_waits_for_the_last_goal_of_a_compound_command():
    replanner = Replanner(CFG, clock=lambda: 42.0)
    goal, state = (Literal("reported", ("warship",)),), {Literal("reported", ("warship",))}
    turn = replanner.plan_ended(goal, state, "warship", others=("glider",))
    assert (turn.flag, turn.cause) == (Flag.LLM, "goal_reported")  # the LLM planner turns to the glider
    assert turn.detail == "(reported warship) holds; still open: glider"
    assert replanner.plan_ended(goal, state, "warship", others=()).flag is Flag.DONE
    unreported = replanner.plan_ended(goal, set(), "warship", others=("glider",))
    assert unreported.cause == "heuristic_exhausted"


def test_no_plan_and_too_many_re_solves_go_to_the_llm_planner():
    replanner = Replanner(CFG, clock=lambda: 0.0)
    none = replanner.no_plan(NoPlanError("no plan reaches (reported warship)", proven=True))
    assert (none.flag, none.cause, none.detail) == (Flag.LLM, "no_plan", "no plan reaches (reported warship)")
    violated = Trigger(Flag.TASK, "precondition_violated", "approach(warship): (detected warship) does not hold")
    assert all(replanner.replans_exhausted(violated, n) is None for n in range(1, MAX_TASK_REPLANS + 1))
    escalated = replanner.replans_exhausted(violated, MAX_TASK_REPLANS + 1)
    assert (escalated.flag, escalated.cause, escalated.detail) == (Flag.LLM, "replans_exhausted", violated.detail)


def test_each_flag_names_the_planner_that_handles_it():
    """The event log's `handled_by`: the loop dispatches on these owners."""
    owners = {f: f.owner for f in (Flag.DONE, Flag.LLM, Flag.TASK, Flag.MOTION)}
    assert owners == {
        Flag.DONE: "mission",
        Flag.LLM: "llm planner",
        Flag.TASK: "task planner",
        Flag.MOTION: "motion planner",
    }


def test_a_stop_that_starts_with_an_impact_is_a_collision_not_a_rescue():
    samples = trace(at20={"speed": 0.02}, at30={"speed": 1.5})  # stuck for 5 s, then free again
    samples[20] = Feedback(samples[20].time_s, 0.02, 1.5, 0.0, 20.0, False, longitudinal_accel=-3.0)
    result = flags(samples)
    assert result[20].flag is Flag.MOTION and result[20].cause == "impact"
    assert Flag.TASK not in raised(samples)
