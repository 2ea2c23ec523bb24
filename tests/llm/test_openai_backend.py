"""The OpenAI-compatible backend against a loopback server replaying chat-completion responses."""

from __future__ import annotations

import dataclasses
import json
import time
from pathlib import Path

import pytest

from oceanplan.config import LLMConfig, RemoteConfig
from oceanplan.llm import prompts
from oceanplan.llm.openai_backend import OpenAIPlanner
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.types import Observation, SceneDescription
from tests.hostile_server import hostile_server
from tests.replay_server import replay_server

RESPONSES = json.loads((Path(__file__).parent / "data" / "chat_responses.json").read_text())
KEY = "sk-test-SECRET-0123456789"
SCENE = SceneDescription((Observation("warship", "center-far", 0.9),))
PAPER_INIT = "(not (approached warship)) (detected warship) (not (reported warship))"
REMOTE_KEYS = {f.name for f in dataclasses.fields(RemoteConfig)}


@pytest.fixture()
def server(monkeypatch):
    monkeypatch.setenv("NO_PROXY", "127.0.0.1")
    monkeypatch.setenv("OCEANPLAN_TEST_KEY", KEY)
    with replay_server(RESPONSES) as httpd:
        yield httpd


@pytest.fixture()
def make(server, auv_problem, knowledge, embedded):
    """A planner on the test server; returns it, its log lines and the backoff sleeps it asked for."""

    def build(*script, url=None, **overrides):
        """`url` (another server) instead of the replay server; overrides of RemoteConfig's keys go to it."""
        server.script = list(script)
        logs, sleeps = [], []
        settings = {
            "base_url": url or f"http://127.0.0.1:{server.server_port}/v1",
            "model": "replay",
            "api_key_env": "OCEANPLAN_TEST_KEY",
            "timeout_s": 2.0,
            "retries": 2,
            "backoff_s": 0.25,
            "reprompts": 1,
        }
        settings.update({k: overrides.pop(k) for k in list(overrides) if k in REMOTE_KEYS})
        config = LLMConfig(backend="openai", remote=RemoteConfig(**settings), **overrides)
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
    assert messages[2]["content"] == prompts.EXAMPLES[0].answer  # the made-up query-response examples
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


def test_a_hung_server_costs_a_budget_per_phase_until_the_breaker_opens(make):
    with hostile_server("hang") as hung:
        planner, logs, _ = make(url=hung.url, deadline_s=0.3, budget_s=0.5, retries=3, backoff_s=0.0, max_failures=2)
        times, backends = [], []
        for _ in range(4):
            start = time.monotonic()
            backends.append(plan(planner).backend)
            times.append(time.monotonic() - start)
        assert len(hung.requests) == 4  # two attempts in each of the first two phases, none after
    assert all(0.5 <= t < 0.9 for t in times[:2]) and all(t < 0.3 for t in times[2:])
    assert backends[0] == "embedded (fallback from openai: DeadlineExceeded after 2 attempts, the 0.5 s budget spent)"
    assert (
        backends[2]
        == backends[3]
        == (
            "embedded (openai distrusted after 2 failures in a row, the last: "
            "DeadlineExceeded after 2 attempts, the 0.5 s budget spent)"
        )
    )
    assert sum("circuit breaker open" in line for line in logs) == 1
    assert dataclasses.asdict(planner.breaker.state()) == {
        "failures": 2,
        "breaker_open": True,
        "reason": "DeadlineExceeded after 2 attempts, the 0.5 s budget spent",
    }


def test_well_formed_answers_whose_plans_are_blocked_are_distrusted(make, server):
    planner, logs, _ = make(*[("answer", "bare_json")] * 4, max_failures=2)
    for _ in range(2):
        assert plan(planner).backend == "openai"
        planner.report_failure("its plan was blocked: capture(warship): (approached warship) does not hold")
    h = plan(planner)
    assert h.backend.startswith("embedded (openai distrusted after 2 failures in a row, the last: its heuristic failed")
    assert h.s_init == PAPER_INIT and len(server.requests) == 2  # the embedded planner answered, unasked
    planner.report_failure("blocked again")  # the embedded heuristic's failure is not the model's
    assert planner.breaker.state().failures == 2
    assert sum("llm answer failed in the mission" in line for line in logs) == 2


def test_an_unblocked_phase_resets_the_count_and_every_kind_of_failure_counts(make, server):
    planner, _, _ = make(
        ("answer", "bare_json"),
        ("answer", "bare_json"),  # this phase goes by unblocked
        ("answer", "bare_json"),
        ("status", 400),
        ("answer", "unknown_object"),
        ("answer", "prose_only"),
        max_failures=3,
    )
    plan(planner)
    planner.report_failure("blocked")
    plan(planner)
    plan(planner)
    planner.report_failure("blocked")  # 1 in a row: the phase before went by unblocked
    assert plan(planner).backend.startswith("embedded (fallback from openai: BadRequestError")  # 2 in a row
    assert not planner.breaker.open
    assert plan(planner).backend.startswith("embedded (fallback from openai: invalid answer")  # 3 in a row
    assert planner.breaker.open and planner.breaker.state().failures == 4
    assert plan(planner).backend.startswith("embedded (openai distrusted") and len(server.requests) == 6
