"""The [llm] section of the TOML configuration."""

from __future__ import annotations

import pytest

from oceanplan.config import LLMConfig, load_config
from oceanplan.errors import InputError


def test_llm_section_is_read_and_checked(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('[llm]\nbackend = "openai"\nbase_url = "http://127.0.0.1:11434/v1"\nretries = 1\n'
                    'ground_threshold = 1\n')
    llm = load_config(path).llm
    assert (llm.backend, llm.base_url, llm.retries, llm.ground_threshold) == ("openai", "http://127.0.0.1:11434/v1",
                                                                            1, 1.0)
    assert load_config(None).llm == LLMConfig()
    path.write_text('[llm]\napi_key = "sk-123"\n')
    with pytest.raises(InputError, match="unknown key 'api_key'; expected one of: backend"):
        load_config(path)


def test_proposer_is_one_of_the_known(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('[llm]\nproposer = "gpt"\n')
    with pytest.raises(InputError, match="proposer = 'gpt' is not one of: embedded, openai"):
        load_config(path)
