"""Each flag fires on its trigger and only then, on synthetic sensor traces."""

from __future__ import annotations

import pytest

from oceanplan.config import ReplanConfig
from oceanplan.replan.feedback import Feedback
from oceanplan.replan.flags import Flag
from oceanplan.replan.replanner import Replanner

CFG = ReplanConfig()


def trace(n=60, dt=0.5, speed=1.5, lateral=0.0, laser=20.0, hit=False, **changes):
    """n samples of cruise; `changes` maps a sample index to overrides from then on."""
    samples, state = [], {"speed": speed, "lateral": lateral, "laser": laser, "hit": hit}
    for i in range(n):
        state.update(changes.get(f"at{i}", {}))
        samples.append(Feedback(i * dt, state["speed"], 1.5, state["lateral"], state["laser"], state["hit"]))
    return samples


def flags(samples, **decide):
    replanner = Replanner(CFG)
    out = []
    for sample in samples:
        replanner.observe(sample)
        out.append(replanner.decide(**decide))
    return out


def test_normal_cruise_raises_nothing():
    assert {t.flag for t in flags(trace())} == {Flag.NONE}


def test_sustained_speed_drop_is_flag_two_only_after_the_sustain_time():
    result = flags(trace(at20={"speed": 0.2}))
    first = next(i for i, t in enumerate(result) if t.flag is Flag.TASK)
    assert first == 20 + int(CFG.speed_drop_sustain_s / 0.5)
    assert result[first].cause == "speed_drop"
    assert all(t.flag is Flag.NONE for t in result[:first])


def test_a_short_slowdown_is_not_a_speed_drop():
    samples = trace(at20={"speed": 0.2}, at23={"speed": 1.5})
    assert Flag.TASK not in {t.flag for t in flags(samples)}


@pytest.mark.parametrize(("push", "side"), [(2.5, "left"), (-2.5, "right")])
def test_radical_lateral_acceleration_is_flag_three_with_its_direction(push, side):
    result = flags(trace(at10={"lateral": push}, at12={"lateral": 0.0}))
    raised = [t for t in result if t.flag is Flag.MOTION]
    assert [result.index(t) for t in raised] == [10, 11]
    assert raised[0].cause == "lateral_acceleration" and raised[0].direction == side


def test_moderate_lateral_acceleration_from_manoeuvres_is_normal():
    assert {t.flag for t in flags(trace(lateral=0.6))} == {Flag.NONE}


def test_obstacle_in_the_laser_is_flag_three_but_not_while_approaching_the_target():
    samples = trace(at30={"laser": 4.0, "hit": True})
    assert flags(samples)[30].cause == "obstacle_ahead"
    assert {t.flag for t in flags(samples, approaching=True)} == {Flag.NONE}
    far = trace(at30={"laser": 12.0, "hit": True})
    assert {t.flag for t in flags(far)} == {Flag.NONE}


def test_progress_flags_and_priorities():
    replanner = Replanner(CFG)
    replanner.observe(Feedback(0.0, 1.5, 1.5, 0.0, 20.0, False))
    assert replanner.decide(mission_done=True).flag is Flag.DONE
    assert replanner.decide(heuristic_exhausted=True).flag is Flag.LLM
    replanner.observe(Feedback(0.5, 1.5, 1.5, 3.0, 3.0, True))
    assert replanner.decide(heuristic_exhausted=True).flag is Flag.MOTION
    for i in range(2, 12):
        replanner.observe(Feedback(i * 0.5, 0.1, 1.5, 3.0, 3.0, True))
    assert replanner.decide(mission_done=True).flag is Flag.TASK


def test_a_stop_that_starts_with_an_impact_is_a_collision_not_a_rescue():
    samples = trace(at20={"speed": 0.02}, at30={"speed": 1.5})  # stuck for 5 s, then free again
    samples[20] = Feedback(samples[20].time_s, 0.02, 1.5, 0.0, 20.0, False, longitudinal_accel=-3.0)
    result = flags(samples)
    assert result[20].flag is Flag.MOTION and result[20].cause == "impact"
    assert Flag.TASK not in {t.flag for t in result}
