"""Object kinds given as data: a scenario's [shapes] table, its checks, and the world built from it."""

from __future__ import annotations

import pytest

from sim import OceanWorld
from sim.scenario import ScenarioError, parse

BUOY = {
    "name": "buoy",
    "world": {"size_m": 200},
    "start": {"x": 100, "y": 100, "depth_m": 5},
    "shapes": {
        "mooring_buoy": {
            "lift_m": 1.0,
            "parts": [
                {"geometry": "cylinder", "size": [0.1, 3.0], "at": [0, 0, 1.5]},
                {"geometry": "sphere", "size": [0.8], "at": [0, 0, 3.4], "rgba": [1.0, 0.4, 0.05]},
            ],
        }
    },
    "objects": [{"kind": "mooring_buoy", "x": 110, "y": 100}],
}


def _with(part: dict | None = None, **top) -> dict:
    shape = {"parts": [part]} if part is not None else BUOY["shapes"]["mooring_buoy"]
    return {**BUOY, "shapes": {"mooring_buoy": shape}, **top}


def test_a_shape_makes_a_kind_the_world_builds_and_sees():
    scen = parse(BUOY)
    (spec,) = scen.objects
    assert spec.kind == "mooring_buoy" and spec.name == "mooring_buoy0" and spec.shape is not None
    assert spec.shape.radius_m == pytest.approx(3.4 + 0.8)
    world = OceanWorld(scen)
    try:
        (truth,) = world.ground_truth().objects
        assert truth.kind == "mooring_buoy" and truth.radius_m == pytest.approx(4.2)
        assert truth.z == pytest.approx(world.heights.height_at(110.0, 100.0) + 1.0)
        world.set_pose(100.0, 100.0, truth.z + 3.0, 0.0, 0.0)
        assert [v.kind for v in world.objects_in_view(64, 64)] == ["mooring_buoy"]
    finally:
        world.close()


@pytest.mark.parametrize(
    ("data", "fragment"),
    [
        (_with({"geometry": "box", "size": [1.0]}), "key 'shapes.mooring_buoy.parts[0].size': expected 3 numbers"),
        (_with({"geometry": "cone", "size": [1.0]}), "geometry': expected one of ['box', 'sphere', 'cylinder']"),
        (
            _with({"geometry": "sphere", "size": [-1.0]}),
            "key 'shapes.mooring_buoy.parts[0].size[0]': expected a finite number in [0.01, 200]",
        ),
        (
            _with({"geometry": "sphere", "size": [1], "rgba": [2, 0, 0]}),
            "key 'shapes.mooring_buoy.parts[0].rgba[0]': expected a finite number in [0, 1]",
        ),
        (_with({"geometry": "sphere", "size": [1], "at": [0, 0]}), "key 'shapes.mooring_buoy.parts[0].at'"),
        (
            _with({"geometry": "sphere", "size": [1], "colour": "red"}),
            "unknown key 'shapes.mooring_buoy.parts[0].colour'",
        ),
        ({**BUOY, "shapes": {}}, "key 'objects[0].kind': expected one of ['warship', 'glider', 'coral_reef'] or"),
    ],
)
def test_a_bad_shape_names_its_key(data, fragment):
    with pytest.raises(ScenarioError) as err:
        parse(data, "case.toml")
    assert fragment in str(err.value), str(err.value)
