"""The [llm] section of the TOML configuration and its [llm.remote] table."""

from __future__ import annotations

import pytest

from oceanplan.config import LLMConfig, RemoteConfig, load_config
from oceanplan.errors import InputError


def test_llm_section_is_read_and_checked(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text(
        '[llm]\nbackend = "openai"\nground_threshold = 1\n'
        '[llm.remote]\nbase_url = "http://127.0.0.1:11434/v1"\nretries = 1\n'
    )
    llm = load_config(path).llm
    assert (llm.backend, llm.ground_threshold) == ("openai", 1.0)
    assert llm.remote == RemoteConfig(base_url="http://127.0.0.1:11434/v1", retries=1)
    assert load_config(None).llm == LLMConfig()
    path.write_text('[llm]\napi_key = "sk-123"\n')
    with pytest.raises(InputError, match="unknown key 'api_key'; expected one of: backend"):
        load_config(path)
    path.write_text('[llm.remote]\napi_key = "sk-123"\n')
    with pytest.raises(InputError, match=r"c.toml \[llm.remote\]: unknown key 'api_key'; expected one of: base_url"):
        load_config(path)


@pytest.mark.parametrize("key", ["base_url", "model", "api_key_env", "timeout_s", "retries", "backoff_s", "reprompts"])
def test_a_remote_key_left_in_the_section_says_where_it_moved(tmp_path, key):
    path = tmp_path / "c.toml"
    path.write_text(f'[llm]\nbackend = "openai"\n{key} = 1\n')
    with pytest.raises(InputError, match=rf"c.toml \[llm\]: key '{key}' has moved to the \[llm.remote\] table"):
        load_config(path)


def test_proposer_is_one_of_the_known(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('[llm]\nproposer = "gpt"\n')
    with pytest.raises(InputError, match="proposer = 'gpt' is not one of: embedded, openai"):
        load_config(path)


def test_an_openai_configs_no_task_planner_ablation_keeps_its_chat_model():
    """`with_backend` is how an ablation or `--backend` replaces the configured backend."""
    openai = LLMConfig(backend="openai", seed=3)
    ablation = openai.with_backend("no-task-planner")
    assert (ablation.backend, ablation.proposer, ablation.seed, ablation.remote) == (
        "no-task-planner",
        "openai",
        3,
        openai.remote,
    )
    assert LLMConfig().with_backend("no-task-planner").proposer == "embedded"
    assert openai.with_backend("no-llm").proposer == "embedded"
