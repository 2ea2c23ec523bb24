"""The embedded detector on rendered frames: each object at each position category, empty water, speed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from oceanplan.config import MotionConfig, VLMConfig
from oceanplan.perception.classes import close_m, object_classes
from oceanplan.perception.geometry import category, sector
from oceanplan.perception.make_references import aim, target_point
from oceanplan.perception.oracle import GroundTruthPerception

OFFSETS = {
    "center-far": (0, 0),
    "left-far": (-28, 0),
    "right-far": (28, 0),
    "top-far": (0, 22),
    "bottom-far": (0, -22),
    "close": (0, 0),
}
# (range from the object's centre in m, side it is seen from in degrees), far and close
RANGES = {"glider": ((8.0, 200), (2.5, 200)), "reef": ((13.0, 200), (5.0, 200)), "warship": ((32.0, 10), (13.0, 100))}
KIND = {"glider": "glider", "reef": "coral_reef", "warship": "warship"}


def _frame(world, name, where, size=64):
    (far, far_side), (near, near_side) = RANGES[name]
    rng, side = (near, near_side) if where == "close" else (far, far_side)
    aim(world, target_point(world, name), rng, side, *OFFSETS[where], 1.0)
    truth = [v for v in world.objects_in_view(size, size) if v.name == name]
    assert truth, f"{name} not in view"
    assert (
        category(close_m(object_classes(), truth[0].kind), truth[0].bbox, (size, size), truth[0].distance_m) == where
    ), "bad test view"
    return world.camera(size, size).rgb


@pytest.mark.parametrize("where", list(OFFSETS))
@pytest.mark.parametrize("name", list(RANGES))
def test_each_object_at_each_position(embedded, tiny, name, where):
    found = {o.label: o for o in embedded.detect(_frame(tiny, name, where))}
    assert KIND[name] in found, f"missed: {found}"
    assert found[KIND[name]].position == where
    assert 0.5 <= found[KIND[name]].confidence <= 1.0


@pytest.mark.parametrize("seed", [101, 106])
def test_mission2_first_view_shows_the_warship_and_the_glider_on_its_right(embedded, seed):
    """Mission 2 starts 14 m from the wreck, which lies broadside some 15 m below: the sense sweep's first
    view (level, at detect_size) shows it low in the frame; the glider beside it, lower and further right,
    is out of that frame and shows at the right of the same view's seabed frame. (Seeds whose canyon floor
    under the wreck is not cut: in a cut it lies 20 m down, beyond the level frame.)"""
    from sim import OceanWorld

    size = MotionConfig().detect_size
    world = OceanWorld("mission2", seed=seed)
    try:
        scene = embedded.describe(world.camera(size, size).rgb, heading_deg=90.0)
        truth = GroundTruthPerception(world, VLMConfig()).detect(world.camera(size, size).rgb)
        pitch = math.radians(MotionConfig().seabed_pitch_deg)
        seabed = {o.label: o.position for o in embedded.detect(world.camera(size, size, pitch_offset=pitch).rgb)}
        glider = next(v.bbox for v in world.objects_in_view(size, size, pitch_offset=pitch) if v.kind == "glider")
    finally:
        world.close()
    assert (
        {(o.label, o.position) for o in scene.objects}
        == {(o.label, o.position) for o in truth}
        == {("warship", "bottom-far")}
    )
    assert all(o.heading_deg == 90.0 for o in scene.objects)
    assert seabed == {"warship": "top-far", "glider": "right-far"}
    assert glider[0] + glider[2] > 2 * 2 * size / 3  # truly in the right third: the warship's right end


def test_open_water_shows_nothing(embedded, tiny):
    tiny.set_pose(60.0, 150.0, -3.0, 2.5, 0.5)  # looking up and away from every object
    assert tiny.objects_in_view() == ()
    assert embedded.detect(tiny.camera().rgb) == ()


def test_rejects_what_is_not_an_rgb_frame(embedded):
    with pytest.raises(ValueError, match="RGB uint8"):
        embedded.detect(np.zeros((64, 64), np.uint8))
    with pytest.raises(ValueError, match="RGB uint8"):
        embedded.detect(np.zeros((64, 64, 3), np.float32))


@pytest.mark.parametrize(
    ("bbox", "expected"),
    [
        ((28, 28, 35, 35), "center-far"),
        ((0, 28, 8, 35), "left-far"),
        ((56, 28, 63, 35), "right-far"),
        ((28, 0, 35, 8), "top-far"),
        ((28, 56, 35, 63), "bottom-far"),
        ((0, 0, 6, 20), "left-far"),
        ((0, 0, 20, 6), "top-far"),
    ],
)
def test_sector_geometry(bbox, expected):
    assert sector(bbox, (64, 64)) == expected


@pytest.fixture(scope="module")
def above_the_wreck():
    """Mission 1's wreck on the canyon floor, below a vehicle at cruise depth 8 m south and 8 m east of it."""
    from sim import OceanWorld

    world = OceanWorld("mission1")
    wreck = next(o for o in world.ground_truth().objects if o.name == "warship")
    world.set_pose(wreck.x + 8.0, wreck.y - 8.0, -9.0, math.pi / 2)
    yield world
    world.close()


def test_a_wreck_below_the_level_view_is_seen_in_the_seabed_frame_as_bottom_far(embedded, above_the_wreck):
    world, down = above_the_wreck, math.radians(MotionConfig().seabed_pitch_deg)
    assert not [v for v in world.objects_in_view(128, 128) if v.kind == "warship"]  # below the field of view
    (below,) = world.objects_in_view(128, 128, pitch_offset=down)
    assert below.kind == "warship" and below.distance_m > close_m(
        object_classes(), "warship"
    )  # far below: 15 m to its deck
    scene = embedded.describe(world.camera(128, 128).rgb, 90.0, seabed=world.camera(128, 128, pitch_offset=down).rgb)
    assert [(o.label, o.position, o.heading_deg) for o in scene.seen("warship")] == [("warship", "bottom-far", 90.0)]
    assert embedded.describe(world.camera(128, 128).rgb, 90.0).seen("warship") == ()


def test_seen_below_adds_only_what_the_level_frame_misses():
    from oceanplan.perception.geometry import seen_below
    from oceanplan.types import Observation

    level = (Observation("glider", "left-far", 0.9, 45.0),)
    down = (
        Observation("glider", "close", 0.8, 45.0),
        Observation("warship", "center-far", 0.7, 45.0),
        Observation("coral_reef", "close", 0.6, 45.0),
    )
    assert seen_below(level, down) == (level[0], Observation("warship", "bottom-far", 0.7, 45.0), down[2])
    assert seen_below((), ()) == ()
    # a seabed frame's faint specks are not trusted
    assert seen_below((), (Observation("coral_reef", "right-far", 0.5, 0.0),)) == ()
