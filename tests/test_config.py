"""The TOML configuration: defaults, overrides, and clear rejections."""

from __future__ import annotations

import pytest

from oceanplan.config import Config, RemoteConfig, load_config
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
