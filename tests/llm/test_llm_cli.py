"""`python -m oceanplan.llm ground ...`, run in-process so the model loads once."""

from __future__ import annotations

import json

import pytest

from oceanplan.llm.__main__ import main
from tests.hostile_server import hostile_server


def test_mission1_phase5_text_and_json(capsys):
    assert main(["ground", "Search the aborted warship", "--seen", "warship center-far"]) == 0
    out = capsys.readouterr().out
    assert "heuristic: Directly survey the warship\ntarget: warship\n" in out
    assert "s_init = (not (approached warship)) (detected warship) (not (reported warship))" in out
    assert (
        main(
            [
                "ground",
                "look for coral",
                "--landscape",
                "bright plain left",
                "--landscape",
                "dark rocky hill right",
                "--explored",
                "front",
                "--json",
            ]
        )
        == 0
    )
    data = json.loads(capsys.readouterr().out)
    assert data["target"] == "coral_reef" and data["s_goal"] == "(explored left) (detected coral_reef)"
    assert data["s_init"].endswith("(explored front)")
    assert data["heuristic"].startswith("Search the bright plain on the left")


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["ground", "find the submarine"], "cannot ground the command 'find the submarine'"),
        (["ground", "  "], "the command is empty"),
        (["ground", "survey the wreck", "--seen", "warship sideways"], "unknown position 'sideways'"),
        (["ground", "survey the wreck", "--seen", "whale close"], "unknown object 'whale'"),
        (["ground", "survey the wreck", "--landscape", "plain"], "expected 'KIND AREA'"),
        (["ground", "survey the wreck", "--explored", "up"], "unknown area 'up'"),
        (["ground", "survey the wreck", "--backend", "gpt"], "unknown LLM backend 'gpt'"),
    ],
)
def test_bad_input_exits_2_with_a_message(capsys, argv, fragment):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert fragment in err and "Traceback" not in err


def test_bad_config_exits_2(tmp_path, capsys):
    path = tmp_path / "c.toml"
    path.write_text('[llm]\nbackend = "gpt"\n')
    assert main(["ground", "survey the wreck", "--config", str(path)]) == 2
    assert f"{path} [llm]: unknown LLM backend 'gpt'; expected one of: embedded, openai" in capsys.readouterr().err


def test_no_task_planner_backend_prints_its_proposal(capsys):
    assert (
        main(["ground", "Search the aborted warship", "--seen", "warship center-far", "--backend", "no-task-planner"])
        == 0
    )
    assert "proposed plan (no task planner, by the embedded sampler): [" in capsys.readouterr().out


def test_openai_backend_without_a_server_falls_back_and_logs(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("OCEANPLAN_CLI_KEY", "sk-cli-SECRET")
    config = tmp_path / "c.toml"
    config.write_text(
        '[llm]\nbackend = "openai"\n[llm.remote]\nbase_url = "http://127.0.0.1:9/v1"\n'
        'api_key_env = "OCEANPLAN_CLI_KEY"\nretries = 0\ntimeout_s = 2\n'
    )
    log = tmp_path / "llm.log"
    assert (
        main(
            [
                "ground",
                "survey the wreck",
                "--seen",
                "warship center-far",
                "--config",
                str(config),
                "--log",
                str(log),
                "--json",
            ]
        )
        == 0
    )
    data = json.loads(capsys.readouterr().out)
    assert data["backend"].startswith("embedded (fallback from openai: APIConnectionError")
    text = log.read_text()
    assert "llm prompt to http://127.0.0.1:9/v1" in text and "falling back" in text and "sk-cli-SECRET" not in text


def test_no_task_planner_on_an_openai_config_asks_the_chat_model_and_says_who_proposed(tmp_path, capsys):
    config = tmp_path / "c.toml"
    config.write_text('[llm]\nbackend = "openai"\n[llm.remote]\nbase_url = "http://127.0.0.1:9/v1"\nretries = 0\n')
    argv = ["ground", "survey the wreck", "--seen", "warship center-far", "--backend", "no-task-planner"]
    assert main([*argv, "--config", str(config), "--log", str(tmp_path / "llm.log")]) == 0
    out = capsys.readouterr().out
    assert "proposed plan (no task planner, by the embedded sampler (fallback from openai: APIConnectionError" in out
    assert "You order the actions" in (tmp_path / "llm.log").read_text()  # the chat model was asked


def test_a_server_echoing_the_authorization_header_never_gets_the_key_printed(tmp_path, capfd, monkeypatch):
    monkeypatch.setenv("NO_PROXY", "127.0.0.1")
    monkeypatch.setenv("OCEANPLAN_CLI_KEY", "sk-cli-ECHOED-0123456789")
    log = tmp_path / "llm.log"
    with hostile_server("echo") as server:
        config = tmp_path / "c.toml"
        config.write_text(
            f'[llm]\nbackend = "openai"\n[llm.remote]\nbase_url = "{server.url}"\napi_key_env = "OCEANPLAN_CLI_KEY"\n'
        )
        argv = ["ground", "survey the wreck", "--seen", "warship center-far", "--config", str(config)]
        assert main([*argv, "--log", str(log)]) == 0
        assert main([*argv, "--json"]) == 0
        assert [r["auth"] for r in server.requests] == ["Bearer sk-cli-ECHOED-0123456789"] * 2  # echoed twice
    out, err = capfd.readouterr()
    assert "backend: embedded (fallback from openai: AuthenticationError: Error code: 401 - " in out
    assert "Incorrect API key provided: Bearer ***" in out and "Bearer ***" in log.read_text()
    assert "ECHOED" not in out + err + log.read_text()


@pytest.mark.parametrize("config", ["binary", "folder"])
def test_a_binary_or_folder_config_is_one_line_and_exit_2(tmp_path, capsys, config):
    path = tmp_path / "c.toml"
    if config == "folder":
        path.mkdir()
    else:
        path.write_bytes(bytes(range(256)))
    assert main(["ground", "survey the wreck", "--config", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: {path}: ") and err.count("\n") == 1 and "expected a TOML config file" in err


def test_an_internal_error_is_exit_3_and_debug_shows_the_traceback(capsys, monkeypatch):
    import oceanplan.llm.__main__ as llm_main

    def broken(args, closing):
        raise RuntimeError("planner broke")

    monkeypatch.setattr(llm_main, "run", broken)
    assert main(["ground", "survey the wreck"]) == 3
    assert (
        capsys.readouterr().err == "internal error: RuntimeError: planner broke; rerun with --debug for the traceback\n"
    )
    assert main(["ground", "survey the wreck", "--debug"]) == 3
    assert "Traceback (most recent call last)" in capsys.readouterr().err
