"""Folding a sweep into the vehicle's frame, and remembering where the vehicle has looked."""

from __future__ import annotations

import math

from oceanplan.mission.scene import fold
from oceanplan.types import LandscapeDescriptor, Observation, SceneDescription, area_of


def test_view_offsets_map_to_vehicle_areas():
    assert [area_of(math.radians(d)) for d in (0, 30, 90, 135, 180, -90, -45)] == [
        "front",
        "front",
        "left",
        "back",
        "back",
        "right",
        "front",
    ]


def test_fold_puts_side_views_in_the_vehicle_frame():
    views = [
        (0.0, SceneDescription((), (LandscapeDescriptor("bright plain", "front"),))),
        (
            math.pi / 2,
            SceneDescription(
                (Observation("warship", "center-far", 0.9),), (LandscapeDescriptor("dark rocky hill", "front"),)
            ),
        ),
        (math.pi, SceneDescription((Observation("glider", "center-far"),), ())),
    ]
    scene = fold(views, 0.0)
    assert [(o.label, o.position) for o in scene.objects] == [("warship", "left-far")]
    assert {(d.kind, d.area) for d in scene.landscapes} == {("bright plain", "front"), ("dark rocky hill", "left")}


def test_every_third_votes_for_the_area_it_looks_into():
    canyon_right = SceneDescription(
        (),
        (
            LandscapeDescriptor("bright plain", "left"),
            LandscapeDescriptor("bright plain", "front"),
            LandscapeDescriptor("narrow canyon", "right"),
        ),
    )
    plain = SceneDescription((), tuple(LandscapeDescriptor("bright plain", a) for a in ("left", "front", "right")))
    canyon = SceneDescription((), tuple(LandscapeDescriptor("narrow canyon", a) for a in ("left", "front", "right")))
    # the view at -45 deg sees the canyon in its right third (-72 deg): with the -90 deg view, the right is canyon
    views = [(0.0, plain), (-math.pi / 4, canyon_right), (-math.pi / 2, canyon), (math.pi / 2, plain)]
    areas = {d.area: d.kind for d in fold(views, 0.0, fov_deg=80.0).landscapes}
    assert areas["right"] == "narrow canyon" and areas["front"] == "bright plain" and areas["left"] == "bright plain"
