"""The OpenAI-compatible vision backend against a loopback server replaying chat-completion responses."""

from __future__ import annotations

import dataclasses
import json
import time
from pathlib import Path

import numpy as np
import pytest

from oceanplan import chat
from oceanplan.config import VLMConfig
from oceanplan.errors import InputError
from oceanplan.perception.backends import make_perception
from oceanplan.perception.vision_prompt import parse_answer, reference_examples
from tests.hostile_server import hostile_server

RESPONSES = json.loads((Path(__file__).parent / "data" / "vision_responses.json").read_text())
KEY = "sk-test-VISION-0123456789"
FRAME = np.full((64, 64, 3), (20, 90, 110), np.uint8)


@pytest.fixture()
def make(vision_server, monkeypatch, embedded):
    """A backend on the test server; returns it, its log lines and the backoff sleeps it asked for."""
    monkeypatch.setenv("OCEANPLAN_VISION_KEY", KEY)

    def build(*script, **overrides):
        vision_server.script = list(script)
        logs, sleeps = [], []
        settings = {
            "base_url": f"http://127.0.0.1:{vision_server.server_port}/v1",
            "model": "vision-test",
            "api_key_env": "OCEANPLAN_VISION_KEY",
            "timeout_s": 2.0,
            "backoff_s": 0.01,
            **overrides,
        }
        config = VLMConfig(backend="openai", remote=dataclasses.replace(VLMConfig().remote, **settings))
        backend = make_perception(config, log=logs.append)
        backend.chat._sleep = sleeps.append
        backend._fallback_factory = lambda: embedded
        return backend, logs, sleeps

    return build


def test_valid_answer_becomes_the_scene(make, vision_server):
    backend, logs, _ = make(("answer", RESPONSES["valid"]))
    scene = backend.describe(FRAME, heading_deg=90.0)
    assert [(o.label, o.position, o.confidence) for o in scene.objects] == [
        ("warship", "center-far", 0.9),
        ("glider", "right-far", 0.7),
    ]
    assert [d.text for d in scene.landscapes] == [
        "a dark rocky hill on the left",
        "a dark rocky hill ahead",
        "a bright plain on the right",
    ]
    assert scene.heading_deg == 90.0 and backend.last_source.startswith("openai")
    request = vision_server.requests[0]
    assert request["path"] == "/v1/chat/completions" and request["auth"] == f"Bearer {KEY}"
    images = [
        part
        for m in request["body"]["messages"]
        if isinstance(m["content"], list)
        for part in m["content"]
        if part["type"] == "image_url"
    ]
    assert len(images) == len(reference_examples(backend.refs)) + 1  # the references, then the frame
    assert all(p["image_url"]["url"].startswith("data:image/png;base64,") for p in images)
    answers = [json.loads(m["content"]) for m in request["body"]["messages"] if m["role"] == "assistant"]
    assert {a["objects"][0]["label"] for a in answers} == {"coral reef", "glider", "warship"}
    assert {a["objects"][0]["position"] for a in answers} >= {"close"}
    assert all(KEY not in line for line in logs) and all("base64" not in line for line in logs)


def test_a_seabed_frame_goes_with_the_frame_and_to_the_fallback(make, vision_server, embedded):
    seabed = np.full((64, 64, 3), (120, 110, 80), np.uint8)
    backend, _, _ = make(("answer", RESPONSES["valid"]))
    backend.describe(FRAME, heading_deg=90.0, seabed=seabed)
    question = vision_server.requests[0]["body"]["messages"][-1]["content"]
    assert [part["type"] for part in question] == ["text", "image_url", "image_url"]
    assert "looking down at the seabed" in question[0]["text"]
    backend, _, _ = make(("status", 500), ("status", 500), retries=1)
    assert backend.describe(FRAME, 90.0, seabed) == embedded.describe(FRAME, 90.0, seabed)
    assert embedded.describe(FRAME, 90.0, seabed).landscapes != embedded.describe(FRAME, 90.0).landscapes


def test_chatter_code_fences_and_case_are_tolerated(make):
    backend, _, _ = make(("answer", RESPONSES["chatty_fenced"]))
    scene = backend.describe(FRAME)
    assert [(o.label, o.position) for o in scene.objects] == [("warship", "center-far")]
    assert [d.kind for d in scene.landscapes] == ["dark rocky hill"]


def test_an_empty_answer_is_valid(make):
    backend, _, _ = make(("answer", RESPONSES["nothing"]))
    assert backend.detect(FRAME) == ()


@pytest.mark.parametrize(
    ("name", "token"),
    [
        ("unknown_label", "submarine"),
        ("unknown_position", "upper-left"),
        ("bad_confidence", "7"),
        ("unknown_landscape", "volcano"),
        ("truncated", "malformed JSON"),
        ("prose", "no JSON object"),
    ],
)
def test_every_invalid_answer_names_its_bad_token(name, token):
    with pytest.raises(InputError, match=token):
        parse_answer(RESPONSES[name])


def test_an_invalid_answer_is_sent_back_with_the_error_then_accepted(make, vision_server):
    backend, logs, _ = make(("answer", RESPONSES["unknown_label"]), ("answer", RESPONSES["valid"]))
    scene = backend.describe(FRAME)
    assert [o.label for o in scene.objects] == ["warship", "glider"]
    assert backend.last_source.endswith("attempt 2")
    correction = vision_server.requests[1]["body"]["messages"][-1]["content"]
    assert "submarine" in correction and any("rejected answer 1" in line for line in logs)


def test_repeated_invalid_answers_fall_back_to_the_embedded_backend(make, embedded):
    backend, logs, _ = make(("answer", RESPONSES["prose"]), ("answer", RESPONSES["truncated"]), reprompts=1)
    assert backend.describe(FRAME) == embedded.describe(FRAME)
    assert backend.last_source.startswith("embedded (fallback from openai: invalid answer")
    assert any("falling back" in line for line in logs)


def test_5xx_is_retried_with_exponential_backoff(make):
    backend, _, sleeps = make(("status", 500), ("status", 503), ("answer", RESPONSES["valid"]), retries=3)
    assert len(backend.describe(FRAME).objects) == 2
    assert sleeps == [0.01, 0.02]


def test_timeouts_are_retried(make):
    backend, _, sleeps = make(("delay", 1.0, RESPONSES["valid"]), ("answer", RESPONSES["nothing"]), timeout_s=0.3)
    assert backend.describe(FRAME).objects == ()
    assert sleeps == [0.01]


def test_a_server_that_keeps_failing_gives_the_embedded_answer(make, embedded):
    backend, _, sleeps = make(("status", 500), ("status", 500), ("status", 502), retries=2)
    assert backend.describe(FRAME) == embedded.describe(FRAME)
    assert "InternalServerError after 3 attempts" in backend.last_source and len(sleeps) == 2


def test_a_reply_that_is_not_a_chat_completion_falls_back(make):
    backend, _, _ = make(("raw", '{"hello": 1}'))
    backend.describe(FRAME)
    assert backend.last_source.startswith("embedded (fallback from openai")


def test_no_server_at_all_falls_back(monkeypatch, embedded):
    monkeypatch.setenv("NO_PROXY", "127.0.0.1")
    remote = dataclasses.replace(VLMConfig().remote, base_url="http://127.0.0.1:9/v1", retries=0, timeout_s=1.0)
    backend = make_perception(VLMConfig(backend="openai", remote=remote), log=lambda _: None)
    backend._fallback_factory = lambda: embedded
    assert backend.describe(FRAME) == embedded.describe(FRAME)
    assert "APIConnectionError" in backend.last_source


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("[" * 100000, "the answer is 100000 characters long; at most 65536 are accepted"),
        ('{"objects": ' + "[" * 60000, "JSON nested deeper than 32 levels (at column 44)"),
        ("```json\n" + '{"objects": [{"label": ' * 2000 + "\n```", "JSON nested deeper than 32 levels"),
        ('{"objects": [], "note": "' + "x" * 70000 + '"}', "at most 65536 are accepted"),
    ],
    ids=["100000 [", "60000 [ in an object", "deep JSON in a fence", "oversized"],
)
def test_deep_or_oversized_answers_are_refused(text, fragment):
    with pytest.raises(InputError) as err:
        parse_answer(text)
    assert fragment in str(err.value) and str(err.value).startswith("vision answer: ")


def test_a_recursion_error_in_the_decoder_becomes_an_input_error(monkeypatch):
    monkeypatch.setattr(chat, "MAX_JSON_DEPTH", 10**6)  # lift the scan: the decoder meets the depth itself
    with pytest.raises(InputError, match="vision answer: JSON nested too deeply"):
        parse_answer('{"objects": ' + "[" * 60000)


def test_an_answer_nested_below_the_cap_still_parses():
    text = json.dumps(dict(json.loads(RESPONSES["valid"]), extra=[[[[{"a": [1]}]]]]))
    assert [o.label for o in parse_answer(f"Here:\n```json\n{text}\n```").objects] == ["warship", "glider"]


def test_a_deep_answer_is_sent_back_then_falls_back_to_the_embedded_backend(make, embedded):
    deep = "```json\n" + '{"objects": ' + "[" * 60000 + "\n```"
    backend, logs, _ = make(("answer", deep), ("answer", deep), reprompts=1)
    assert backend.describe(FRAME) == embedded.describe(FRAME)
    assert "JSON nested deeper than 32 levels" in backend.last_source
    assert sum("rejected answer" in line for line in logs) == 2


def test_a_hung_vlm_costs_a_budget_per_view_until_the_breaker_opens(make, embedded):
    """Before the breaker, a hung server cost every view its retries: 126 requests in one tiny mission."""
    with hostile_server("hang") as hung:
        backend, logs, _ = make(
            base_url=hung.url, deadline_s=0.3, budget_s=0.5, retries=3, backoff_s=0.0, max_failures=2
        )
        start = time.monotonic()
        scenes = [backend.describe(FRAME, heading_deg=float(h)) for h in range(0, 360, 45)]
        elapsed = time.monotonic() - start
        assert len(hung.requests) == 4  # two attempts in each of the first two views, none for the other six
    assert 1.0 <= elapsed < 1.6
    assert scenes == [embedded.describe(FRAME, heading_deg=float(h)) for h in range(0, 360, 45)]
    assert backend.last_source.startswith("embedded (openai distrusted after 2 failures in a row, the last: Deadline")
    assert sum("circuit breaker open" in line for line in logs) == 1
    assert sum("falling back" in line for line in logs) == 1  # the first view's: the breaker speaks for the second
    assert backend.breaker.state().failures == 2 and backend.breaker.open


def test_a_valid_answer_resets_the_vlm_breaker(make):
    backend, _, _ = make(("status", 400), ("answer", RESPONSES["valid"]), ("status", 400), max_failures=2)
    for _ in range(3):
        backend.describe(FRAME)
    assert not backend.breaker.open and backend.breaker.state().failures == 2
