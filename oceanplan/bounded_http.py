"""An httpx transport that bounds a reply in time and size, for clients that talk to untrusted servers.

httpx's timeouts are per socket wait: a server that sends a byte now and then never meets one. Here a
request made inside `BoundedTransport.deadline(seconds)` must be done, from the connect to the reply's
last byte, by that wall-clock deadline: every socket wait of httpcore (connect, TLS handshake, each write
and read) goes through a network backend that shortens the wait to the time left, and raises
DeadlineExceeded once none is. A reply body may hold at most `max_bytes`, counted while it is read: a
longer one (or one that announces a longer Content-Length) stops the read with ReplyRefused. Replies are
asked for uncompressed and refused compressed, so the count is the size of what the caller gets.

Both errors pass through httpx and openai unchanged (neither catches what is not its own); httpcore's
own errors become httpx's, as httpx's transport maps them, which openai turns into APITimeoutError and
APIConnectionError. Environment proxies (HTTP_PROXY ...) are not used: the connection goes to the server.
"""

from __future__ import annotations

import contextlib
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from typing import Any, TypeVar

import httpcore2
import httpx2

T = TypeVar("T")


class DeadlineExceeded(Exception):
    """The request was not done by its wall-clock deadline."""


class ReplyRefused(Exception):
    """The reply is larger than allowed, or compressed although asked not to be."""


_HTTPX_ERRORS: tuple[tuple[type[Exception], type[httpx2.TransportError]], ...] = (
    (httpcore2.ConnectTimeout, httpx2.ConnectTimeout),
    (httpcore2.ReadTimeout, httpx2.ReadTimeout),
    (httpcore2.WriteTimeout, httpx2.WriteTimeout),
    (httpcore2.PoolTimeout, httpx2.PoolTimeout),
    (httpcore2.ConnectError, httpx2.ConnectError),
    (httpcore2.ReadError, httpx2.ReadError),
    (httpcore2.WriteError, httpx2.WriteError),
    (httpcore2.RemoteProtocolError, httpx2.RemoteProtocolError),
    (httpcore2.LocalProtocolError, httpx2.LocalProtocolError),
    (httpcore2.ProxyError, httpx2.ProxyError),
    (httpcore2.UnsupportedProtocol, httpx2.UnsupportedProtocol),
    (httpcore2.TimeoutException, httpx2.TimeoutException),
    (httpcore2.NetworkError, httpx2.NetworkError),
    (httpcore2.ProtocolError, httpx2.ProtocolError),
)
"""httpcore's errors and the httpx errors they become, the most specific first (as httpx's own transport maps
them): openai turns httpx's timeouts into APITimeoutError and the rest into APIConnectionError."""


@contextlib.contextmanager
def _httpx_errors() -> Iterator[None]:
    try:
        yield
    except Exception as exc:
        mapped = next((ours for theirs, ours in _HTTPX_ERRORS if isinstance(exc, theirs)), None)
        if mapped is None:
            raise
        raise mapped(str(exc) or type(exc).__name__) from exc


class _Deadline:
    """The wall-clock end of the requests this thread makes inside `within`; none outside it."""

    def __init__(self) -> None:
        self._local = threading.local()

    @contextlib.contextmanager
    def within(self, seconds: float) -> Iterator[None]:
        outer = getattr(self._local, "end", None), getattr(self._local, "seconds", 0.0)
        self._local.end, self._local.seconds = time.monotonic() + seconds, seconds
        try:
            yield
        finally:
            self._local.end, self._local.seconds = outer

    def wait(self, op: Callable[[float | None], T], timeout: float | None) -> T:
        """`op(timeout)`, a socket wait, with httpx's `timeout` cut to the time left; a timeout once the
        deadline has passed is a DeadlineExceeded."""
        end = getattr(self._local, "end", None)
        if end is None:
            return op(timeout)
        left = end - time.monotonic()
        if left <= 0:
            raise DeadlineExceeded(f"no complete reply within {self._local.seconds:.3g} s")
        try:
            return op(left if timeout is None else min(timeout, left))
        except httpcore2.TimeoutException:
            if time.monotonic() < end:
                raise
            raise DeadlineExceeded(f"no complete reply within {self._local.seconds:.3g} s") from None


class _Stream(httpcore2.NetworkStream):
    """A connection whose every wait is bounded by the deadline."""

    def __init__(self, inner: httpcore2.NetworkStream, deadline: _Deadline) -> None:
        self._inner, self._deadline = inner, deadline

    def read(self, max_bytes: int, timeout: float | None = None) -> bytes:
        return self._deadline.wait(lambda t: self._inner.read(max_bytes, t), timeout)

    def write(self, buffer: bytes, timeout: float | None = None) -> None:
        self._deadline.wait(lambda t: self._inner.write(buffer, t), timeout)

    def close(self) -> None:
        self._inner.close()

    def start_tls(self, ssl_context: Any, server_hostname: str | None = None, timeout: float | None = None) -> _Stream:
        inner = self._deadline.wait(lambda t: self._inner.start_tls(ssl_context, server_hostname, t), timeout)
        return _Stream(inner, self._deadline)

    def get_extra_info(self, info: str) -> Any:
        return self._inner.get_extra_info(info)


class _Backend(httpcore2.NetworkBackend):
    """httpcore's blocking sockets, connected and wrapped under the deadline."""

    def __init__(self, deadline: _Deadline) -> None:
        self._inner, self._deadline = httpcore2.SyncBackend(), deadline

    def connect_tcp(
        self,
        host: str,
        port: int,
        timeout: float | None = None,
        local_address: str | None = None,
        socket_options: Iterable[Any] | None = None,
    ) -> httpcore2.NetworkStream:
        def connect(t: float | None) -> httpcore2.NetworkStream:
            return self._inner.connect_tcp(host, port, t, local_address, socket_options)

        return _Stream(self._deadline.wait(connect, timeout), self._deadline)


class _CappedBody(httpx2.SyncByteStream):
    """A reply body that stops being read once it passes `limit` bytes."""

    def __init__(self, inner: Iterable[bytes], limit: int) -> None:
        self._inner, self._limit = inner, limit

    def __iter__(self) -> Iterator[bytes]:
        read = 0
        with _httpx_errors():
            for chunk in self._inner:
                read += len(chunk)
                if read > self._limit:
                    raise ReplyRefused(f"the reply is longer than {self._limit} bytes")
                yield chunk

    def close(self) -> None:
        close = getattr(self._inner, "close", None)
        if close is not None:
            close()


class BoundedTransport(httpx2.BaseTransport):
    """HTTP/1.1 over httpcore's connection pool, each reply bounded: `deadline(seconds)` for the requests made
    inside it, `max_bytes` for every reply body."""

    def __init__(self, max_bytes: int) -> None:
        self.max_bytes = max_bytes
        self._deadline = _Deadline()
        self._pool = httpcore2.ConnectionPool(
            ssl_context=httpx2.create_ssl_context(), network_backend=_Backend(self._deadline)
        )

    def deadline(self, seconds: float) -> contextlib.AbstractContextManager[None]:
        """Requests this thread makes inside the block must be done, connect to last byte, `seconds` from now."""
        return self._deadline.within(seconds)

    def handle_request(self, request: httpx2.Request) -> httpx2.Response:
        assert isinstance(request.stream, httpx2.SyncByteStream)
        request.headers["Accept-Encoding"] = "identity"
        core = httpcore2.Request(
            method=request.method,
            url=httpcore2.URL(
                scheme=request.url.raw_scheme,
                host=request.url.raw_host,
                port=request.url.port,
                target=request.url.raw_path,
            ),
            headers=request.headers.raw,
            content=request.stream,
            extensions=request.extensions,
        )
        with _httpx_errors():
            reply = self._pool.handle_request(core)
        assert isinstance(reply.stream, Iterable)
        body = _CappedBody(reply.stream, self.max_bytes)
        response = httpx2.Response(reply.status, headers=reply.headers, stream=body, extensions=reply.extensions)
        length = response.headers.get("Content-Length", "")
        encoding = response.headers.get("Content-Encoding", "identity").strip().lower()
        problem = ""
        if length.isdigit() and int(length) > self.max_bytes:
            problem = f"the reply announces {int(length)} bytes; at most {self.max_bytes} are read"
        elif encoding not in ("", "identity"):
            problem = f"the reply is compressed ({encoding}) although asked not to be"
        if problem:
            body.close()
            raise ReplyRefused(problem)
        return response

    def close(self) -> None:
        self._pool.close()
