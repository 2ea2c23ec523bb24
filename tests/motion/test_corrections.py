"""Flag-3 corrective controls turn the right way, and executors apply them on request."""

from __future__ import annotations

import math

import pytest

from oceanplan.config import MotionConfig
from oceanplan.errors import InputError
from oceanplan.motion import EXECUTORS, Status, avoid_obstacle, counter_lateral_acceleration, make_context
from oceanplan.motion.corrections import back_away
from sim import Control, OceanWorld
from sim.sensors import GRAVITY, DvlReading, ImuReading, LaserReading

YAW = 0.7


def imu(lateral: float, yaw: float = YAW, yaw_rate: float = 0.0) -> ImuReading:
    return ImuReading((0.0, lateral, GRAVITY), (0.0, 0.0, yaw_rate), (0.0, 0.0, yaw), 0.5)


STRAIGHT = DvlReading((1.5, 0.0, 0.0), 5.0)


def test_a_leftward_push_turns_right_and_a_rightward_push_turns_left():
    assert counter_lateral_acceleration(imu(3.0), STRAIGHT).heading < YAW
    assert counter_lateral_acceleration(imu(-3.0), STRAIGHT).heading > YAW
    assert counter_lateral_acceleration(imu(0.0), STRAIGHT).heading == pytest.approx(YAW)
    assert abs(counter_lateral_acceleration(imu(50.0), STRAIGHT).heading - YAW) <= math.radians(60) + 1e-9


def test_drift_left_of_the_course_turns_right_of_it_and_back_when_it_is_over():
    drifting_left = DvlReading((1.5, 0.8, 0.0), 5.0)  # over ground, left of the nose
    assert counter_lateral_acceleration(imu(0.0), drifting_left, course=YAW).heading < YAW
    crabbed = counter_lateral_acceleration(imu(0.0, yaw=YAW - 0.3), DvlReading((1.5, -0.3, 0.0), 5.0), course=YAW)
    assert crabbed.heading > YAW - 0.3  # the push is over and the track now errs right: turn back left


def test_the_vehicles_own_turn_is_not_a_push():
    turning = imu(1.5 * 0.5, yaw_rate=0.5)  # centripetal v * omega
    assert counter_lateral_acceleration(turning, STRAIGHT).heading == pytest.approx(YAW)


def test_avoid_obstacle_turns_climbs_and_slows_more_when_closer():
    far = avoid_obstacle(LaserReading(15.0, 20.0, True), imu(0.0))
    near = avoid_obstacle(LaserReading(2.0, 20.0, True), imu(0.0))
    assert near.heading < far.heading < YAW  # away to the right
    assert near.pitch > far.pitch > 0 and near.speed < far.speed
    assert avoid_obstacle(LaserReading(2.0, 20.0, True), imu(0.0), side="left").heading > YAW
    assert avoid_obstacle(LaserReading(20.0, 20.0, False), imu(0.0)) == Control(YAW, 0.0, 1.5)
    assert avoid_obstacle(LaserReading(20.0, 20.0, False), imu(0.0), course=0.1).heading == 0.1


def cross_track_after_gust(corrected: bool, tmp_path) -> float:
    """mission3_gust heading east: 3 m/s northward (leftward) for 4 s from t = 15 s; north offset at 25 s."""
    world = OceanWorld("mission3_gust")
    try:
        ctx = make_context(world, lambda rgb: (), tmp_path, MotionConfig(policy="scripted", correction_s=1.0))
        ex = EXECUTORS["navigate"](("auv", "front"))
        ex.start(ctx)
        ctx.drive(Control(0.0, 0.0, 1.5), 15.5)
        first = None
        while world.time < 25.0:
            if corrected:
                control = ex.correct("lateral_acceleration")
                first = first or control
            else:
                ctx.drive(Control(0.0, 0.0, 1.5), 1.0)
        assert first is None or first.heading < 0.0  # the first answer to a leftward push: turn right
        return world.ground_truth().pose[1] - 1000.0
    finally:
        world.close()


def test_correcting_a_gust_brings_the_track_back_toward_its_course(tmp_path):
    """The gust (3 m/s) is twice the vehicle's speed, so a 60-degree crab cannot cancel it: measured 12.0 m
    of northward drift uncorrected, 7.2 m corrected."""
    drift, corrected = cross_track_after_gust(False, tmp_path), cross_track_after_gust(True, tmp_path)
    assert drift > 8.0
    assert abs(corrected) < 0.75 * drift


def test_unknown_correction_is_an_input_error(context):
    ex = EXECUTORS["approach"](("glider",))
    ex.start(context)
    with pytest.raises(InputError, match="obstacle_ahead"):
        ex.correct("tsunami")
    assert ex.step() in (Status.RUNNING, Status.SUCCESS)


def test_back_away_after_an_impact_turns_a_right_angle_and_climbs_slowly():
    control = back_away(imu(0.0))
    assert control.heading == pytest.approx(YAW + math.pi / 2)
    assert control.pitch > 0 and control.speed < 1.5
    assert back_away(imu(0.0), side="right").heading == pytest.approx(YAW - math.pi / 2)
