import math

import numpy as np
import pytest

from sim import Control, OceanWorld
from sim.scenario import names


def _drive(world, steps=10):
    for k in range(steps):
        world.step(Control(0.3 * math.sin(k), 0.1, 1.5), 1.0)
    return world.sensors()


def test_same_seed_same_run_different_seed_different_noise():
    a, b, c = OceanWorld("tiny", seed=4), OceanWorld("tiny", seed=4), OceanWorld("tiny", seed=5)
    ra, rb, rc = _drive(a), _drive(b), _drive(c)
    assert np.array_equal(a.trajectory, b.trajectory)
    assert np.array_equal(ra.camera.rgb, rb.camera.rgb) and ra.imu == rb.imu and ra.dvl == rb.dvl
    assert not np.array_equal(ra.camera.rgb, rc.camera.rgb)
    a.reset()  # a reset is a rebuild: the same calls after it repeat the run
    b.reset()
    assert np.array_equal(_drive(a).camera.rgb, _drive(b).camera.rgb)
    assert np.array_equal(a.trajectory, b.trajectory)
    for w in (a, b, c):
        w.close()


def test_step_advances_clock_and_moves_along_heading(tiny):
    x0 = tiny.state.x
    tiny.step(Control(0.0, 0.0, 1.5), 4.0)
    assert tiny.time == pytest.approx(4.0)
    assert 3.0 < tiny.state.x - x0 < 6.0 and abs(tiny.state.y - 100.0) < 0.5
    tiny.step(Control(math.pi / 2, 0.0, 1.5), 6.0)  # turn north: rate-limited to 30 deg/s
    assert tiny.state.yaw == pytest.approx(math.pi / 2, abs=1e-6)
    assert tiny.trajectory.shape == (101, 7)


def test_collision_with_an_object_is_detected_and_stops_the_vehicle(tiny):
    tiny.set_pose(118.0, 100.0, -9.0, 0.0)  # head-on toward the glider's hull, 7 m ahead
    for _ in range(8):
        result = tiny.step(Control(0.0, 0.0, 1.5), 1.0)
    assert result.collided and result.collisions == tiny.collisions == 1
    assert tiny.state.x < 125.0 - 0.2  # it did not pass through
    assert tiny.sensors().dvl.velocity[0] < 0.05  # pressed against it, not moving forward
    assert tiny.ground_truth().collisions == 1


def test_collision_with_the_seabed_is_detected(tiny):
    z_floor = tiny.ground_truth().seabed_z
    for _ in range(20):
        tiny.step(Control(math.pi / 2 + 0.3, -0.6, 1.5), 1.0)  # dive steeply (away from objects)
    assert tiny.collisions >= 1
    s = tiny.state
    assert s.z > tiny.heights.height_at(s.x, s.y) and s.z < z_floor + 2.0


def test_sensors_have_the_documented_shapes_and_no_gps_underwater(tiny):
    r = tiny.sensors(with_depth=True)
    assert r.camera.rgb.shape == (64, 64, 3) and r.camera.rgb.dtype == np.uint8
    assert r.camera.depth.shape == (64, 64)
    assert r.gps is None
    assert r.depth.depth_m == pytest.approx(9.0, abs=0.1)
    assert r.depth.pressure_kpa == pytest.approx(101.325 + 1025 * 9.81 * r.depth.depth_m / 1000)
    assert r.imu.linear_accel[2] == pytest.approx(9.81, abs=0.1)  # specific force at rest
    assert r.dvl.altitude_m == pytest.approx(-9.0 - tiny.ground_truth().seabed_z, abs=0.2)
    photo = tiny.camera(32, 24, heading_offset=math.pi / 2)
    assert photo.rgb.shape == (24, 32, 3) and photo.heading == pytest.approx(math.pi / 2)
    assert photo.fov_deg == 80.0


def test_surface_gives_a_gps_fix_and_dive_returns(tiny):
    took = tiny.surface()
    assert took == pytest.approx(9.0 / 0.5, abs=0.3) and tiny.state.z == 0.0
    fix = tiny.sensors().gps
    assert fix is not None and math.hypot(fix.x - tiny.state.x, fix.y - tiny.state.y) < 10
    tiny.dive(5.0)
    assert tiny.state.z == pytest.approx(-5.0, abs=0.06) and tiny.sensors().gps is None


def test_ground_truth_lists_objects_and_region(tiny):
    gt = tiny.ground_truth()
    assert gt.region == "plain"
    assert sorted(o.kind for o in gt.objects) == ["coral_reef", "glider", "warship"]
    assert gt.pose[:3] == (100.0, 100.0, -9.0)


def test_predict_matches_step_in_a_static_world(tiny):
    c = Control(0.4, 0.2, 1.5)
    predicted, _ = tiny.predict(c, 3.0)
    tiny.step(c, 3.0)
    assert predicted == tiny.state


@pytest.mark.parametrize("name", [n for n in names() if n != "tiny"])
def test_every_shipped_scenario_builds_and_steps(name):
    world = OceanWorld(name)
    world.step(Control(world.state.yaw, 0.0, 1.5), 2.0)
    r = world.sensors()
    assert r.camera.rgb.shape == (64, 64, 3)
    assert world.state.z > world.heights.height_at(world.state.x, world.state.y)
    world.close()


def test_a_start_inside_the_seabed_is_refused_and_durations_must_be_positive(tiny):
    from dataclasses import replace

    from sim.scenario import Start, load

    buried = replace(load("tiny"), start=Start(100.0, 100.0, 30.0))
    with pytest.raises(ValueError, match=r"start .* is in the seabed"):
        OceanWorld(buried)
    with pytest.raises(ValueError, match="duration_s must be > 0"):
        tiny.step(Control(0.0), 0.0)


def test_a_glider_follows_its_scripted_loop():
    world = OceanWorld("mission1")
    before = {o.name: (o.x, o.y) for o in world.ground_truth().objects}
    world.step(Control(world.state.yaw, 0.0, 0.0), 20.0)
    after = {o.name: (o.x, o.y) for o in world.ground_truth().objects}
    moved = math.dist(before["glider"], after["glider"])
    assert moved == pytest.approx(0.3 * 20.0, rel=0.05)  # 0.3 m/s along its path
    assert before["warship"] == after["warship"] and before["reef"] == after["reef"]
    world.close()


def test_world_is_a_context_manager():
    with OceanWorld("tiny") as world:
        client = world.client
    from sim._bullet import p

    assert world.closed and not p.isConnected(client)


def test_importing_sim_prints_nothing():
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-c", "import sim"], capture_output=True, text=True, check=True)
    assert done.stdout == "" and done.stderr == ""


def test_a_vehicle_pitched_up_slides_over_what_it_hit(tiny):
    tiny.set_pose(118.0, 100.0, -9.0, 0.0)
    for _ in range(8):  # into the glider, level
        tiny.step(Control(0.0, 0.0, 1.5), 1.0)
    stuck = tiny.state
    assert tiny.collisions == 1 and stuck.x < 125.0
    tiny.step(Control(0.0, 0.6, 1.5), 4.0)  # nose up: it climbs along the glider's hull
    tiny.step(Control(0.0, 0.0, 1.5), 4.0)
    assert tiny.state.z > stuck.z + 0.5 and tiny.state.x > 127.0
