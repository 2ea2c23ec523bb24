"""capture, report and rescue write what the mission output promises."""

from __future__ import annotations

import json
import math

import cv2

from oceanplan.motion import EXECUTORS, Status


def run(ex, ctx, limit=20):
    ex.start(ctx)
    for _ in range(limit):
        status = ex.step()
        if status is not Status.RUNNING:
            return status
    return Status.RUNNING


def test_capture_saves_photos_of_the_target_in_view(context, tmp_path):
    ex = EXECUTORS["capture"](("glider",))  # the glider is 25 m ahead at the start
    assert run(ex, context) is Status.SUCCESS
    assert len(ex.result.photos) == context.config.photos and ex.result.seen_in >= 1
    assert "glider" in context.estimator.targets  # never approached: the photo that shows it places it
    for path in ex.result.photos:
        assert path.parent == tmp_path / "photos"
        assert cv2.imread(str(path)).shape == (context.config.photo_size,) * 2 + (3,)


def test_capture_keeps_the_position_an_approach_measured(context):
    context.estimator.targets["glider"] = (125.0, 100.0, -9.0)
    assert run(EXECUTORS["capture"](("glider",)), context) is Status.SUCCESS
    assert context.estimator.targets["glider"] == (125.0, 100.0, -9.0)


def test_capture_fails_when_the_target_is_not_in_view(context, tiny):
    tiny.set_pose(100, 100, -9, math.pi)  # facing away from the glider
    ex = EXECUTORS["capture"](("glider",))
    assert run(ex, context) is Status.FAILURE
    assert ex.result.seen_in == 0


def test_report_surfaces_fixes_gps_and_writes_photos_and_position(context, tiny, tmp_path):
    assert run(EXECUTORS["capture"](("glider",)), context) is Status.SUCCESS
    context.estimator.mark_target("glider", 25.0, 0.0)
    depth = -tiny.state.z
    ex = EXECUTORS["report"](("glider",))
    assert run(ex, context) is Status.SUCCESS
    record = json.loads(ex.result.read_text())
    assert ex.result == tmp_path / "report_glider.json"
    assert record["photos"] == [f"photos/glider_{k}.png" for k in range(context.config.photos)]
    assert math.dist((record["target_position"]["x"], record["target_position"]["y"]), (125, 100)) < 1.0
    fix = record["vehicle_fix"]
    assert math.dist((fix["x"], fix["y"]), tiny.ground_truth().pose[:2]) < 6.0  # GPS noise 1.5 m per axis
    assert context.estimator.fixes and record["mission_time_s"] > 0
    assert abs(-tiny.state.z - depth) < 0.5  # back at work depth


def test_report_dives_back_no_deeper_than_the_cruise_depth(context, tiny):
    context.estimator.mark_target("glider", 5.0, 0.0)
    s = tiny.state
    tiny.set_pose(s.x, s.y, -13.0, s.yaw)  # an approach dived toward the target
    context.sense_motion()
    assert run(EXECUTORS["report"](("glider",)), context) is Status.SUCCESS
    assert abs(tiny.state.z - context.cruise_z) < 0.5 and context.cruise_z == -9.0


def test_rescue_surfaces_and_records_position_and_cause(context, tmp_path, tiny):
    ex = EXECUTORS["rescue"](("auv",), cause="speed_drop")
    assert run(ex, context) is Status.SUCCESS
    record = json.loads((tmp_path / "rescue.json").read_text())
    assert record["cause"] == "speed_drop" and record["signal"] == "rescue"
    assert math.dist((record["position"]["x"], record["position"]["y"]), tiny.ground_truth().pose[:2]) < 6.0
    assert tiny.sensors().gps is not None  # it stays at the surface
