"""The executors compose as a plan runs them: sense -> approach -> capture -> report, one context."""

from __future__ import annotations

import json
import math

from oceanplan.motion import EXECUTORS, Status


def test_phase5_style_plan_on_the_glider(context, tiny, tmp_path):
    context.world.set_pose(100, 100, -9, math.pi / 2)  # facing north; the glider is to the right
    context.estimator.x, context.estimator.y = 100.0, 100.0
    plan = [("sense", ("auv", "glider")), ("approach", ("glider",)), ("capture", ("glider",)), ("report", ("glider",))]
    for name, args in plan:
        ex = EXECUTORS[name](args)
        ex.start(context)
        for _ in range(200):
            if ex.step() is not Status.RUNNING:
                break
        assert ex.status is Status.SUCCESS, name
    report = json.loads((tmp_path / "report_glider.json").read_text())
    assert len(report["photos"]) == context.config.photos
    est = report["target_position"]
    assert math.dist((est["x"], est["y"]), (125, 100)) < 3.0
    assert tiny.ground_truth().collisions == 0
