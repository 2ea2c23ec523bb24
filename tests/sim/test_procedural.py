"""Procedural worlds (sim/procedural.py), the SlopeTerrain, the scenario checker, the preview CLI, random
start headings and the compass bias. Development seeds (0-9999) only."""

import math
from dataclasses import replace

import numpy as np
import pytest

from sim import OceanWorld
from sim.objects import ObjectSpec
from sim.procedural import CRUISE_DEPTH_M, FAMILIES, MAX_TARGET_ALTITUDE_M, SEED_RANGES, TARGETS, generate
from sim.scenario import Scenario, ScenarioError, Start, check, load, names, start_heading
from sim.sensors import COMPASS_BIAS_DEG, NO_NOISE, NoiseSpec
from sim.terrain import REGION_KINDS, SLOPE_DEPTH_M, Canyon, GridTerrain, SlopeTerrain

SEEDS = range(30)
BANDS = {"wreck": (200.0, 1500.0), "glider-reef": (200.0, 1500.0), "against-knowledge": (150.0, 600.0)}


def _obj(scen, name):
    return next(o for o in scen.objects if o.name == name)


def _kind(scen, x, y):
    return REGION_KINDS[int(scen.terrain.region(x, y))]


def test_seed_ranges_keep_held_out_seeds_away():
    assert SEED_RANGES["development"] == (0, 9999) and SEED_RANGES["validation"] == (10000, 19999)
    assert SEED_RANGES["held-out"][0] == 100000 and max(SEEDS) < 10000


@pytest.mark.parametrize("family", list(FAMILIES))
def test_same_seed_same_world_other_seed_other_world(family):
    a, b, c = generate(family, 4), generate(family, 4), generate(family, 5)
    assert a == b and a.objects == b.objects and a.start == b.start
    xs, ys = np.linspace(0, 3000, 200), np.linspace(3000, 0, 200)
    assert np.array_equal(a.terrain.height(xs, ys), b.terrain.height(xs, ys))
    assert a.objects != c.objects and a.start != c.start


@pytest.mark.parametrize("family", list(FAMILIES))
def test_every_world_passes_the_checker_and_keeps_its_family_rules(family):
    lo, hi = BANDS[family]
    for seed in SEEDS:
        scen = check(generate(family, seed))
        target = _obj(scen, TARGETS[family])
        assert lo <= math.dist((scen.start.x, scen.start.y), (target.x, target.y)) <= hi, seed
        assert scen.start.depth_m == CRUISE_DEPTH_M
        assert len({o.name for o in scen.objects}) == len(scen.objects)
        reef = _obj(scen, "reef")
        assert _kind(scen, reef.x, reef.y) == "plain"
        if family == "wreck":
            assert _kind(scen, target.x, target.y) == "canyon" and 2 <= len(scen.terrain.canyons) <= 5
            assert scen.terrain.axis_distance(target.x, target.y) < 5.0  # on the channel floor
        if family == "against-knowledge":
            assert _kind(scen, target.x, target.y) == "plain" and len(scen.terrain.canyons) >= 2
            assert scen.terrain.axis_distance(target.x, target.y) > 500.0
        if family == "glider-reef":
            assert math.dist((target.x, target.y), (reef.x, reef.y)) < 15.0  # circling the reef
        if family != "glider-reef":  # the wreck's seabed is within the down-looking camera's reach
            seabed = float(scen.terrain.height(target.x, target.y))
            assert -CRUISE_DEPTH_M - seabed < MAX_TARGET_ALTITUDE_M


def test_about_half_the_glider_reef_worlds_have_a_decoy_by_a_wreck_near_the_start():
    with_decoy = 0
    for seed in range(40):
        scen = generate("glider-reef", seed)
        if any(o.name == "decoy_glider" for o in scen.objects):
            with_decoy += 1
            for name in ("decoy_glider", "warship"):
                o = _obj(scen, name)
                assert math.dist((scen.start.x, scen.start.y), (o.x, o.y)) < 60.0
    assert 12 <= with_decoy <= 28


def test_seabed_deepens_toward_a_canyon_axis_over_hundreds_of_metres():
    axis = tuple((float(x), 1500.0) for x in np.arange(900.0, 2101.0, 30.0))
    terrain = SlopeTerrain(3, 3000.0, (Canyon(axis, 60.0),), hill_share=0.0)
    xs = np.linspace(1200.0, 1800.0, 40)
    for side in (1.0, -1.0):
        near = terrain.height(xs, 1500.0 + side * 300.0).mean()
        far = terrain.height(xs, 1500.0 + side * 900.0).mean()
        assert near < far - 2.0  # about 8 m x (1 - smoothstep(300 / 500)) = 2.8 m deeper
    floor = terrain.height(xs, np.full_like(xs, 1500.0)).mean()
    assert floor < near - SLOPE_DEPTH_M * 0.5  # the channel floor: slope and cut together
    assert terrain.slope(np.array([1500.0]), np.array([1500.0]))[0] > 0.98


def test_the_reef_plain_is_shallower_than_the_other_plains():
    for seed in range(10):
        scen = generate("glider-reef", seed)
        t, reef = scen.terrain, _obj(scen, "reef")
        others = np.mean([float(t.height(p.x, p.y)) for p in t.plains[1:]])
        assert float(t.height(reef.x, reef.y)) > others + 1.0
        assert float(t.height(reef.x, reef.y)) < -CRUISE_DEPTH_M - 2.5  # the coral stays below cruise depth


def test_load_names_and_errors():
    assert {"procedural:wreck", "procedural:glider-reef", "procedural:against-knowledge"} <= set(names())
    assert load("procedural:wreck", seed=3) == generate("wreck", 3)
    assert load("procedural:wreck") == generate("wreck", 0)
    with pytest.raises(ScenarioError, match="procedural:glider-reef"):
        load("procedural:submarine")
    with pytest.raises(ScenarioError, match="unknown procedural family"):
        generate("submarine", 1)


def test_checker_reports_what_is_wrong():
    scen = generate("wreck", 2)
    with pytest.raises(ScenarioError, match="within 1 m of the seabed"):
        check(replace(scen, start=replace(scen.start, depth_m=60.0)))
    with pytest.raises(ScenarioError, match="not unique"):
        check(replace(scen, objects=(*scen.objects, scen.objects[0])))
    with pytest.raises(ScenarioError, match="leaves the 3000 m world"):
        check(replace(scen, objects=(ObjectSpec("glider", "far", 3500.0, 10.0),)))
    ridge = np.full((11, 11), -20.0)
    ridge[:, 5] = -6.0  # a wall up to 6 m depth across the middle of a 100 m square
    walled = Scenario(
        "walled",
        0,
        100.0,
        Start(10.0, 50.0, 9.0),
        objects=(ObjectSpec("warship", "w", 90.0, 50.0),),
        terrain=GridTerrain(ridge, 10.0, "hill"),
    )
    with pytest.raises(ScenarioError, match="'w' is not reachable at cruise depth 9 m"):
        check(walled)
    for name in ("mission1", "mission2", "tiny"):
        check(load(name))


def test_cli_checks_a_generated_world_and_previews_it(tmp_path, capsys):
    from sim.__main__ import main

    assert main(["procedural:wreck", "--seed", "5"]) == 0
    assert "ok" in capsys.readouterr().out
    out = tmp_path / "map.png"
    assert main(["preview", "procedural:glider-reef", "--seed", "2", "--out", str(out), "--px", "200"]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["preview", "procedural:nothing"]) == 2


@pytest.mark.parametrize("family, seed", [("wreck", 1), ("against-knowledge", 2), ("glider-reef", 3)])
def test_the_target_is_seen_from_cruise_depth_within_15_m(family, seed):
    scen = generate(family, seed)
    with OceanWorld(scen) as world:
        target = next(o for o in world.ground_truth().objects if o.name == TARGETS[family])
        for bearing in np.radians([0.0, 90.0, 180.0, 270.0]):
            x, y = target.x - 15.0 * math.cos(bearing), target.y - 15.0 * math.sin(bearing)
            world.set_pose(x, y, -CRUISE_DEPTH_M, float(bearing))
            seen = {o.name for pitch in (0.0, math.radians(-60.0)) for o in world.objects_in_view(pitch_offset=pitch)}
            assert target.name in seen, (family, seed, bearing)


def test_random_start_heading_is_drawn_from_the_seed(tmp_path):
    text = '[world]\nsize_m = 500\n[start]\nx = 250\ny = 250\ndepth_m = 5\nheading_deg = "random"\n'
    path = tmp_path / "r.toml"
    path.write_text(text)
    scen = load(path)
    assert scen.start.random_heading and scen.start.heading == start_heading(scen.start, 0)
    headings = {round(load(path, seed=k).start.heading, 6) for k in range(8)}
    assert len(headings) == 8 and all(-math.pi <= h <= math.pi for h in headings)
    assert load(path, seed=3) == load(path, seed=3)
    with OceanWorld(scen, seed=6) as world:  # the world draws from its own seed
        assert world.state.yaw == pytest.approx(start_heading(scen.start, 6))
    path.write_text(text.replace('"random"', '"north"'))
    with pytest.raises(ScenarioError, match=r"start\.heading_deg"):
        load(path)


def test_compass_bias_is_constant_with_a_seeded_sign(tmp_path):
    scen = replace(load("tiny"), noise=replace(NO_NOISE, heading_bias_deg=0.2))
    signs = set()
    with OceanWorld(scen) as world:
        for seed in range(8):
            world.reset(seed=seed)
            bias = world.imu().attitude[2] - world.state.yaw
            assert abs(bias) == pytest.approx(math.radians(0.2)) and bias == world.compass_bias
            signs.add(math.copysign(1.0, bias))
        assert signs == {1.0, -1.0}
        world.reset(scenario=replace(scen, noise=NO_NOISE))
        assert world.imu().attitude[2] == world.state.yaw
    assert NoiseSpec().heading_bias_deg == 0.0  # shipped scenarios: unbiased until re-measured
    assert generate("wreck", 3).noise.heading_bias_deg == COMPASS_BIAS_DEG == 0.2
    base = "[world]\nsize_m = 500\n[start]\nx = 250\ny = 250\n[noise]\nheading_bias_deg = "
    path = tmp_path / "n.toml"
    path.write_text(base + "0.5\n")
    assert load(path).noise.heading_bias_deg == 0.5
    path.write_text(base + "-0.5\n")
    with pytest.raises(ScenarioError, match=r"noise.heading_bias_deg.*bias >= 0 degrees"):
        load(path)
