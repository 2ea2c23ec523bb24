import json

import pytest

from sim.scenario import ScenarioError, load, names, parse
from sim.terrain import REGION_KINDS, WorldTerrain

GOOD = """
name = "t"
seed = 1
[world]
size_m = 500
[start]
x = 10
y = 20
depth_m = 5
"""


def _write(tmp_path, text, suffix=".toml"):
    path = tmp_path / f"case{suffix}"
    path.write_text(text)
    return path


def test_names_lists_the_shipped_scenarios():
    assert {
        "mission1",
        "mission2",
        "mission3_speed_drop",
        "mission3_gust",
        "mission3_obstacle",
        "tiny",
        "random",
    } <= set(names())


def test_shipped_scenarios_have_what_the_paper_describes():
    m1 = load("mission1")
    warship = next(o for o in m1.objects if o.kind == "warship")
    assert ((warship.x - m1.start.x) ** 2 + (warship.y - m1.start.y) ** 2) ** 0.5 > 7 * m1.visibility_m
    for seed in (0, 100, 219):  # the pinned regions hold whatever the seed: a plain start, a canyon wreck
        terrain = WorldTerrain(seed, m1.size_m, m1.regions)
        assert REGION_KINDS[int(terrain.region(m1.start.x, m1.start.y))] == "plain"
        assert REGION_KINDS[int(terrain.region(warship.x, warship.y))] == "canyon"
    m2 = load("mission2")
    reef = next(o for o in m2.objects if o.kind == "coral_reef")
    assert REGION_KINDS[int(WorldTerrain(100, m2.size_m, m2.regions).region(reef.x, reef.y))] == "plain"
    assert sum(o.kind == "glider" for o in m2.objects) == 2
    assert {o.kind for o in m2.objects} == {"warship", "glider", "coral_reef"}
    faults = {n: type(load(n).faults[0]).__name__ for n in names() if n.startswith("mission3")}
    assert faults == {
        "mission3_speed_drop": "ThrusterDegradation",
        "mission3_gust": "LateralGust",
        "mission3_obstacle": "MovingObstacle",
    }
    assert load("mission3_gust").faults[0].side == "left"


def test_random_scenarios_are_seeded():
    assert load("random", seed=3) == load("random", seed=3)
    assert load("random", seed=3) != load("random", seed=4)


def test_a_valid_file_loads_in_toml_and_json(tmp_path):
    scen = load(_write(tmp_path, GOOD))
    assert (scen.name, scen.seed, scen.size_m, scen.start.depth_m) == ("t", 1, 500.0, 5.0)
    data = {"name": "j", "world": {"size_m": 800}, "start": {"x": 1, "y": 2, "depth_m": 3}}
    assert load(_write(tmp_path, json.dumps(data), ".json")).size_m == 800.0
    assert load(_write(tmp_path, GOOD), seed=9).seed == 9


@pytest.mark.parametrize(
    "extra, key, expected",
    [
        ("[camera]\nwidht = 64", "camera.widht", "unknown key"),
        ('[[objects]]\nkind = "submarine"\nx = 1\ny = 2', "objects[0].kind", "one of"),
        ('[[objects]]\nkind = "glider"\nx = "far"\ny = 2', "objects[0].x", "expected"),
        ('[[objects]]\nkind = "glider"\ny = 2', "objects[0].x", "missing key"),
        ('[[faults]]\ntype = "lateral_gust"\nside = "up"', "faults[0].side", '"left" or "right"'),
        ('[[faults]]\ntype = "meteor"', "faults[0].type", "one of"),
        ('[[faults]]\ntype = "thruster_degradation"\ntrigger = { x = 3 }', "faults[0].trigger.x", "both x and y"),
        ("[current]\nmean = [1]", "current.mean", "two numbers"),
        ('[[regions]]\nkind = "hill"\nx = 1\ny = 1\nradius_m = -5', "regions[0].radius_m", "> 0"),
        ('[[objects]]\nkind = "glider"\nx = 900\ny = 2', "objects[0].x", "inside the 500 m world"),
        ('[[faults]]\ntype = "moving_obstacle"\nobject = "ghost"', "faults[0].object", "name of an object"),
    ],
)
def test_invalid_files_name_the_file_the_key_and_the_expectation(tmp_path, extra, key, expected):
    path = _write(tmp_path, GOOD + "\n" + extra)
    with pytest.raises(ScenarioError) as err:
        load(path)
    message = str(err.value)
    assert str(path) in message and f"'{key}'" in message and expected in message


def test_visibility_below_15_m_is_rejected(tmp_path):
    text = GOOD.replace("size_m = 500", "size_m = 500\nvisibility_m = 10")
    with pytest.raises(ScenarioError, match=r"world.visibility_m.*>= 15"):
        load(_write(tmp_path, text))


def test_unreadable_and_missing_files(tmp_path):
    with pytest.raises(ScenarioError, match="not valid TOML"):
        load(_write(tmp_path, "seed = = 1"))
    with pytest.raises(ScenarioError, match="no such scenario file"):
        load(tmp_path / "nope.toml")
    with pytest.raises(ScenarioError, match="'seed'"):
        parse({"seed": "one"}, "inline")
    with pytest.raises(ScenarioError, match="'seed'"):
        parse({"seed": True}, "inline")


def test_cli_lists_and_checks(tmp_path, capsys):
    from sim.__main__ import main

    assert main([]) == 0
    listing = capsys.readouterr().out
    assert "mission1" in listing and "random" in listing
    good, bad = _write(tmp_path, GOOD), tmp_path / "bad.toml"
    bad.write_text(GOOD + "\n[world]\nsize_m = 5\n")
    assert main([str(good)]) == 0 and "ok" in capsys.readouterr().out
    assert main([str(bad)]) == 2
    assert "bad.toml" in capsys.readouterr().err
