"""The OpenAI-compatible backend against a loopback server replaying chat-completion responses."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from oceanplan.config import LLMConfig, RemoteConfig
from oceanplan.llm.openai_backend import OpenAIPlanner
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.types import Observation, SceneDescription
from tests.replay_server import replay_server

RESPONSES = json.loads((Path(__file__).parent / "data" / "chat_responses.json").read_text())
KEY = "sk-test-SECRET-0123456789"
SCENE = SceneDescription((Observation("warship", "center-far", 0.9),))
PAPER_INIT = "(not (approached warship)) (detected warship) (not (reported warship))"


@pytest.fixture()
def server(monkeypatch):
    monkeypatch.setenv("NO_PROXY", "127.0.0.1")
    monkeypatch.setenv("OCEANPLAN_TEST_KEY", KEY)
    with replay_server(RESPONSES) as httpd:
        yield httpd


@pytest.fixture()
def make(server, auv_problem, knowledge, embedded):
    """A planner on the test server; returns it, its log lines and the backoff sleeps it asked for."""

    def build(*script, **overrides):
        server.script = list(script)
        logs, sleeps = [], []
        remote = RemoteConfig(
            base_url=f"http://127.0.0.1:{server.server_port}/v1",
            model="replay",
            api_key_env="OCEANPLAN_TEST_KEY",
            timeout_s=overrides.pop("timeout_s", 2.0),
            retries=2,
            backoff_s=0.25,
            reprompts=1,
        )
        config = LLMConfig(backend="openai", remote=remote, **overrides)
        planner = OpenAIPlanner(
            auv_problem, knowledge, config, log=logs.append, fallback=lambda: embedded, sleep=sleeps.append
        )
        return planner, logs, sleeps

    return build


def plan(planner):
    return planner.plan("Search the aborted warship", SCENE, SemanticMap())


@pytest.mark.parametrize("name", ["chatter_fenced", "bare_json", "thinking_then_json"])
def test_valid_answers_amid_chatter_are_used(make, server, name):
    planner, logs, sleeps = make(("answer", name))
    h = plan(planner)
    assert (h.backend, h.text, h.s_init, h.s_goal) == (
        "openai",
        "Directly survey the warship",
        PAPER_INIT,
        "(reported warship)",
    )
    assert len(server.requests) == 1 and sleeps == []
    request = server.requests[0]
    assert request["path"] == "/v1/chat/completions" and request["auth"] == f"Bearer {KEY}"
    messages = request["body"]["messages"]
    assert messages[0]["role"] == "system" and "(detected ?t - target)" in messages[0]["content"]
    assert "Directly survey the warship" in messages[2]["content"]  # the paper's query-response example
    assert "a warship center-far" in messages[-1]["content"]
    assert any(line.startswith("llm prompt") for line in logs) and any("llm response" in line for line in logs)
    assert not any(KEY in line for line in logs)


def test_invalid_answer_is_sent_back_with_the_error(make, server):
    planner, logs, _ = make(("answer", "unknown_predicate"), ("answer", "bare_json"))
    h = plan(planner)
    assert h.backend == "openai" and h.s_goal == "(reported warship)"
    second = server.requests[1]["body"]["messages"]
    assert second[-2]["role"] == "assistant" and "surveyed" in second[-2]["content"]
    assert "unknown predicate 'surveyed'" in second[-1]["content"]
    assert any("rejected answer 1" in line for line in logs)


def test_persistently_invalid_answers_fall_back_to_embedded(make, server):
    planner, logs, _ = make(("answer", "unknown_object"), ("answer", "prose_only"))
    h = plan(planner)
    assert len(server.requests) == 2  # one answer and one re-prompt (reprompts = 1)
    assert h.backend.startswith("embedded (fallback from openai: invalid answer")
    assert h.s_init == PAPER_INIT  # the embedded planner answered
    assert any("falling back" in line for line in logs)


def test_5xx_is_retried_with_exponential_backoff(make, server):
    planner, _, sleeps = make(("status", 503), ("status", 500), ("answer", "bare_json"))
    assert plan(planner).backend == "openai"
    assert sleeps == [0.25, 0.5] and len(server.requests) == 3


def test_timeout_is_retried(make, server):
    planner, logs, sleeps = make(("delay", 1.0, "bare_json"), ("answer", "bare_json"), timeout_s=0.3)
    assert plan(planner).backend == "openai"
    assert sleeps == [0.25] and any("APITimeoutError" in line for line in logs)


def test_server_that_keeps_failing_falls_back(make, server):
    planner, _, sleeps = make(("status", 500), ("status", 502), ("status", 500))
    h = plan(planner)
    assert h.backend == "embedded (fallback from openai: InternalServerError after 3 attempts)"
    assert sleeps == [0.25, 0.5]


@pytest.mark.parametrize("step", [("status", 400), ("raw", "<html>not json</html>")])
def test_client_errors_and_garbage_fall_back_without_retrying(make, server, step):
    planner, logs, sleeps = make(step)
    h = plan(planner)
    assert h.backend.startswith("embedded (fallback from openai") and sleeps == []
    assert len(server.requests) == 1 and not any(KEY in line for line in logs)


def test_chat_proposer_plans_are_judged_not_repaired(make, server, auv_problem):
    from oceanplan.llm.no_task_planner import ChatProposer, NoTaskPlanner

    planner, _, _ = make(
        ("answer", "bare_json"),
        ("answer", "plan_valid"),
        ("answer", "bare_json"),
        ("answer", "plan_paper_wrong"),
        ("answer", "bare_json"),
        ("answer", "plan_unknown_action"),
    )
    ablation = NoTaskPlanner(planner, auv_problem, ChatProposer(planner.chat, auv_problem))
    proposals = [plan(ablation).proposal for _ in range(3)]
    assert [p.valid for p in proposals] == [True, False, False]
    assert str(proposals[0]) == "[approach(warship), capture(warship), report(warship)]"
    assert proposals[1].reason == "inapplicable action navigate(ecomapper, front)"
    assert proposals[2].reason.startswith("unusable answer: proposed plan: unknown action 'survey(warship)'")
    prompt = server.requests[1]["body"]["messages"][0]["content"]
    assert "approach(t - target)" in prompt and "precondition" not in prompt and "Directly survey" in prompt
