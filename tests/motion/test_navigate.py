"""navigate: toward the named area by the camera DQN or the scripted fallback; budget and errors."""

from __future__ import annotations

import dataclasses
import math

import pytest

from oceanplan.config import MotionConfig
from oceanplan.errors import InputError
from oceanplan.motion import EXECUTORS, Status, make_context
from sim import OceanWorld
from sim.sensors import LaserReading
from tests.motion.detectors import GroundTruthDetector


def navigate(ctx, area, limit=60):
    ex = EXECUTORS["navigate"](("auv", area))
    ex.start(ctx)
    status = Status.RUNNING
    for _ in range(limit):
        status = ex.step()
        if status is not Status.RUNNING:
            break
    return ex, status


@pytest.mark.parametrize("policy", ["scripted", ""])
def test_navigate_reaches_the_area_behind(tiny, tmp_path, policy):
    """Scripted and the shipped DQN ('' = the default policy)."""
    ctx = make_context(tiny, GroundTruthDetector(tiny), tmp_path, MotionConfig(policy=policy))
    x0 = tiny.ground_truth().pose[0]
    ex, status = navigate(ctx, "back")  # west; the start heading is east
    assert status is Status.SUCCESS
    assert x0 - tiny.ground_truth().pose[0] > 0.9 * ctx.config.navigate_distance_m  # really went west, by ground truth
    assert abs(math.remainder(ex.result.direction - math.pi, 2 * math.pi)) < 0.05
    assert ex.result.policy_steps <= ctx.config.navigate_max_steps
    assert tiny.ground_truth().collisions == 0


def test_left_is_relative_to_the_heading_at_start(context, tiny):
    _, status = navigate(context, "left")  # north
    assert status is Status.SUCCESS
    assert tiny.ground_truth().pose[1] - 100 > 30


def test_navigate_fails_when_the_budget_is_spent(tiny, tmp_path):
    ctx = make_context(tiny, GroundTruthDetector(tiny), tmp_path, MotionConfig(policy="scripted", navigate_max_steps=3))
    ex, status = navigate(ctx, "back")
    assert status is Status.FAILURE
    assert ex.result.policy_steps == 3 and ex.result.distance_m < ctx.config.navigate_distance_m


def test_navigate_heads_for_a_named_place_a_leg_at_a_time(context, tiny):
    x0, y0 = tiny.ground_truth().pose[:2]
    ctx = dataclasses.replace(context, places={"region_0_3": (x0 - 30.0, y0 + 200.0)})  # far, north-north-west
    ex, status = navigate(ctx, "region_0_3")
    assert status is Status.SUCCESS
    assert abs(math.remainder(ex.result.direction - math.atan2(200.0, -30.0), 2 * math.pi)) < 0.05
    x1, y1 = tiny.ground_truth().pose[:2]
    assert 0.9 * ctx.config.navigate_distance_m < y1 - y0 < 1.3 * ctx.config.navigate_distance_m  # one leg, not 200 m
    near = dataclasses.replace(context, places={"region_9_9": (x1 + 5.0, y1)})
    ex, status = navigate(near, "region_9_9")
    assert status is Status.SUCCESS and ex.result.distance_m < ctx.config.navigate_distance_m  # a short leg


def test_unknown_area_is_an_input_error(context):
    with pytest.raises(InputError, match="front"):
        EXECUTORS["navigate"](("auv", "up")).start(context)


def test_navigate_returns_to_the_cruise_depth_after_climbing(context, tiny):
    tiny.set_pose(100, 100, -5.0, 0.0)  # 4 m above the launch depth (9 m), as after an obstacle climb
    context.sense_motion()
    _, status = navigate(context, "front")
    assert status is Status.SUCCESS
    z = tiny.ground_truth().pose[2]
    assert z < -7.5 and z > -9.5  # dived back near 9 m, not below it
    assert tiny.ground_truth().collisions == 0


def test_navigate_climbs_back_to_the_cruise_depth_after_a_dive(context, tiny):
    tiny.set_pose(100, 100, -12.0, 0.0)  # 3 m below the launch depth, as after approach dived to a target
    context.sense_motion()
    _, status = navigate(context, "front")
    assert status is Status.SUCCESS
    assert -9.5 < tiny.ground_truth().pose[2] < -8.0
    assert tiny.ground_truth().collisions == 0


@pytest.mark.parametrize("altitude", [12.0, 0.0])
def test_navigate_holds_the_survey_altitude_over_deep_seabed(tmp_path, altitude):
    """Mission 2 launches at 9 m over a canyon floor some 28 m down: navigate dives to hold the survey
    altitude above it (and with none, keeps the launch depth)."""
    world = OceanWorld("mission2")
    try:
        config = MotionConfig(policy="scripted", survey_altitude_m=altitude)
        ctx = make_context(world, GroundTruthDetector(world), tmp_path, config)
        for _ in range(3):
            _, status = navigate(ctx, "front")
            assert status is Status.SUCCESS
        gt = world.ground_truth()
        seabed = float(world.heights.height_at(gt.pose[0], gt.pose[1]))
        want = seabed + altitude if altitude else -9.0
        assert abs(gt.pose[2] - want) < 2.0
        assert gt.collisions == 0
    finally:
        world.close()


def test_the_survey_altitude_dives_at_most_its_limit_and_climbs_at_a_wall(tmp_path, monkeypatch):
    """South of Mission 2's plain the canyon floor lies 55 m down: the held depth stops 8 m below the
    launch depth, and down there something on the laser is a wall to climb, whatever the DVL says."""
    world = OceanWorld("mission2")
    try:
        config = MotionConfig(policy="scripted", survey_altitude_m=12.0)
        ctx = make_context(world, GroundTruthDetector(world), tmp_path, config)
        world.set_pose(900.0, 570.0, -17.0, math.pi / 2)
        ctx.sense_motion()
        ex = EXECUTORS["navigate"](("auv", "front"))
        ex.start(ctx)
        assert world.heights.height_at(900.0, 570.0) < -50.0
        assert ex.target_z() == pytest.approx(-9.0 - config.survey_max_dive_m)
        assert ex._depth_hold() == 0.0  # at the held depth, nothing ahead
        monkeypatch.setattr(world, "laser", lambda: LaserReading(10.0, 20.0, True))
        assert ex._depth_hold() > 0.3  # climbing
        level = dataclasses.replace(ctx, config=MotionConfig(policy="scripted"))
        ex = EXECUTORS["navigate"](("auv", "front"))
        ex.start(level)
        assert ex.target_z() == -9.0 and ex._depth_hold() > 0  # no survey altitude: back up to the launch depth
    finally:
        world.close()


def test_without_a_cruise_depth_navigate_holds_its_depth(tiny, tmp_path):
    ctx = make_context(tiny, GroundTruthDetector(tiny), tmp_path, MotionConfig(policy="scripted"))
    ctx = dataclasses.replace(ctx, cruise_z=None)
    tiny.set_pose(100, 100, -5.0, 0.0)
    ctx.sense_motion()
    navigate(ctx, "front")
    assert tiny.ground_truth().pose[2] > -5.5  # it may climb over something, never dives


def test_line_of_sight_steers_back_onto_the_legs_line(context):
    ex = EXECUTORS["navigate"](("auv", "front"))  # tiny starts facing east
    ex.start(context)
    x, y, _ = context.estimator.position
    ex.origin = (x, y - 10.0)  # the line runs 10 m south of the vehicle
    assert ex.cross_track() == pytest.approx(10.0, abs=0.5)
    assert ex._line_of_sight() == -1  # one 30-degree turn to the right, towards the line
    ex.origin = (x, y)
    assert ex._line_of_sight() == 0
