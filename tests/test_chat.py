"""The chat client against a hostile loopback server: budgets over retries, refused replies, the key kept
out of every message, clipped logs and re-prompts, and the circuit breaker."""

from __future__ import annotations

import time
import traceback

import pytest

from oceanplan.chat import CLIP_CHARS, Breaker, ChatClient, RejectedAnswer, TransportError, clip
from oceanplan.config import RemoteConfig
from oceanplan.errors import InputError
from tests.hostile_server import hostile_server

KEY = "sk-test-CHAT-0123456789"
MARGIN_S = 0.4
"""How late past its budget a completion may end: scheduling on a loaded machine, never another wait."""


@pytest.fixture()
def client(monkeypatch):
    """A client on `server`; returns it, its log lines and the backoff sleeps it asked for."""
    monkeypatch.setenv("NO_PROXY", "127.0.0.1")
    monkeypatch.setenv("OCEANPLAN_CHAT_KEY", KEY)

    def build(server, **settings):
        logs, sleeps = [], []
        config = RemoteConfig(
            **{
                "base_url": server.url,
                "model": "hostile",
                "api_key_env": "OCEANPLAN_CHAT_KEY",
                "timeout_s": 5.0,
                "retries": 0,
                "backoff_s": 0.0,
                **settings,
            }
        )
        return ChatClient(config, logs.append, sleeps.append), logs, sleeps

    return build


def fails(chat: ChatClient) -> tuple[float, TransportError]:
    start = time.monotonic()
    with pytest.raises(TransportError) as err:
        chat.complete([{"role": "user", "content": "hello"}])
    return time.monotonic() - start, err.value


@pytest.mark.parametrize("mode", ["hang", "drip"])
def test_a_server_that_never_finishes_costs_one_budget_over_all_retries(client, mode):
    with hostile_server(mode, interval=0.1) as server:
        chat, logs, sleeps = client(server, deadline_s=0.4, budget_s=1.0, retries=5)
        elapsed, error = fails(chat)
        # two whole attempts, then the third gets what is left of the budget; no fourth is made
        assert 1.0 <= elapsed < 1.0 + MARGIN_S and len(server.requests) == 3
    assert str(error) == "DeadlineExceeded after 3 attempts, the 1 s budget spent"
    assert sleeps == [0.0, 0.0]
    assert sum("no complete reply within 0.4 s" in line for line in logs) == 2


def test_a_backoff_that_would_overrun_the_budget_is_not_slept(client):
    with hostile_server("5xx") as server:
        chat, _, sleeps = client(server, retries=3, backoff_s=10.0, budget_s=1.0)
        _, error = fails(chat)
    assert str(error) == "InternalServerError after 1 attempts, the 1 s budget spent" and sleeps == []


@pytest.mark.parametrize(
    ("mode", "fragment"),
    [
        ("garbage", "UnicodeDecodeError"),
        ("oversized", "ReplyRefused: the reply is longer than 262144 bytes"),
        ("announced", "ReplyRefused: the reply announces 52428800 bytes; at most 262144 are read"),
    ],
)
def test_unusable_replies_fail_at_once_without_a_retry(client, mode, fragment):
    with hostile_server(mode) as server:
        chat, logs, sleeps = client(server, retries=3)
        elapsed, error = fails(chat)
        assert len(server.requests) == 1 and sleeps == [] and elapsed < 2.0
    assert fragment in str(error)
    assert sum(map(len, logs)) < 4 * CLIP_CHARS  # the 50 MB never reach the log


def test_a_server_echoing_the_key_never_gets_it_into_a_message(client):
    with hostile_server("echo") as server:
        chat, logs, _ = client(server, retries=3)
        _, error = fails(chat)
        assert server.requests[0]["auth"] == f"Bearer {KEY}"  # the server did get it, and echoed it
    text = "".join(traceback.format_exception(error))
    assert "Incorrect API key provided: Bearer ***" in str(error) and KEY not in text
    assert logs and not any(KEY in line for line in logs)


def test_a_key_across_the_clip_is_redacted_before_the_cut(client):
    with hostile_server("lie") as server:
        chat, _, _ = client(server)
    shown = chat.shown("a" * (CLIP_CHARS - 8) + KEY + "b" * 100)
    assert shown.startswith("a" * (CLIP_CHARS - 8) + "***b") and "sk-test" not in shown


def test_a_rejected_answer_is_logged_and_sent_back_clipped(client):
    def parse(text: str) -> str:
        raise InputError(f"no JSON in {text[:10]!r}", where="test answer")

    with hostile_server("lie", content="x" * 60000) as server:
        chat, logs, _ = client(server, reprompts=1)
        with pytest.raises(RejectedAnswer, match=r"^invalid answer: test answer: no JSON in 'xxxxxxxxxx'$"):
            chat.ask([{"role": "user", "content": "hello"}], parse, lambda e: {"role": "user", "content": str(e)})
        resent = server.requests[1]["body"]["messages"][-2]
    assert resent["role"] == "assistant" and resent["content"] == clip("x" * 60000)
    assert resent["content"].endswith("... [60000 characters in all]") and len(resent["content"]) < CLIP_CHARS + 40
    assert [line.split(":")[0] for line in logs if "rejected" in line] == [
        "llm rejected answer 1 (60000 characters)",
        "llm rejected answer 2 (60000 characters)",
    ]
    assert max(map(len, logs)) < 3 * CLIP_CHARS


def test_the_breaker_opens_after_n_consecutive_failures_and_says_so_once():
    logs: list[str] = []
    breaker = Breaker(3, "vlm", logs.append)
    for reason in ("a", "b", "ok", "c", "d", "e", "f"):
        breaker.success() if reason == "ok" else breaker.failure(reason)
        if reason == "d":
            assert not breaker.open  # the success reset the count: c and d are two in a row
    assert breaker.open and breaker.reason == "e" and breaker.failures == 6
    assert logs == [
        "vlm circuit breaker open after 3 consecutive failures (last: e); "
        "the embedded backend answers for the rest of the mission"
    ]
    assert breaker.verdict == "openai distrusted after 3 failures in a row, the last: e"
    assert breaker.state().breaker_open and breaker.state().failures == 6
