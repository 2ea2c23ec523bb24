"""The bounded transport against a hostile loopback server: wall-clock deadlines and capped reply bodies."""

from __future__ import annotations

import time

import httpx2
import pytest

from oceanplan.bounded_http import BoundedTransport, DeadlineExceeded, ReplyRefused
from tests.hostile_server import hostile_server

MARGIN_S = 0.4
"""How late past its deadline a request may end: scheduling on a loaded machine, never another wait."""


def post(transport: BoundedTransport, url: str, timeout: float = 5.0) -> httpx2.Response:
    with httpx2.Client(transport=transport, timeout=timeout) as client:
        return client.post(f"{url}/chat/completions", json={"model": "m", "messages": []})


def timed(transport: BoundedTransport, url: str, deadline: float, error: type[Exception]) -> tuple[float, str]:
    start = time.monotonic()
    with pytest.raises(error) as err, transport.deadline(deadline):
        post(transport, url)
    return time.monotonic() - start, str(err.value)


@pytest.mark.parametrize("mode", ["hang", "drip"])
def test_a_server_that_never_finishes_is_cut_at_the_deadline(mode):
    """Each dripped byte comes well within the 5 s read timeout: only the deadline ends the request."""
    with hostile_server(mode, interval=0.1) as server:
        transport = BoundedTransport(max_bytes=1 << 20)
        elapsed, message = timed(transport, server.url, 0.8, DeadlineExceeded)
    assert 0.8 <= elapsed < 0.8 + MARGIN_S and message == "no complete reply within 0.8 s"


def test_a_dripping_server_that_finishes_in_time_is_read_whole():
    with hostile_server("drip", content="ok", interval=0.0005) as server:
        transport = BoundedTransport(max_bytes=1 << 20)
        with transport.deadline(10.0):
            response = post(transport, server.url)
    assert response.json()["choices"][0]["message"]["content"] == "ok"


def test_without_a_deadline_the_read_timeout_still_applies():
    with hostile_server("hang") as server:
        start = time.monotonic()
        with pytest.raises(httpx2.ReadTimeout):
            post(BoundedTransport(max_bytes=1 << 20), server.url, timeout=0.5)
        assert time.monotonic() - start < 0.5 + MARGIN_S


def test_an_oversized_reply_stops_being_read_at_the_cap():
    with hostile_server("oversized") as server:
        start = time.monotonic()
        with pytest.raises(ReplyRefused, match="the reply is longer than 262144 bytes"):
            post(BoundedTransport(max_bytes=256 * 1024), server.url)
        elapsed = time.monotonic() - start
    # the client closed the connection at the cap: the server could not send its 50 MB
    assert elapsed < 2.0 and server.sent < 20 * 1024 * 1024


def test_a_reply_announcing_more_than_the_cap_is_refused_before_its_body():
    with (
        hostile_server("announced") as server,
        pytest.raises(ReplyRefused, match="announces 52428800 bytes; at most 1024 are read"),
    ):
        post(BoundedTransport(max_bytes=1024), server.url)


def test_replies_are_asked_for_uncompressed_and_refused_compressed():
    with (
        hostile_server("gzip") as server,
        pytest.raises(ReplyRefused, match=r"compressed \(gzip\) although asked not to be"),
    ):
        post(BoundedTransport(max_bytes=1 << 20), server.url)
    assert server.requests[0]["accept_encoding"] == "identity"


def test_ordinary_replies_pass_through_and_connections_are_reused():
    with hostile_server("lie", content="fine") as server:
        transport = BoundedTransport(max_bytes=1 << 20)
        with httpx2.Client(transport=transport) as client, transport.deadline(5.0):
            replies = [client.post(f"{server.url}/chat/completions", json={"model": "m"}) for _ in range(2)]
    assert [r.status_code for r in replies] == [200, 200] and len(server.requests) == 2
    assert server.connections == 1  # the second request went over the first one's connection
    assert replies[1].json()["model"] == "m"


def test_httpcore_errors_become_httpx_errors():
    with pytest.raises(httpx2.ConnectError):
        post(BoundedTransport(max_bytes=1024), "http://127.0.0.1:9/v1")
