"""The TOML configuration: defaults, overrides, and clear rejections."""

from __future__ import annotations

import pytest

from oceanplan.config import Config, load_config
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


@pytest.mark.parametrize(("text", "fragment"), [
    ('[planner]\nengin = "pyperplan"\n', "unknown key 'engin'; expected one of: engine, htn, domain"),
    ('[planer]\n', "unknown key 'planer'; expected one of: planner"),
    ('[planner]\nengine = "lama"\n', "engine = 'lama' is not one of: pyperplan"),
    ('[planner]\nhtn = "yes"\n', "htn must be a bool, got 'yes'"),
    ('planner = 3\n', "expected a table of keys, got 3"),
    ('[planner\n', "not valid TOML"),
])
def test_bad_config_is_rejected_with_its_location(tmp_path, text, fragment):
    path = write(tmp_path, text)
    with pytest.raises(InputError) as err:
        load_config(path)
    assert fragment in str(err.value)
    assert str(path) in str(err.value)
