"""A loopback chat-completions server that misbehaves on purpose, for the bounds of the remote-model clients.

Modes (`server.mode`, settable between requests):

- hang: reads the request and never answers;
- drip: sends a valid completion one byte every `interval` seconds;
- 5xx: 503 with a JSON error;
- garbage: 200 with a body that is not JSON;
- oversized: 200, chunked, a completion `size` bytes long (no length announced: the client must count);
- announced: 200 announcing `size` bytes in Content-Length, then sending them;
- gzip: 200, a valid completion gzip-compressed although the client asked for none;
- echo: 401 whose error message quotes the request's Authorization header;
- lie: 200, a valid completion answering `content` (a well-formed answer that need not be true).

Every handler thread ends by itself: the waits are cut short when the server stops, and none lasts longer
than LIFETIME_S; what a handler sends stops at the first error (the client left).
"""

from __future__ import annotations

import contextlib
import gzip
import json
import socket
import socketserver
import threading
from collections.abc import Callable, Iterator

from tests.replay_server import completion

LIFETIME_S = 20.0
"""The longest any handler waits or drips, whether or not the test stops the server."""
CHUNK = 64 * 1024


def _read_request(sock: socket.socket) -> dict | None:
    """The request's path, Authorization header and JSON body; None when the client left or sent junk."""
    data = b""
    while b"\r\n\r\n" not in data:
        part = sock.recv(4096)
        if not part or len(data) > 65536:
            return None
        data += part
    head, _, body = data.partition(b"\r\n\r\n")
    lines = head.decode("latin-1").split("\r\n")
    headers = {k.strip().lower(): v.strip() for k, _, v in (line.partition(":") for line in lines[1:])}
    length = int(headers.get("content-length", "0"))
    while len(body) < length:
        part = sock.recv(65536)
        if not part:
            return None
        body += part
    return {
        "path": lines[0].split(" ")[1],
        "auth": headers.get("authorization"),
        "accept_encoding": headers.get("accept-encoding"),
        "body": json.loads(body) if body else None,
    }


def _response(status: str, body: bytes, *headers: str) -> bytes:
    lines = [f"HTTP/1.1 {status}", "Content-Type: application/json", f"Content-Length: {len(body)}", *headers]
    return ("\r\n".join(lines) + "\r\n\r\n").encode() + body


KEEP_ALIVE = ("lie", "echo")
"""Modes whose replies are whole: the connection then serves the client's next request, as HTTP/1.1 does
(closing it instead would race a client that reuses it)."""


class Hostile(socketserver.BaseRequestHandler):
    """One connection: read the request, then misbehave as `server.mode` says."""

    server: HostileServer

    def handle(self) -> None:
        sock = self.request
        sock.settimeout(5.0)
        self.server.connections += 1
        with contextlib.suppress(OSError):  # the client timed out, refused the reply and left
            while (request := _read_request(sock)) is not None:
                self.server.requests.append(request)
                getattr(self, f"_{self.server.mode}")(sock, request)
                if self.server.mode not in KEEP_ALIVE:
                    break

    def _completion(self, request: dict) -> bytes:
        return completion(self.server.content, (request["body"] or {}).get("model", "hostile")).encode()

    def _hang(self, sock: socket.socket, request: dict) -> None:
        self.server.stopping.wait(LIFETIME_S)

    def _drip(self, sock: socket.socket, request: dict) -> None:
        data = _response("200 OK", self._completion(request))
        for i in range(len(data)):
            sock.sendall(data[i : i + 1])
            if self.server.stopping.wait(self.server.interval) or i * self.server.interval > LIFETIME_S:
                return

    def _5xx(self, sock: socket.socket, request: dict) -> None:
        error = json.dumps({"error": {"message": "hostile failure", "type": "server_error"}}).encode()
        sock.sendall(_response("503 Service Unavailable", error))

    def _garbage(self, sock: socket.socket, request: dict) -> None:
        sock.sendall(_response("200 OK", b"\x00\xff<html>not a chat completion"))

    def _oversized(self, sock: socket.socket, request: dict) -> None:
        sock.sendall(b"HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n")
        head = b'{"choices": [{"message": {"content": "'
        sock.sendall(b"%x\r\n%s\r\n" % (len(head), head))
        self._send_filler(sock, self.server.size, lambda n: b"%x\r\n%s\r\n" % (n, b"x" * n))

    def _announced(self, sock: socket.socket, request: dict) -> None:
        sock.sendall(
            f"HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: {self.server.size}\r\n\r\n".encode()
        )
        self._send_filler(sock, self.server.size, lambda n: b"x" * n)

    def _send_filler(self, sock: socket.socket, size: int, chunk: Callable[[int], bytes]) -> None:
        sent = 0
        while sent < size and not self.server.stopping.is_set():
            n = min(CHUNK, size - sent)
            sock.sendall(chunk(n))
            sent += n
            self.server.sent = sent

    def _gzip(self, sock: socket.socket, request: dict) -> None:
        sock.sendall(_response("200 OK", gzip.compress(self._completion(request)), "Content-Encoding: gzip"))

    def _echo(self, sock: socket.socket, request: dict) -> None:
        message = f"Incorrect API key provided: {request['auth']}"
        error = json.dumps({"error": {"message": message, "type": "invalid_request_error"}}).encode()
        sock.sendall(_response("401 Unauthorized", error))

    def _lie(self, sock: socket.socket, request: dict) -> None:
        sock.sendall(_response("200 OK", self._completion(request)))


class HostileServer(socketserver.ThreadingTCPServer):
    daemon_threads = True
    allow_reuse_address = True

    def __init__(self, mode: str, content: str, interval: float, size: int) -> None:
        super().__init__(("127.0.0.1", 0), Hostile)
        self.mode, self.content, self.interval, self.size = mode, content, interval, size
        self.requests: list[dict] = []
        self.connections = 0
        self.sent = 0
        self.stopping = threading.Event()

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.server_address[1]}/v1"


@contextlib.contextmanager
def hostile_server(
    mode: str, content: str = "{}", interval: float = 1.0, size: int = 50 * 1024 * 1024
) -> Iterator[HostileServer]:
    """A running server on 127.0.0.1 (any free port) in `mode`; stopped, its handlers released, on exit."""
    server = HostileServer(mode, content, interval, size)
    threading.Thread(target=server.serve_forever, args=(0.05,), daemon=True).start()
    try:
        yield server
    finally:
        server.stopping.set()
        server.shutdown()
        server.server_close()
