"""The TOML configuration: defaults, overrides, and clear rejections."""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from typing import get_type_hints

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oceanplan.config import (
    Config,
    MissionConfig,
    Range,
    RemoteConfig,
    _check_value,
    _section,
    at_least,
    check_config,
    load_config,
)
from oceanplan.errors import InputError


def write(tmp_path, text):
    path = tmp_path / "oceanplan.toml"
    path.write_text(text)
    return path


def test_defaults_and_override(tmp_path):
    assert load_config(None) == Config()
    config = load_config(write(tmp_path, '[planner]\nengine = "fast-downward"\nhtn = true\n'))
    assert (config.planner.engine, config.planner.htn) == ("fast-downward", True)
    assert config.digest() != Config().digest()


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ('[planner]\nengin = "pyperplan"\n', "unknown key 'engin'; expected one of: engine, htn, domain"),
        ("[planer]\n", "unknown key 'planer'; expected one of: planner"),
        ('[search]\nprior = "flat"\n', "[search]: prior = 'flat' is not one of: knowledge, uniform"),
        ('[vlm]\nbase_url = "http://x/v1"\n', "[vlm]: key 'base_url' has moved to the [vlm.remote] table"),
        ("[llm]\nremote = 3\n", "[llm.remote]: expected a table of keys, got 3"),
        ("[vlm.remote]\nretries = 1.5\n", "[vlm.remote]: retries must be a int, got 1.5"),
        ('[planner]\nhtn = "yes"\n', "htn must be a bool, got 'yes'"),
        ("planner = 3\n", "expected a table of keys, got 3"),
        ("[planner\n", "not valid TOML"),
    ],
)
def test_bad_config_is_rejected_with_its_location(tmp_path, text, fragment):
    path = write(tmp_path, text)
    with pytest.raises(InputError) as err:
        load_config(path)
    assert fragment in str(err.value)
    assert str(path) in str(err.value)


def test_a_remote_table_starts_from_its_section_defaults(tmp_path):
    config = load_config(write(tmp_path, '[vlm.remote]\nbase_url = "http://127.0.0.1:8001/v1"\n'))
    assert config.vlm.remote == RemoteConfig(base_url="http://127.0.0.1:8001/v1", reprompts=1)
    assert config.llm.remote == RemoteConfig() and Config().vlm.remote.reprompts == 1


def test_names_are_left_to_the_registries(tmp_path):
    """The sections know no registry: a backend, engine or strategy name is checked when a command starts."""
    config = load_config(write(tmp_path, '[planner]\nengine = "lama"\n[llm]\nbackend = "gpt"\n'))
    assert (config.planner.engine, config.llm.backend) == ("lama", "gpt")


def _keys(section: object = Config(), name: str = ""):
    """(section name, field, type, value) of every key of the defaults, tables' keys included."""
    hints = get_type_hints(type(section))
    for spec in dataclasses.fields(section):
        value, kind = getattr(section, spec.name), hints[spec.name]
        if dataclasses.is_dataclass(kind):
            yield from _keys(value, f"{name}.{spec.name}" if name else spec.name)
        else:
            yield name, spec, kind, value


KEYS = list(_keys())
FLOATS = [(section, spec.name) for section, spec, kind, _ in KEYS if kind is float]


def test_every_number_key_declares_its_range():
    assert len(KEYS) > 50 and len(FLOATS) > 25
    assert [
        f"[{s}] {spec.name}" for s, spec, kind, _ in KEYS if kind in (int, float) and "range" not in spec.metadata
    ] == []


@pytest.mark.parametrize(("section", "spec", "kind", "value"), KEYS, ids=[f"{k[0]}.{k[1].name}" for k in KEYS])
def test_the_defaults_pass_their_own_checks(section, spec, kind, value):
    assert _check_value(f"[{section}]", spec.name, value, kind, spec) == value


def test_the_defaults_written_out_load_back(tmp_path):
    tables: dict[str, list[str]] = {}
    for section, spec, _, value in KEYS:
        tables.setdefault(section, []).append(f"{spec.name} = {json.dumps(value)}")
    text = "".join(f"[{section}]\n" + "\n".join(lines) + "\n" for section, lines in tables.items())
    assert load_config(write(tmp_path, text)) == Config()


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("[motion]\nsense_views = 0\n", "[motion]: sense_views must be an integer >= 1, got 0"),
        ("[motion]\ndetect_size = -5\n", "[motion]: detect_size must be an integer >= 1, got -5"),
        ("[motion]\ndr_step_s = 0\n", "[motion]: dr_step_s must be a finite number > 0, got 0.0"),
        (
            "[motion]\nseabed_pitch_deg = 10\n",
            "[motion]: seabed_pitch_deg must be a finite number in [-90, 0], got 10.0",
        ),
        ("[motion]\nphotos = 0\n", "[motion]: photos must be an integer >= 1, got 0"),
        ("[mission]\nmax_sim_time_s = nan\n", "[mission]: max_sim_time_s must be a finite number > 0, got nan"),
        ("[mission]\nmax_phases = -1\n", "[mission]: max_phases must be an integer >= 1, got -1"),
        ("[mission]\ntorch_threads = -1\n", "[mission]: torch_threads must be an integer in [0, 1024], got -1"),
        ("[mission]\nvideo_frames = -1\n", "[mission]: video_frames must be an integer >= 0, got -1"),
        ('[mission]\nvideo = "avi"\n', "[mission]: video = 'avi' is not one of: mp4, webm, gif"),
        ("[llm]\nthreads = -2\n", "[llm]: threads must be an integer in [0, 1024], got -2"),
        ("[llm]\nseed = -1\n", "[llm]: seed must be an integer in [0, 4294967295], got -1"),
        ("[llm]\nseed = 4294967296\n", "[llm]: seed must be an integer in [0, 4294967295], got 4294967296"),
        ("[llm]\nground_threshold = 1.5\n", "[llm]: ground_threshold must be a finite number in [-1, 1], got 1.5"),
        ("[llm]\nground_margin = -0.1\n", "[llm]: ground_margin must be a finite number in [0, 1], got -0.1"),
        ("[llm]\ntemperature = 0\n", "[llm]: temperature must be a finite number > 0, got 0.0"),
        ("[llm.remote]\ntimeout_s = -1\n", "[llm.remote]: timeout_s must be a finite number > 0, got -1.0"),
        ("[vlm.remote]\nretries = -1\n", "[vlm.remote]: retries must be an integer >= 0, got -1"),
        ("[llm.remote]\ndeadline_s = 0\n", "[llm.remote]: deadline_s must be a finite number > 0, got 0.0"),
        ("[vlm.remote]\nbudget_s = inf\n", "[vlm.remote]: budget_s must be a finite number > 0, got inf"),
        ("[llm.remote]\nmax_reply_bytes = 0\n", "[llm.remote]: max_reply_bytes must be an integer >= 1, got 0"),
        ("[vlm.remote]\nmax_failures = 0\n", "[vlm.remote]: max_failures must be an integer >= 1, got 0"),
        ("[vlm]\nfov_deg = 180\n", "[vlm]: fov_deg must be a finite number in (0, 180), got 180.0"),
        ("[vlm]\nmin_area = 2\n", "[vlm]: min_area must be a finite number in [0, 1], got 2.0"),
        ("[vlm]\nimage_size = 0\n", "[vlm]: image_size must be an integer >= 1, got 0"),
        ("[replan]\nspeed_drop_ratio = 1\n", "[replan]: speed_drop_ratio must be a finite number in (0, 1), got 1.0"),
        ("[replan]\nobstacle_range_m = -1\n", "[replan]: obstacle_range_m must be a finite number >= 0, got -1.0"),
        ("[replan]\nimpact_decel_mps2 = 0\n", "[replan]: impact_decel_mps2 must be a finite number > 0, got 0.0"),
        ("[search]\npd = 1\n", "[search]: pd must be a finite number in (0, 1), got 1.0"),
        ("[search]\nsonar_pd = 0\n", "[search]: sonar_pd must be a finite number in (0, 1), got 0.0"),
        (
            "[search]\ncontact_false_rate = 1.5\n",
            "[search]: contact_false_rate must be a finite number in (0, 1), got 1.5",
        ),
        ("[search]\ncontact_m = 0\n", "[search]: contact_m must be a finite number > 0, got 0.0"),
        ("[search]\nswitch_ratio = 0.5\n", "[search]: switch_ratio must be a finite number >= 1, got 0.5"),
        ("[search]\ncandidates = 0\n", "[search]: candidates must be an integer >= 1, got 0"),
        ("[search]\nbox_m = -10\n", "[search]: box_m must be a finite number >= 0, got -10.0"),
        ('[search]\nmultibeam = "on"\n', "[search]: multibeam must be a bool, got 'on'"),
    ],
)
def test_a_value_out_of_its_range_is_refused(tmp_path, text, fragment):
    path = write(tmp_path, text)
    with pytest.raises(InputError) as err:
        load_config(path)
    assert str(err.value) == f"{path} {fragment}"


@pytest.mark.parametrize("text", ["nan", "inf", "-inf", "+inf"])
@pytest.mark.parametrize(("section", "key"), FLOATS, ids=[f"{s}.{k}" for s, k in FLOATS])
def test_nan_and_infinity_are_refused_for_every_float_key(tmp_path, section, key, text):
    path = write(tmp_path, f"[{section}]\n{key} = {text}\n")
    with pytest.raises(InputError, match=rf"\[{section}\]: {key} must be a finite number.*, got -?(nan|inf)$"):
        load_config(path)


def test_the_ends_of_a_range_are_kept_as_declared(tmp_path):
    text = (
        "[mission]\nvideo_frames = 0\ntorch_threads = 0\n[llm]\nthreads = 0\nseed = 4294967295\n"
        "[search]\nbox_m = 0\nswitch_ratio = 1\n[vlm]\nmin_area = 0\nmin_confidence = 1\n"
        "[motion]\nseabed_pitch_deg = -90\n"
    )
    config = load_config(write(tmp_path, text))
    assert (config.mission.video_frames, config.llm.seed, config.search.switch_ratio) == (0, 4294967295, 1.0)
    assert config.motion.seabed_pitch_deg == -90.0 and isinstance(config.search.box_m, float)


@dataclass(frozen=True)
class Listed:
    sizes: tuple[int, ...] = field(default=(8,), metadata=at_least(1))


@pytest.mark.parametrize(
    ("value", "fragment"),
    [
        ([3, "a"], "sizes[1] must be a int, got 'a'"),
        ([3, 0], "sizes[1] must be an integer >= 1, got 0"),
        ("3", "sizes must be a list, got '3'"),
    ],
)
def test_the_elements_of_a_list_key_are_checked(value, fragment):
    assert _section(Listed(), {"sizes": [3, 4]}, "c.toml", "x") == Listed(sizes=(3, 4))
    with pytest.raises(InputError) as err:
        _section(Listed(), {"sizes": value}, "c.toml", "x")
    assert str(err.value) == f"c.toml [x]: {fragment}"


def test_ranges_read_as_the_messages_say():
    assert [str(Range(**k)) for k in ({"lo": 1}, {"lo": 0.0, "open_lo": True}, {"hi": 2.5, "open_hi": True})] == [
        ">= 1",
        "> 0",
        "< 2.5",
    ]
    assert 0.5 in Range(0.0, 1.0, True, True) and 1.0 not in Range(0.0, 1.0, True, True) and 1.0 in Range(0.0, 1.0)


def test_a_config_built_in_code_is_checked_as_a_file_is():
    swapped = dataclasses.replace(Config(), mission=MissionConfig(max_phases=2, video_frames=0))
    assert check_config(Config()) == Config() and check_config(swapped) == swapped
    nan = dataclasses.replace(Config(), mission=MissionConfig(max_sim_time_s=float("nan")))
    with pytest.raises(InputError, match=r"runner \[mission\]: max_sim_time_s must be a finite number"):
        check_config(nan, "runner")


@pytest.mark.parametrize(
    ("content", "fragment"),
    [
        (bytes(range(256)), "not UTF-8 text (byte 128); expected a TOML config file"),
        (b"\x89PNG\r\n\x1a\n" + bytes(64), "not UTF-8 text"),
        (b"a = " + b"[" * 100_000, "not valid TOML: nested too deeply"),
        (b"x" * 1_000_001, "larger than 1000000 bytes"),
        (b"[llm]\nthreads = 9223372036854775807\n", "threads must be an integer in [0, 1024]"),
        (b"[mission]\nmax_sim_time_s = nan\n", "max_sim_time_s must be a finite number"),
    ],
    ids=["binary", "png", "deep", "huge", "int too big", "nan"],
)
def test_a_malformed_config_file_is_an_input_error_naming_it(tmp_path, content, fragment):
    path = tmp_path / "c.toml"
    path.write_bytes(content)
    with pytest.raises(InputError) as err:
        load_config(path)
    assert str(err.value).startswith(f"{path}") and fragment in str(err.value) and len(str(err.value)) < 500


def test_a_folder_is_not_a_config(tmp_path):
    with pytest.raises(InputError, match="is a folder; expected a TOML config file"):
        load_config(tmp_path)


def _toml(value) -> str:
    """A TOML literal of a value the strategies draw (tomllib reads, the standard library does not write)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return (
            "nan" if value != value else "inf" if value == math.inf else "-inf" if value == -math.inf else repr(value)
        )
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(map(_toml, value)) + "]"
    return "{" + ", ".join(f"{json.dumps(k)} = {_toml(v)}" for k, v in value.items()) + "}"


def _fields(cls) -> list[str]:
    return [f.name for f in dataclasses.fields(cls)]


TOML_SECTIONS = {f.name: _fields(get_type_hints(Config)[f.name]) for f in dataclasses.fields(Config)}
TOML_KEYS = sorted({key for keys in TOML_SECTIONS.values() for key in keys} | {"remote", "nope"})
TOML_SCALARS = (
    st.booleans()
    | st.integers(-(2**63), 2**63 - 1)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.sampled_from(["embedded", "openai", "pyperplan", "learnt", "rules", "belief", "scripted", ""])
    | st.text(max_size=8)
)
TOML_VALUES = st.recursive(
    TOML_SCALARS,
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.sampled_from(TOML_KEYS), inner, max_size=3),
    max_leaves=8,
)
TOML_TABLES = st.dictionaries(
    st.sampled_from([*TOML_SECTIONS, "nope"]),
    st.dictionaries(st.sampled_from(TOML_KEYS), TOML_VALUES, max_size=4),
    max_size=4,
)
FUZZ = settings(max_examples=150, deadline=5000, suppress_health_check=[HealthCheck.too_slow])


def _loaded_or_named(path) -> None:
    try:
        config = load_config(path)
    except InputError as exc:
        assert str(exc).startswith(str(path))
        return
    assert check_config(config) == config  # what loads passes the same checks when built in code


@FUZZ
@given(tables=TOML_TABLES)
def test_any_config_of_known_shape_loads_checked_or_names_the_file(tmp_path_factory, tables):
    path = tmp_path_factory.mktemp("fuzz") / "c.toml"
    path.write_text(
        "".join(
            f"[{name}]\n" + "".join(f"{k} = {_toml(v)}\n" for k, v in keys.items()) for name, keys in tables.items()
        )
    )
    _loaded_or_named(path)


@FUZZ
@given(text=st.text(max_size=300) | st.binary(max_size=300).map(lambda b: b.decode("latin-1")))
def test_any_config_text_loads_checked_or_names_the_file(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("fuzz") / "c.toml"
    path.write_text(text, encoding="utf-8")
    _loaded_or_named(path)
