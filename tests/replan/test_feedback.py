"""The replanner on real simulator sensors: each Mission 3 fault raises its flag, turns raise none."""

from __future__ import annotations

import math

import pytest

from oceanplan.config import ReplanConfig
from oceanplan.replan.feedback import feedback_from
from oceanplan.replan.flags import Flag
from oceanplan.replan.replanner import Replanner
from sim import Control, OceanWorld


def run(scenario: str, seconds: float = 30.0):
    world = OceanWorld(scenario)
    replanner, raised = Replanner(ReplanConfig(), clock=lambda: world.time), []
    try:
        for i in range(int(seconds / 0.5)):
            heading = math.pi / 2 + (0.8 if i >= 40 else 0.0)  # a turn at the start and one at 20 s
            control = Control(heading=heading, pitch=0.0, speed=1.5)
            world.step(control, 0.5)
            replanner.observe(feedback_from(world.sensors(), control.speed))
            trigger = replanner.during("navigate")
            if trigger is not None:
                raised.append(trigger)
    finally:
        world.close()
    return raised


def test_turns_and_cruise_raise_nothing():
    assert run("tiny", 25.0) == []


@pytest.mark.parametrize(
    ("scenario", "flag", "cause", "after_s"),
    [
        ("mission3_speed_drop", Flag.TASK, "speed_drop", 20.0),
        ("mission3_gust", Flag.MOTION, "lateral_acceleration", 15.0),
        ("mission3_obstacle", Flag.MOTION, "obstacle_ahead", 10.0),
    ],
)
def test_each_fault_raises_its_flag_after_it_fires(scenario, flag, cause, after_s):
    raised = run(scenario)
    assert raised, f"{scenario} raised no flag"
    first = raised[0]
    assert (first.flag, first.cause) == (flag, cause)
    assert first.time_s > after_s


def test_leftward_gust_is_reported_as_a_leftward_push():
    assert run("mission3_gust")[0].direction == "left"


def test_running_into_an_object_is_an_impact_not_a_speed_drop():
    world = OceanWorld("tiny")  # the glider sits on the path 25 m east of the start
    replanner, raised = Replanner(ReplanConfig(), clock=lambda: world.time), []
    try:
        for _ in range(60):
            world.step(Control(heading=0.0, pitch=0.0, speed=1.5), 0.5)
            replanner.observe(feedback_from(world.sensors(), 1.5))
            trigger = replanner.during("navigate")
            if trigger is not None:
                raised.append(trigger)
        assert world.collisions >= 1
    finally:
        world.close()
    assert raised and raised[0].cause == "impact"
    assert Flag.TASK not in {t.flag for t in raised}
