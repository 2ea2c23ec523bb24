"""The multibeam: a fan across the heading, ranges to the seabed and to what stands on it, seeded noise."""

import math

import numpy as np

from sim import OceanWorld


def test_fan_meets_the_seabed_across_the_heading(tiny):
    s = tiny.state
    ping = tiny.multibeam()
    assert len(ping.angles) == tiny.multibeam_spec.beams and np.isfinite(ping.ranges).all()
    assert math.degrees(ping.angles.max()) == tiny.multibeam_spec.half_angle_deg
    below = ping.ranges * np.cos(ping.angles)  # each return's depth below the transducer
    altitude = s.z - ping.below_m - tiny.heights.height_at(s.x, s.y)
    assert abs(below[len(below) // 2] - altitude) < 0.3  # the nadir beam: the altitude
    # each return lies on the seabed where the beam points (port = left of the heading)
    for a, r in zip(ping.angles[::8], ping.ranges[::8]):
        across = r * math.sin(a)
        px, py = s.x - across * math.sin(s.yaw), s.y + across * math.cos(s.yaw)
        assert abs((s.z - ping.below_m - r * math.cos(a)) - tiny.heights.height_at(px, py)) < 0.3


def test_an_object_under_the_fan_shortens_its_beams():
    world = OceanWorld("tiny", seed=1)
    ship = next(o for o in world.ground_truth().objects if o.kind == "warship")
    world.set_pose(ship.x, ship.y + 30.0, -3.0, 0.0)
    clear = world.multibeam()
    world.set_pose(ship.x, ship.y, -3.0, 0.0)
    over = world.multibeam()
    assert np.nanmin(over.ranges * np.cos(over.angles)) < np.nanmin(clear.ranges * np.cos(clear.angles)) - 3.0
    world.close()


def test_ping_noise_is_seeded_and_its_own_stream():
    a, b, fresh = OceanWorld("tiny", seed=2), OceanWorld("tiny", seed=2), OceanWorld("tiny", seed=2)
    assert np.array_equal(a.multibeam().ranges, b.multibeam().ranges)
    assert a.sensors().imu == fresh.sensors().imu  # pinging drew nothing from the other sensors' noise
    for w in (a, b, fresh):
        w.close()
