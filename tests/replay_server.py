"""A loopback chat-completions server that replays a script, for the remote-model backends' tests."""

from __future__ import annotations

import contextlib
import json
import threading
import time
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer


def completion(content: str, model: str) -> str:
    """A chat-completion response body whose one choice answers `content`."""
    return json.dumps(
        {
            "id": "chatcmpl-1",
            "object": "chat.completion",
            "created": 0,
            "model": model,
            "choices": [{"index": 0, "finish_reason": "stop", "message": {"role": "assistant", "content": content}}],
            "usage": {"prompt_tokens": 1, "completion_tokens": 1, "total_tokens": 2},
        }
    )


class Replay(BaseHTTPRequestHandler):
    """Answers each POST with the next scripted step: ("answer", text), ("status", code), ("delay", s, text),
    ("raw", body); an empty script answers 500. With `server.responses`, answer texts are looked up by name."""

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
            content = server.responses[step[1]] if server.responses is not None else step[1]
            self._send(200, completion(content, body["model"]))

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


@contextlib.contextmanager
def replay_server(responses: dict[str, str] | None = None) -> Iterator[ThreadingHTTPServer]:
    """A running server on 127.0.0.1 (any free port); set `.script` to the steps to replay."""
    httpd = ThreadingHTTPServer(("127.0.0.1", 0), Replay)
    httpd.daemon_threads = True
    httpd.requests, httpd.script, httpd.responses = [], [], responses
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    try:
        yield httpd
    finally:
        httpd.shutdown()
        httpd.server_close()
