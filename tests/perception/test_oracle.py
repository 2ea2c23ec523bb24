"""The oracle backend: ground truth from the simulator, labelled as such."""

from __future__ import annotations

import math

import pytest

from oceanplan.config import VLMConfig
from oceanplan.errors import InputError
from oceanplan.perception.backends import BACKENDS, make_perception
from oceanplan.perception.classes import close_m, object_classes
from oceanplan.perception.geometry import category
from oceanplan.perception.make_references import aim, target_point
from oceanplan.perception.oracle import seabed_kinds


def test_oracle_reports_what_the_segmentation_shows(tiny):
    oracle = make_perception(VLMConfig(backend="oracle"), world=tiny)
    aim(tiny, target_point(tiny, "glider"), 6.0, 200, 20, 0, 1.0)
    truth = tiny.objects_in_view(64, 64)
    heading = math.degrees(tiny.ground_truth().pose[5])  # a frame straight ahead: the view's heading is the yaw
    scene = oracle.describe(tiny.camera(64, 64).rgb, heading_deg=heading)
    assert [(o.label, o.position) for o in scene.objects] == [
        (v.kind, category(close_m(object_classes(), v.kind), v.bbox, (64, 64), v.distance_m)) for v in truth
    ]
    assert scene.objects[0].position == "right-far"
    assert all(o.confidence == 1.0 and o.heading_deg == heading for o in scene.objects)
    assert oracle.source == "simulator ground truth"
    assert all(d.text.endswith("(ground truth)") and d.kind == "bright plain" for d in scene.landscapes)


def test_oracle_ignores_the_pixels(tiny):
    import numpy as np

    oracle = make_perception(VLMConfig(backend="oracle"), world=tiny)
    aim(tiny, target_point(tiny, "reef"), 10.0, 200, 0, 0, 1.0)
    assert [o.label for o in oracle.detect(np.zeros((64, 64, 3), np.uint8))] == ["coral_reef"]


def test_oracle_needs_the_world_and_unknown_backends_are_named():
    with pytest.raises(InputError, match="needs the world"):
        make_perception(VLMConfig(backend="oracle"))
    with pytest.raises(InputError, match="embedded, oracle, openai"):
        make_perception(VLMConfig(backend="sonar"))
    assert list(BACKENDS) == ["embedded", "oracle", "openai"]


def _canyon_north():
    """A canyon to the north, plain elsewhere, a glider to the north; the vehicle faces east."""
    from sim import OceanWorld
    from sim.objects import ObjectSpec
    from sim.scenario import Scenario, Start
    from sim.terrain import RegionDisc

    return OceanWorld(
        Scenario(
            name="canyon-north",
            seed=4,
            size_m=300.0,
            start=Start(150.0, 150.0, 8.0),
            regions=(RegionDisc("plain", 150.0, 150.0, 400.0), RegionDisc("canyon", 150.0, 210.0, 30.0)),
            objects=(ObjectSpec("glider", "glider", 150.0, 162.0, z=-8.0),),
        )
    )


def test_seabed_kinds_follow_each_thirds_centre_ray_to_the_seabed():
    world = _canyon_north()
    try:
        reach = 2.0 * world.scenario.visibility_m
        assert seabed_kinds(world, 0.0, math.radians(-30.0), reach) == ("plain",) * 3  # facing east
        assert seabed_kinds(world, math.pi / 2, math.radians(-30.0), reach) == ("canyon",) * 3  # ~20 m north
        assert seabed_kinds(world, 0.0, math.radians(20.0), reach) == (None,) * 3  # looking up: no seabed
    finally:
        world.close()


def test_oracle_describes_each_view_of_a_sweep_at_its_own_heading():
    import numpy as np

    world = _canyon_north()
    try:
        oracle = make_perception(VLMConfig(backend="oracle"), world=world)
        frame = np.zeros((64, 64, 3), np.uint8)
        east, north = oracle.describe(frame, heading_deg=0.0), oracle.describe(frame, heading_deg=90.0)
        assert [d.kind for d in east.landscapes] == ["bright plain"] * 3
        assert north.landscapes[1].kind == "narrow canyon"
        assert [o.label for o in north.objects] == ["glider"] and not east.objects
        assert world.ground_truth().pose[5] == 0.0  # the vehicle itself never turned
    finally:
        world.close()


def test_oracle_reports_what_only_the_seabed_frame_shows_as_bottom_far():
    import numpy as np

    from sim import OceanWorld

    world = OceanWorld("mission1")
    try:
        wreck = next(o for o in world.ground_truth().objects if o.name == "warship")
        world.set_pose(wreck.x + 8.0, wreck.y - 8.0, -9.0, math.pi / 2)  # 15 m above the canyon floor
        oracle = make_perception(VLMConfig(backend="oracle"), world=world)
        frame = np.zeros((64, 64, 3), np.uint8)
        assert oracle.describe(frame, 90.0, seabed=frame).objects == ()  # no pitch given: the level view only
        scene = oracle.describe(frame, 90.0, seabed=frame, seabed_pitch_deg=-60.0)
        assert [(o.label, o.position) for o in scene.objects] == [("warship", "bottom-far")]
    finally:
        world.close()
