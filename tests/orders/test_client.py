"""api_request against a real HTTP server on 127.0.0.1 (a stand-in, in a thread)."""

import json
import threading
import urllib.error
from http.server import BaseHTTPRequestHandler, HTTPServer

import pytest

from flexbt.orders.client import api_request


class _Echo(BaseHTTPRequestHandler):
    def log_message(self, *args):
        pass

    def do_POST(self):
        body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
        ok = self.headers["Authorization"] == "Bearer t0k"
        self.send_response(201 if ok else 401)
        self.end_headers()
        self.wfile.write(json.dumps({"got": body} if ok else {"detail": "token"}).encode())


@pytest.fixture
def base():
    server = HTTPServer(("127.0.0.1", 0), _Echo)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{server.server_port}/"
    server.shutdown()


def test_the_status_and_json_of_a_success_and_of_an_http_error(base):
    assert api_request(base, "t0k", "POST", "/x", {"a": 1}) == (201, {"got": {"a": 1}})
    assert api_request(base, "bad", "POST", "/x", {"a": 1}) == (401, {"detail": "token"})


def test_a_server_not_there_raises():
    with pytest.raises(urllib.error.URLError):
        api_request("http://127.0.0.1:9", "t0k", "GET", "/x", timeout=2)
