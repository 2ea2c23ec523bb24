"""Perception fixtures: the embedded backend and the tiny world, built once; a loopback chat server that
replays scripted vision-model responses."""

from __future__ import annotations

import contextlib
import json
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest

from oceanplan.config import VLMConfig
from oceanplan.perception.embedded import EmbeddedPerception
from sim import OceanWorld


@pytest.fixture(scope="session")
def embedded():
    return EmbeddedPerception(VLMConfig())


@pytest.fixture(scope="session")
def tiny():
    world = OceanWorld("tiny")
    yield world
    world.close()


class Replay(BaseHTTPRequestHandler):
    """Answers each POST with the next scripted step: ("answer", text), ("status", code), ("delay", s, text),
    ("raw", body); an empty script answers 500."""

    def do_POST(self):
        body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
        server = self.server
        server.requests.append({"path": self.path, "auth": self.headers.get("Authorization"), "body": body})
        step = server.script.pop(0) if server.script else ("status", 500)
        if step[0] == "delay":
            time.sleep(step[1])
            step = ("answer", step[2])
        if step[0] == "status":
            self._send(step[1], json.dumps({"error": {"message": "scripted failure", "type": "server_error"}}))
        elif step[0] == "raw":
            self._send(200, step[1])
        else:
            self._send(200, json.dumps({
                "id": "chatcmpl-1", "object": "chat.completion", "created": 0, "model": body["model"],
                "choices": [{"index": 0, "finish_reason": "stop",
                             "message": {"role": "assistant", "content": step[1]}}],
                "usage": {"prompt_tokens": 1, "completion_tokens": 1, "total_tokens": 2}}))

    def _send(self, code, text):
        data = text.encode()
        self.send_response(code)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(data)))
        self.end_headers()
        with contextlib.suppress(BrokenPipeError, ConnectionResetError):  # the client timed out and left
            self.wfile.write(data)

    def log_message(self, *args):
        pass


@pytest.fixture()
def vision_server(monkeypatch):
    monkeypatch.setenv("NO_PROXY", "127.0.0.1")
    httpd = ThreadingHTTPServer(("127.0.0.1", 0), Replay)
    httpd.daemon_threads = True
    httpd.requests, httpd.script = [], []
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield httpd
    httpd.shutdown()
    httpd.server_close()
