"""sense and approach in the tiny world, with the ground-truth detector."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from oceanplan.config import MotionConfig
from oceanplan.motion import EXECUTORS, DeadReckoner, ExecutionContext, Status
from oceanplan.types import LandscapeDescriptor, Observation, SceneDescription
from sim import OceanWorld
from tests.motion.detectors import GroundTruthDetector

EMPTY = Path(__file__).parent / "data" / "empty.toml"


def run(executor, ctx, limit=400):
    executor.start(ctx)
    status = Status.RUNNING
    for _ in range(limit):
        status = executor.step()
        if status is not Status.RUNNING:
            break
    return status


def test_sense_sweeps_around_and_finds_the_glider(context):
    ex = EXECUTORS["sense"](("auv", "glider"))
    assert run(ex, context) is Status.SUCCESS
    views = ex.result.views
    assert len(views) == context.config.sense_views
    headings = sorted(round(math.degrees(v.heading)) % 360 for v in views)
    assert headings == list(range(0, 360, 360 // len(views)))
    glider = ex.result.seen("glider")
    assert glider and glider[0].heading_deg == pytest.approx(0.0, abs=0.1)  # due east, the start heading
    assert all(v.rgb.shape == (context.config.detect_size,) * 2 + (3,) for v in views)


def test_each_sense_view_has_a_seabed_frame_looking_down_at_its_heading(context, monkeypatch):
    world, calls = context.world, []
    camera = world.camera

    def recording(*args, **kwargs):
        calls.append((kwargs.get("heading_offset", 0.0), kwargs.get("pitch_offset", 0.0)))
        return camera(*args, **kwargs)

    monkeypatch.setattr(world, "camera", recording)
    ex = EXECUTORS["sense"](("auv",))
    assert run(ex, context) is Status.SUCCESS
    down = math.radians(context.config.seabed_pitch_deg)
    assert down < 0.0
    views = ex.result.views
    seabed_calls = [c for c in calls if c[1] == down]
    assert len(seabed_calls) == len(views) and all(c[1] == 0.0 for c in calls if c not in seabed_calls)
    for view, (offset, _) in zip(views, seabed_calls):
        assert math.isclose(math.remainder(ex.heading0 + offset - view.heading, 2 * math.pi), 0.0, abs_tol=1e-9)
        assert view.seabed.shape == view.rgb.shape and not np.array_equal(view.seabed, view.rgb)


def test_a_describer_is_asked_once_per_view_and_its_answer_decides_the_sweep(context):
    calls = []

    def describer(rgb, heading_deg, seabed, seabed_pitch_deg):
        calls.append((rgb.shape, heading_deg, seabed.shape, seabed_pitch_deg))
        seen = (Observation("warship", "bottom-far", 0.9, heading_deg),) if len(calls) == 3 else ()
        return SceneDescription(seen, (LandscapeDescriptor("narrow canyon", "front"),), heading_deg)

    detector = context.detector
    ex = EXECUTORS["sense"](("auv", "warship"))  # the world's warship is out of sight: only the describer says so
    assert run(ex, dataclasses.replace(context, describer=describer)) is Status.SUCCESS
    n = context.config.sense_views
    assert len(calls) == n and detector.calls == 0  # one perception call per view, none through the detector
    assert all(c[3] == context.config.seabed_pitch_deg and c[0] == c[2] for c in calls)
    views = ex.result.views
    assert [v.scene.heading_deg for v in views] == [c[1] for c in calls]
    assert math.isclose(math.remainder(math.radians(calls[2][1]) - views[2].heading, 2 * math.pi), 0.0, abs_tol=1e-9)
    assert ex.result.seen("warship") == views[2].scene.objects


def test_sense_fails_when_the_target_is_nowhere(context):
    ex = EXECUTORS["sense"](("auv", "warship"))  # 40 m away, beyond the 25 m visibility
    assert run(ex, context) is Status.FAILURE
    assert ex.result.seen("glider")  # the sweep is still there for the LLM planner


def approach_context(world, tmp_path, size=64):
    s = world.state
    return ExecutionContext(
        world,
        GroundTruthDetector(world),
        DeadReckoner(s.x, s.y, s.z, world.time),
        tmp_path,
        None,
        MotionConfig(policy="scripted", detect_size=size),
    )


def test_approach_stops_close_without_collisions_in_10_seeded_runs(tiny, tmp_path):
    for seed in range(10):
        rng = np.random.default_rng(seed)
        tiny.reset(seed=seed)
        dist, bearing = rng.uniform(10, 20), rng.uniform(-0.8, 0.8)
        tiny.set_pose(
            125 - dist * math.cos(bearing),
            100 - dist * math.sin(bearing),
            -9 + rng.uniform(-2, 2),
            bearing + rng.uniform(-0.6, 0.6),
        )
        ctx = approach_context(tiny, tmp_path)
        ex = EXECUTORS["approach"](("glider",))
        assert run(ex, ctx) is Status.SUCCESS, f"seed {seed}"
        truth = tiny.ground_truth()
        glider = next(o for o in truth.objects if o.name == "glider")
        assert truth.collisions == 0, f"seed {seed}"
        assert math.dist(truth.pose[:3], (glider.x, glider.y, glider.z)) < 6.0, f"seed {seed}"
        # laser range (or 4 m when the laser misses it) along the heading: within the glider's size
        assert math.dist(ex.result.position, (glider.x, glider.y, glider.z)) < 3.0, f"seed {seed}"
        assert ctx.estimator.targets["glider"] == ex.result.position


def test_approach_turns_to_a_target_behind(tiny, tmp_path):
    tiny.set_pose(112, 100, -9, math.pi)  # the glider 13 m behind
    ex = EXECUTORS["approach"](("glider",))
    assert run(ex, approach_context(tiny, tmp_path)) is Status.SUCCESS
    assert tiny.ground_truth().collisions == 0


def test_sense_sees_a_wreck_below_and_approach_dives_to_it(tmp_path):
    world = OceanWorld("mission1")  # the wreck on the canyon floor, 15 m below the cruise depth
    try:
        wreck = next(o for o in world.ground_truth().objects if o.name == "warship")
        world.set_pose(wreck.x - 3.0, wreck.y - 14.0, -9.0, 0.0)
        ctx = approach_context(world, tmp_path, size=96)
        sense = EXECUTORS["sense"](("auv", "warship"))
        assert run(sense, ctx) is Status.SUCCESS
        assert "bottom-far" in {o.position for o in sense.result.seen("warship")}  # views where it lies below
        approach = EXECUTORS["approach"](("warship",))
        assert run(approach, ctx) is Status.SUCCESS
        truth = world.ground_truth()
        assert truth.collisions == 0 and truth.pose[2] < -10.0 and truth.pose[4] < 0.0  # dived, still pitched down
        assert math.dist(approach.result.position[:2], (wreck.x, wreck.y)) < 18.0  # on the 36 m hull
        capture = EXECUTORS["capture"](("warship",))
        assert run(capture, ctx) is Status.SUCCESS and capture.result.seen_in > 0
    finally:
        world.close()


def test_approach_fails_when_the_target_is_never_seen(tmp_path):
    world = OceanWorld(EMPTY)
    try:
        ex = EXECUTORS["approach"](("warship",))
        ctx = approach_context(world, tmp_path)
        assert run(ex, ctx) is Status.FAILURE
        assert ex.steps == ctx.config.approach_search_steps
        assert "warship" not in ctx.estimator.targets
    finally:
        world.close()


def test_approach_gives_up_only_after_looks_in_a_row_without_the_target(tmp_path):
    world = OceanWorld(EMPTY)
    try:
        answers = iter([False, False, True] * 3 + [False] * 3)  # the target flickers, then is gone

        def detector(rgb, heading_offset=0.0, pitch_offset=0.0):
            shown = heading_offset == 0.0 and pitch_offset == 0.0 and next(answers)
            return (Observation("warship", "left-far", 0.9),) if shown else ()

        s = world.state
        ctx = ExecutionContext(
            world, detector, DeadReckoner(s.x, s.y, s.z, world.time), tmp_path, config=MotionConfig(policy="scripted")
        )
        ex = EXECUTORS["approach"](("warship",))
        assert run(ex, ctx) is Status.FAILURE
        assert ex.steps == 3 * 3 + ctx.config.approach_search_steps  # each sighting restarted the count
    finally:
        world.close()


def test_step_before_start_is_an_error():
    with pytest.raises(RuntimeError, match="before start"):
        EXECUTORS["approach"](("glider",)).step()


def test_stop_pre_empts_a_running_action(context):
    ex = EXECUTORS["approach"](("glider",))
    ex.start(context)
    assert ex.step() is Status.RUNNING
    ex.stop()
    assert ex.status is Status.FAILURE and ex.step() is Status.FAILURE
