"""Dead reckoning: the frame rotation, drift against ground truth on a long cruise, the GPS reset."""

from __future__ import annotations

import math

import numpy as np

from oceanplan.config import MotionConfig
from oceanplan.motion import DeadReckoner, make_context
from oceanplan.motion.dead_reckoning import body_to_world
from sim import Control, OceanWorld
from sim.sensors import GpsFix, to_body


def test_body_to_world_inverts_to_body():
    rng = np.random.default_rng(0)
    for _ in range(50):
        v = tuple(rng.normal(size=3))
        roll, pitch, yaw = rng.uniform(-0.5, 0.5), rng.uniform(-0.7, 0.7), rng.uniform(-math.pi, math.pi)
        assert np.allclose(body_to_world(to_body(v, roll, pitch, yaw), roll, pitch, yaw), v, atol=1e-12)


def test_drift_on_a_430_m_winding_cruise_with_current_stays_under_half_a_percent():
    world = OceanWorld("mission1")  # mild current: the DVL measures over ground, so it must not drift with it
    try:
        ctx = make_context(world, lambda rgb: (), "unused", MotionConfig(policy="scripted"))
        travelled, last = 0.0, world.ground_truth().pose[:2]
        for k in range(60):
            ctx.drive(Control(world.state.yaw + (0.5 if k % 10 < 5 else -0.4), 0.0, 1.5), 5.0)
            here = world.ground_truth().pose
            travelled += math.dist(here[:2], last)
            last = here[:2]
        truth = world.ground_truth().pose
        drift = math.dist(truth[:2], ctx.estimator.position[:2])
        assert travelled > 400
        assert drift < 0.005 * travelled
        assert drift > 0  # noisy sensors: a zero would mean the estimate reads ground truth
        assert abs(truth[2] - ctx.estimator.z) < 0.1  # depth from pressure does not drift
    finally:
        world.close()


def test_gps_fix_resets_the_estimate_and_records_the_drift():
    dr = DeadReckoner(10.0, 20.0, -5.0)
    fix = dr.fix(12.0, GpsFix(13.0, 24.0))
    assert (dr.x, dr.y) == (13.0, 24.0)
    assert fix.drift_m == 5.0 and dr.fixes == [fix]


def test_mark_target_projects_along_heading_and_pitch():
    dr = DeadReckoner(0.0, 0.0, -10.0)
    x, y, z = dr.mark_target("glider", 2.0, math.pi / 2, math.pi / 6)
    assert math.isclose(x, 0.0, abs_tol=1e-12) and math.isclose(y, math.sqrt(3)) and math.isclose(z, -9.0)
    assert dr.targets["glider"] == (x, y, z)
