import math

from sim import Control, OceanWorld
from sim.faults import LateralGust, MovingObstacle, ThrusterDegradation, Trigger


def _cruise(world, seconds, step=1.0):
    out = []
    for _ in range(int(seconds / step)):
        world.step(Control(0.0, 0.0, 1.5), step)
        out.append(world.sensors())
    return out


def test_thruster_degradation_shows_as_a_sharp_speed_drop_in_the_dvl():
    world = OceanWorld("mission3_speed_drop")
    readings = _cruise(world, 40)
    before = [r.dvl.speed for r in readings if 10 <= r.time_s < 20]
    after = [r.dvl.speed for r in readings if r.time_s >= 27]
    assert min(before) > 1.3
    assert max(after) < 0.35
    world.close()


def test_leftward_gust_shows_as_radical_lateral_acceleration_in_the_imu():
    world = OceanWorld("mission3_gust")
    readings = _cruise(world, 25, step=0.5)
    lateral = [(r.time_s, r.imu.linear_accel[1]) for r in readings]
    calm = [a for t, a in lateral if t < 15]
    gust = [a for t, a in lateral if 15 < t <= 16.5]
    assert max(abs(a) for a in calm) < 0.3
    assert max(gust) > 2.0  # body +y is left
    assert world.state.y - 1000.0 > 5.0  # and it drifted left (north, while heading east)
    world.close()


def test_gust_to_the_right_pushes_right():
    world = OceanWorld("tiny")
    world.inject_fault(LateralGust(side="right", trigger=Trigger()))
    world.step(Control(0.0, 0.0, 1.5), 0.5)
    assert world.sensors().imu.linear_accel[1] < -1.0
    world.close()


def test_moving_obstacle_enters_the_laser_beam():
    world = OceanWorld("mission3_obstacle")
    readings = _cruise(world, 16, step=0.5)
    early = [r.laser for r in readings if r.time_s < 10]
    late = [r.laser for r in readings if r.time_s >= 10]
    assert not any(r.hit for r in early)
    hits = [r.range_m for r in late if r.hit]
    assert hits and min(hits) < 8.0
    world.close()


def test_injected_faults_fire_by_time_or_place():
    world = OceanWorld("tiny")
    world.inject_fault(ThrusterDegradation(0.1, Trigger(x=110.0, y=100.0, radius_m=2.0)))
    _cruise(world, 5)
    assert not world.active_faults
    _cruise(world, 5)
    assert len(world.active_faults) == 1 and world.active_faults[0].onset_s > 5
    world.close()


def test_moving_obstacle_needs_an_existing_object():
    world = OceanWorld("mission3_speed_drop")
    try:
        world.inject_fault(MovingObstacle(name="glider"))
    except ValueError as e:
        assert "no object named 'glider'" in str(e)
    else:
        raise AssertionError("expected a ValueError")
    world.close()


def test_gust_profile_ramps_holds_and_ends():
    g = LateralGust(ramp_s=1.0, duration_s=4.0)
    assert g.profile(-0.1) == 0 and g.profile(0.5) == 0.5 and g.profile(3.0) == 1.0
    assert g.profile(4.5) == 0.5 and g.profile(6.0) == 0.0
    assert math.isclose(g.profile(1.0), 1.0)
