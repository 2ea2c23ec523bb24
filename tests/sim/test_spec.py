"""`sim.spec.validate`: every value of a scenario checked against its field's rule (sim/ranges.py), whether the
scenario came from a file, a generator or code; and `resolve`, through which the mission and every world
pass it."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from sim.currents import CurrentSpec
from sim.faults import LateralGust, ThrusterDegradation, Trigger
from sim.objects import ObjectSpec
from sim.ranges import Rule
from sim.scenario import Scenario, ScenarioError, Start, load, names, resolve, validate
from sim.sensors import NoiseSpec
from sim.terrain import RegionDisc
from sim.vehicle import VehicleParams

BASE = Scenario("code", 1, 500.0, Start(10.0, 20.0, 5.0))
NAN, INF = math.nan, math.inf


@pytest.mark.parametrize("name", [n for n in names() if n != "random"] + ["random"])
def test_every_shipped_and_generated_world_is_valid(name):
    scen = load(name)
    assert validate(scen) is scen


@pytest.mark.parametrize(
    ("changes", "key", "expected"),
    [
        ({"start": Start(10.0, 20.0, 5.0, NAN)}, "start.heading_deg", "a finite number, got nan"),
        ({"start": Start(10.0, 20.0, INF)}, "start.depth_m", "a finite number in [0, 11000], got inf"),
        ({"start": Start(-1.0, 20.0, 5.0)}, "start.x", "a coordinate inside the 500 m world [0, 500], got -1.0"),
        ({"size_m": NAN}, "world.size_m", "a finite number in [10, 100000], got nan"),
        ({"seed": -1}, "seed", "an integer in [0, 4294967295], got -1"),
        ({"seed": 2.5}, "seed", "an integer in [0, 4294967295], got 2.5"),
        ({"visibility_m": INF}, "world.visibility_m", "a finite number >= 15, got inf"),
        ({"camera_size": (64, 2)}, "camera.height", "an integer in [8, 1024], got 2"),
        ({"camera_size": (True, 64)}, "camera.width", "an integer in [8, 1024], got True"),
        ({"camera_fov_deg": 0.0}, "camera.fov_deg", "in [20, 150]"),
        ({"tile_samples": 4}, "world.tile_samples", "an integer in [5, 129]"),
        ({"regions": (RegionDisc("plain", 1.0, 1.0, 0.0),)}, "regions[0].radius_m", "a finite number > 0, got 0.0"),
        ({"regions": (RegionDisc("lava", 1.0, 1.0, 5.0),)}, "regions[0].kind", "one of ['plain', 'hill', 'canyon']"),
        ({"objects": (ObjectSpec("glider", "g", 9.0, 9.0, z=NAN),)}, "objects[0].z", "in [-11000, 0], got nan"),
        ({"objects": (ObjectSpec("glider", "g", 9.0, 9.0, yaw=INF),)}, "objects[0].yaw_deg", "a finite number"),
        ({"objects": (ObjectSpec("glider", "g", 9.0, 9.0, path=((1.0, NAN),)),)}, "objects[0].path[0][1]", "finite"),
        ({"objects": (ObjectSpec("glider", "g", 9.0, 9.0, speed_mps=-1.0),)}, "objects[0].speed_mps", ">= 0"),
        ({"current": CurrentSpec((0.1, 5.0))}, "current.mean[1]", "a finite number in [-3, 3], got 5.0"),
        ({"current": CurrentSpec(scale_m=0.0)}, "current.scale_m", "> 0"),
        ({"noise": NoiseSpec(gps=NAN)}, "noise.gps", "a finite number >= 0, got nan"),
        ({"vehicle": VehicleParams(max_speed=0.0)}, "vehicle.max_speed", "> 0"),
        ({"faults": (ThrusterDegradation(1.0),)}, "faults[0].factor", "in [0, 1), got 1.0"),
        ({"faults": (LateralGust(side="up"),)}, "faults[0].side", '"left" or "right", got \'up\''),
        ({"faults": (LateralGust(trigger=Trigger(time_s=NAN)),)}, "faults[0].trigger.time_s", ">= 0, got nan"),
    ],
)
def test_validate_names_the_key_the_value_and_what_was_expected(changes, key, expected):
    with pytest.raises(ScenarioError) as err:
        validate(replace(BASE, **changes), "world.toml")
    assert str(err.value).startswith(f"world.toml: key '{key}': expected ") and expected in str(err.value)


def test_optional_values_may_be_left_out_and_an_object_may_have_no_path():
    scen = replace(BASE, objects=(ObjectSpec("glider", "g", 9.0, 9.0),), faults=(ThrusterDegradation(),))
    assert validate(scen) is scen


def test_resolve_checks_a_scenario_built_in_code_as_it_checks_a_file(tmp_path):
    """The mission and OceanWorld build their world through `resolve`: the same `validate` as `python -m sim`."""
    with pytest.raises(ScenarioError, match=r"^code: key 'start.heading_deg': expected a finite number, got nan$"):
        resolve(replace(BASE, start=Start(10.0, 20.0, 5.0, NAN)))
    path = tmp_path / "w.toml"
    path.write_text("[world]\nsize_m = 500\n[start]\nx = 10\ny = 20\nheading_deg = nan\n")
    with pytest.raises(ScenarioError, match=r"w.toml: key 'start.heading_deg': expected a finite number, got nan$"):
        resolve(str(path))


def test_a_huge_value_is_cut_in_the_message():
    with pytest.raises(ScenarioError) as err:
        validate(
            replace(BASE, objects=(ObjectSpec("glider", "g" * 10, 9.0, 9.0, path=((1.0, 2.0),) * 5 + ((NAN, 1.0),)),))
        )
    assert "objects[0].path[5][0]" in str(err.value) and len(str(err.value)) < 200


def test_a_rule_says_what_it_expects():
    assert Rule(0.0, 1.0, open_hi=True).expected(500.0) == "a finite number in [0, 1)"
    assert Rule(integer=True).expected(500.0) == "an integer"
    assert Rule(hi=3.0, open_hi=True).expected(500.0) == "a finite number < 3"
    assert Rule(choices=("a", "b", "c")).expected(500.0) == "one of ['a', 'b', 'c']"
    assert not Rule(integer=True, lo=0).holds(10**400 * -1, 1.0) and Rule(integer=True).holds(10**400, 1.0)
    assert not Rule().holds("1", 1.0) and not Rule().holds(None, 1.0) and not Rule().holds(False, 1.0)
