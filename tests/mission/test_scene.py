"""Folding a sweep into the vehicle's frame, and remembering where the vehicle has looked."""

from __future__ import annotations

import math

import pytest

from oceanplan.mission.scene import ExploredMemory, LandscapeMemory, fold
from oceanplan.types import LandscapeDescriptor, Observation, SceneDescription, area_of


def test_view_offsets_map_to_vehicle_areas():
    assert [area_of(math.radians(d)) for d in (0, 30, 90, 135, 180, -90, -45)] == [
        "front", "front", "left", "back", "back", "right", "front"]


def test_fold_puts_side_views_in_the_vehicle_frame():
    views = [(0.0, SceneDescription((), (LandscapeDescriptor("bright plain", "front"),))),
             (math.pi / 2, SceneDescription((Observation("warship", "center-far", 0.9),),
                                            (LandscapeDescriptor("dark rocky hill", "front"),))),
             (math.pi, SceneDescription((Observation("glider", "center-far"),), ()))]
    scene = fold(views, 0.0)
    assert [(o.label, o.position) for o in scene.objects] == [("warship", "left-far")]
    assert {(d.kind, d.area) for d in scene.landscapes} == {("bright plain", "front"), ("dark rocky hill", "left")}


def test_explored_follows_the_world_not_the_heading():
    memory = ExploredMemory(leg_m=36.0, radius_m=25.0)
    memory.add(0.0, 0.0)
    assert memory.explored(36.0, 0.0, 0.0) == {"back"}  # came east: the start is behind
    assert memory.explored(36.0, 0.0, math.pi / 2) == {"left"}  # same place facing north


def test_a_fully_explored_neighbourhood_leaves_its_least_seen_side_open():
    memory = ExploredMemory(leg_m=36.0, radius_m=25.0)
    for x, y in ((36, 0), (-36, 0), (0, 36), (0, -30)):
        memory.add(x, y)
    assert memory.explored(0.0, 0.0, 0.0) == {"front", "back", "left"}


def test_landscapes_left_behind_are_recalled_until_explored():
    explored = ExploredMemory(leg_m=36.0, radius_m=25.0)
    memory = LandscapeMemory(explored, range_m=300.0)
    explored.add(0.0, 0.0)
    scene = SceneDescription((), (LandscapeDescriptor("narrow canyon", "right"),
                                  LandscapeDescriptor("bright plain", "front")))
    memory.add(scene, 0.0, 0.0, 0.0, phase=1)  # facing east: the canyon lies south, the plain east
    explored.add(36.0, 0.0)  # went east and swept there: the plain's glimpse is explored now
    recalled = memory.recall(36.0, 0.0, math.pi / 2)  # facing north
    assert [(d.kind, d.area, d.seen_phase) for d in recalled] == [("narrow canyon", "back", 1)]
    assert recalled[0].distance_m == pytest.approx(math.hypot(36.0, 36.0), abs=0.1)
    assert recalled[0].text == "a narrow canyon behind, 51 m away (seen in phase 1)"
    assert memory.recall(400.0, 0.0, 0.0) == ()  # beyond the recall range
    explored.add(0.0, -36.0)
    assert memory.recall(36.0, 0.0, 0.0) == ()  # swept there: nothing left to recall


def test_every_third_votes_for_the_area_it_looks_into():
    canyon_right = SceneDescription((), (LandscapeDescriptor("bright plain", "left"),
                                         LandscapeDescriptor("bright plain", "front"),
                                         LandscapeDescriptor("narrow canyon", "right")))
    plain = SceneDescription((), tuple(LandscapeDescriptor("bright plain", a) for a in ("left", "front", "right")))
    canyon = SceneDescription((), tuple(LandscapeDescriptor("narrow canyon", a) for a in ("left", "front", "right")))
    # the view at -45 deg sees the canyon in its right third (-72 deg): with the -90 deg view, the right is canyon
    views = [(0.0, plain), (-math.pi / 4, canyon_right), (-math.pi / 2, canyon), (math.pi / 2, plain)]
    areas = {d.area: d.kind for d in fold(views, 0.0, fov_deg=80.0).landscapes}
    assert areas["right"] == "narrow canyon" and areas["front"] == "bright plain" and areas["left"] == "bright plain"
