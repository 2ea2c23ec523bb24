import json
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import sim
from sim.scenario import ScenarioError, load, names, names_help, parse, validate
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


@pytest.mark.parametrize(
    "extra, key, expected",
    [
        ("[start]\nheading_deg = nan", "start.heading_deg", "a finite number, got nan"),
        ('[[objects]]\nkind = "glider"\nx = 30\ny = 30\nz = nan', "objects[0].z", "in [-11000, 0], got nan"),
        ('[[objects]]\nkind = "glider"\nx = 30\ny = 30\nyaw_deg = inf', "objects[0].yaw_deg", "finite"),
        ('[[objects]]\nkind = "glider"\nx = 30\ny = 30\npath = ["a", "b"]', "objects[0].path[0]", "two numbers"),
        ('[[objects]]\nkind = "glider"\nx = 30\ny = 30\npath = [[1, "a"]]', "objects[0].path[0]", "got [1, 'a']"),
        ('[[objects]]\nkind = "glider"\nx = 30\ny = 30\npath = [[1, nan]]', "objects[0].path[0][1]", "finite"),
        ("[current]\nmean = [0.03, 'a']", "current.mean", "two numbers [x, y], got [0.03, 'a']"),
        ("[current]\nmean = [0.03, true]", "current.mean", "two numbers"),
        ("[current]\nmean = [0.03, 9]", "current.mean[1]", "in [-3, 3], got 9.0"),
        ("[current]\neddy_mps = nan", "current.eddy_mps", "in [0, 3], got nan"),
        ("[noise]\ngps = -inf", "noise.gps", ">= 0, got -inf"),
        ("[vehicle]\nbuoyancy_rise_mps = nan", "vehicle.buoyancy_rise_mps", "in [-1, 1]"),
        ('[[regions]]\nkind = "hill"\nx = nan\ny = 1\nradius_m = 3', "regions[0].x", "finite"),
        ('[[faults]]\ntype = "lateral_gust"\ntrigger = { time_s = nan }', "faults[0].trigger.time_s", ">= 0"),
        ('[[faults]]\ntype = "lateral_gust"\ntrigger = { x = 1, y = inf }', "faults[0].trigger.y", "finite"),
        ('[[faults]]\ntype = "thruster_degradation"\nfactor = 1', "faults[0].factor", "in [0, 1)"),
        ("[camera]\nwidth = 4", "camera.width", "an integer in [8, 1024], got 4"),
        ("[camera]\nfov_deg = nan", "camera.fov_deg", "in [20, 150]"),
        ("[world]\ntile_m = inf", "world.tile_m", "in [8, 512]"),
        ("seed = -1", "seed", "an integer from 0 to 4294967295, got -1"),
        ("objects = [1, 2]", "objects[0]", "must be a table, got int"),
    ],
)
def test_every_number_is_finite_and_in_range_and_every_list_element_typed(tmp_path, extra, key, expected):
    """A [start] or [world] line is merged into GOOD's table (TOML refuses a table twice), a top-level key
    replaces GOOD's seed line (top-level keys come before the tables)."""
    if extra.startswith(("[start]", "[world]")):
        text = GOOD.replace(extra.split("\n")[0], extra, 1)
    elif not extra.startswith("["):
        text = GOOD.replace("seed = 1", extra, 1)
    else:
        text = GOOD + "\n" + extra
    path = _write(tmp_path, text)
    with pytest.raises(ScenarioError) as err:
        load(path)
    message = str(err.value)
    assert message.startswith(f"{path}: ") and f"'{key}'" in message and expected in message, message


@pytest.mark.parametrize(
    ("content", "suffix", "fragment"),
    [
        (bytes(range(256)), ".toml", "not UTF-8 text (byte 128); expected a scenario file"),
        (b"\x89PNG\r\n\x1a\n" + bytes(100), ".json", "not UTF-8 text"),
        (b"[" * 100_000, ".json", "not valid JSON: nested too deeply"),
        (b"a = " + b"[" * 100_000, ".toml", "not valid TOML: nested too deeply"),
        (b'{"start": {"x": 1' + b"0" * 5000 + b"}}", ".json", "not valid JSON"),
        (b'{"start": {"x": 1' + b"0" * 400 + b"}}", ".json", "key 'start.x': expected a finite number, got 1000"),
        (b'{"world": {"size_m": 1e999}}', ".json", "key 'world.size_m': expected a finite number in [10, 100000]"),
        (b'{"start": {"heading_deg": NaN}}', ".json", "key 'start.heading_deg': expected a finite number, got nan"),
        (b"[1, 2]", ".json", "the file must hold a table of keys, got list"),
        (b"x" * 1_000_001, ".toml", "larger than 1000000 bytes"),
    ],
    ids=["binary", "png", "deep json", "deep toml", "int too long", "int too big", "1e999", "NaN", "list", "huge"],
)
def test_malformed_files_are_scenario_errors(tmp_path, content, suffix, fragment):
    path = tmp_path / f"bad{suffix}"
    path.write_bytes(content)
    with pytest.raises(ScenarioError) as err:
        load(path)
    assert str(err.value).startswith(f"{path}: ") and fragment in str(err.value) and len(str(err.value)) < 400


def test_a_folder_or_an_unreadable_file_is_a_scenario_error(tmp_path):
    with pytest.raises(ScenarioError, match="is a folder; expected a scenario file"):
        load(tmp_path)
    with pytest.raises(ScenarioError, match=r"expected a seed from 0 to 4294967295, got -1"):
        load("random", seed=-1)


def _toml_value(draw_leaf):
    return st.recursive(
        draw_leaf, lambda inner: st.lists(inner, max_size=4) | st.dictionaries(KEYS, inner, max_size=4), max_leaves=12
    )


KEYS = st.sampled_from(
    [
        "name",
        "seed",
        "world",
        "size_m",
        "start",
        "x",
        "y",
        "z",
        "depth_m",
        "heading_deg",
        "objects",
        "kind",
        "path",
        "regions",
        "radius_m",
        "faults",
        "type",
        "trigger",
        "time_s",
        "current",
        "mean",
        "noise",
        "gps",
        "camera",
        "width",
        "vehicle",
        "yaw_deg",
        "side",
        "object",
        "glider",
        "plain",
    ]
) | st.text(max_size=6)
LEAVES = (
    st.none()
    | st.booleans()
    | st.integers(-(10**400), 10**400)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.sampled_from(["glider", "warship", "plain", "left", "random", "lateral_gust", "moving_obstacle"])
    | st.text(max_size=8)
)
SHAPED = st.fixed_dictionaries(
    {},
    optional={
        "seed": LEAVES,
        "world": st.fixed_dictionaries({}, optional={"size_m": LEAVES, "visibility_m": LEAVES}),
        "start": st.dictionaries(st.sampled_from(["x", "y", "depth_m", "heading_deg"]), LEAVES),
        "objects": st.lists(
            st.fixed_dictionaries(
                {"kind": st.sampled_from(["glider", "warship", "coral_reef", "whale"]), "x": LEAVES, "y": LEAVES},
                optional={"z": LEAVES, "path": _toml_value(LEAVES), "yaw_deg": LEAVES},
            ),
            max_size=3,
        ),
        "current": st.dictionaries(st.sampled_from(["mean", "eddy_mps", "scale_m"]), _toml_value(LEAVES)),
        "faults": st.lists(
            st.dictionaries(st.sampled_from(["type", "side", "trigger", "factor"]), _toml_value(LEAVES))
        ),
    },
)
FUZZ = settings(max_examples=150, deadline=5000, suppress_health_check=[HealthCheck.too_slow])


@FUZZ
@given(data=SHAPED | _toml_value(LEAVES))
def test_any_decoded_data_gives_a_valid_scenario_or_a_scenario_error(data):
    """Whatever a TOML or JSON file decodes to: a Scenario that `validate` accepts, or a ScenarioError with a
    message naming the source — never another exception."""
    try:
        scen = parse(data, "fuzz.json")
    except ScenarioError as exc:
        assert str(exc).startswith("fuzz.json: ")
        return
    assert validate(scen) is scen


@FUZZ
@given(text=st.text(max_size=300) | st.binary(max_size=300).map(lambda b: b.decode("latin-1")))
def test_any_file_text_gives_a_scenario_or_a_scenario_error(tmp_path_factory, text):
    folder = tmp_path_factory.mktemp("fuzz", numbered=True)
    for suffix in (".toml", ".json"):
        path = folder / f"f{suffix}"
        path.write_text(GOOD + text if suffix == ".toml" else text, encoding="utf-8", errors="surrogateescape")
        try:
            load(path)
        except ScenarioError as exc:
            assert str(exc).startswith(f"{path}: ")


def test_the_help_names_every_scenario_a_name_loads():
    """The shipped files by name, then the generated forms: `procedural:<family>` stands for its families."""
    text = names_help()
    shipped = sorted(p.stem for p in (Path(sim.__file__).parent / "scenarios").glob("*.toml"))
    assert text.startswith(f"a shipped scenario ({', '.join(shipped)}), random, procedural:<family> (")
    assert all(name.removeprefix("procedural:") in text for name in names())
