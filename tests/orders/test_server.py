"""flexbt serve: a real server process on 127.0.0.1, real HTTP requests, a real SIGKILL."""

import json
import re
import signal
import subprocess
import sys
import time
import urllib.error
import urllib.request

import pytest

TOKEN = "test-token-0123456789"
PICK = {"id": "WO-1", "priority": 7, "steps": [{"seq": 1, "type": "pick_and_place",
                                                "object": "red_cup", "to": "tray"}]}


class Server:
    def __init__(self, tmp_path, speed="20", extra=()):
        token = tmp_path / "token"
        token.write_text(TOKEN + "\n")
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "flexbt", "serve", "--port", "0", "--token-file", str(token),
             "--db", str(tmp_path / "orders.db"), "--speed", speed, *extra],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.live = ""
        line = self.proc.stderr.readline()
        if line.startswith("live view"):
            self.live = re.search(r"ws://127\.0\.0\.1:\d+", line).group(0)
            line = self.proc.stderr.readline()
        found = re.search(r"http://127\.0\.0\.1:(\d+)", line)
        assert found, line
        self.base = f"http://127.0.0.1:{found.group(1)}"

    def request(self, method, path, body=None, token=TOKEN, raw=None):
        data = raw if raw is not None else (None if body is None else json.dumps(body).encode())
        headers = {"Content-Type": "application/json"}
        if token:
            headers["Authorization"] = f"Bearer {token}"
        req = urllib.request.Request(self.base + path, data=data, method=method, headers=headers)
        try:
            with urllib.request.urlopen(req, timeout=30) as resp:
                return resp.status, json.loads(resp.read() or b"null")
        except urllib.error.HTTPError as exc:
            return exc.code, json.loads(exc.read() or b"null")

    def wait_for(self, oid, states=("completed", "failed"), seconds=90):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            code, order = self.request("GET", f"/api/v1/orders/{oid}")
            if code == 200 and order["state"] in states:
                return order
            time.sleep(0.5)
        raise AssertionError(f"{oid} did not reach {states}: {order}")

    def stop(self, sig=signal.SIGTERM):
        self.proc.send_signal(sig)
        self.proc.wait(timeout=30)


@pytest.fixture
def server(tmp_path):
    s = Server(tmp_path)
    yield s
    if s.proc.poll() is None:
        s.stop()


def test_every_request_needs_the_token(server):
    assert server.request("GET", "/api/v1/health", token=None)[0] == 401
    assert server.request("GET", "/api/v1/health", token="wrong-token-000000")[0] == 401
    assert server.request("GET", "/api/v1/health")[1]["status"] == "ok"
    with urllib.request.urlopen(server.base + "/docs", timeout=30) as resp:
        assert resp.status == 200  # the description holds no data


def test_submissions_are_created_repeated_or_refused_with_their_field(server):
    assert server.request("POST", "/api/v1/orders", PICK)[0] == 201
    assert server.request("POST", "/api/v1/orders", PICK)[0] == 200          # idempotent
    code, out = server.request("POST", "/api/v1/orders", {**PICK, "priority": 2})
    assert code == 409 and out["detail"][0]["field"] == "id"
    code, out = server.request("POST", "/api/v1/orders", {"id": "X", "priority": 0,
                                                          "steps": [{"seq": 1, "type": "weld"}]})
    assert code == 422 and {d["field"] for d in out["detail"]} == {"priority", "steps[0].type"}
    assert server.request("POST", "/api/v1/orders", raw=b"{not json")[0] == 422
    assert _oversized(server) in (413, "closed")


def _oversized(server) -> int | str:
    """POST a body over 1 MiB: the server answers 413, and may close the connection while
    the client is still sending (on a busy machine the client then sees a broken pipe)."""
    import contextlib
    import http.client
    from urllib.parse import urlparse

    url = urlparse(server.base)
    conn = http.client.HTTPConnection(url.hostname, url.port, timeout=30)
    headers = {"Content-Type": "application/json", "Authorization": f"Bearer {TOKEN}"}
    # refused before the whole body is sent, its answer may still be there to read
    with contextlib.suppress(BrokenPipeError, ConnectionResetError):
        conn.request("POST", "/api/v1/orders", body=b"x" * ((1 << 20) + 1), headers=headers)
    try:
        return conn.getresponse().status
    except (ConnectionError, http.client.HTTPException):
        return "closed"
    finally:
        conn.close()


def test_a_dependency_cycle_is_refused(server):
    a = {"id": "A", "depends_on": ["B"], "steps": [{"seq": 1, "type": "quality_inspection",
                                                    "object": "red_box"}]}
    assert server.request("POST", "/api/v1/orders", a)[0] == 201
    code, out = server.request("POST", "/api/v1/orders", {**a, "id": "B", "depends_on": ["A"]})
    assert code == 409 and "cycle" in out["detail"][0]["message"]


def test_orders_are_listed_changed_cancelled_and_run(server):
    blocked = {"id": "LATER", "depends_on": ["NEVER"], "priority": 3,
               "steps": [{"seq": 1, "type": "quality_inspection", "object": "red_box"}]}
    server.request("POST", "/api/v1/orders", blocked)
    code, out = server.request("PATCH", "/api/v1/orders/LATER", {"priority": 9})
    assert code == 200 and out["priority"] == 9
    assert server.request("PATCH", "/api/v1/orders/LATER", {"priority": 99})[0] == 422
    assert server.request("GET", "/api/v1/orders?status=stored")[1][0]["id"] == "LATER"
    assert server.request("GET", "/api/v1/orders?status=lost")[0] == 422
    assert server.request("POST", "/api/v1/orders/LATER/cancel")[0] == 200
    assert server.request("POST", "/api/v1/orders/LATER/cancel")[0] == 409
    assert server.request("GET", "/api/v1/orders/NOPE")[0] == 404
    server.request("POST", "/api/v1/orders", PICK)
    done = server.wait_for("WO-1")
    assert done["state"] == "completed" and done["steps"][0]["robot"]
    robots = server.request("GET", "/api/v1/robots")[1]
    assert [r["name"] for r in robots] == ["r1", "r2", "r3"]
    assert {"state", "tool", "step", "pose"} <= set(robots[0])


def test_a_killed_server_loses_no_order_and_runs_none_twice(tmp_path):
    first = Server(tmp_path, speed="5")
    assert first.request("POST", "/api/v1/orders", PICK)[0] == 201
    first.wait_for("WO-1", states=("running",))
    first.stop(signal.SIGKILL)                     # mid-step
    second = Server(tmp_path)
    try:
        assert "WO-1/1" in second.request("GET", "/api/v1/health")[1]["recovered_steps"]
        done = second.wait_for("WO-1")
        assert done["state"] == "completed" and done["steps"][0]["attempts"] == 2
    finally:
        second.stop()
    from flexbt.orders.queue import OrderQueue

    events = OrderQueue(tmp_path / "orders.db").events("WO-1")
    assert sum(e["state"] == "completed" for e in events) == 1
    assert any("restart" in e["detail"] for e in events)


def test_the_cli_submits_and_reads_orders(server, tmp_path):
    order = tmp_path / "order.yaml"
    order.write_text("id: CLI-1\nsteps: [{seq: 1, type: quality_inspection, object: red_box}]\n")
    token = tmp_path / "token"  # the server fixture wrote it
    common = ["--url", server.base, "--token-file", str(token)]
    sent = subprocess.run([sys.executable, "-m", "flexbt", "orders", "submit", str(order),
                           *common, "--json"], capture_output=True, text=True, timeout=60)
    assert sent.returncode == 0, sent.stderr
    assert json.loads(sent.stdout)[0]["id"] == "CLI-1"
    status = subprocess.run([sys.executable, "-m", "flexbt", "orders", "status", "CLI-1",
                             *common], capture_output=True, text=True, timeout=60)
    assert status.returncode == 0 and "CLI-1 (priority 5)" in status.stdout
    bad = subprocess.run([sys.executable, "-m", "flexbt", "orders", "status", "NOPE", *common],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "HTTP 404" in bad.stderr


def test_the_served_cell_streams_its_robots_and_decisions_live(tmp_path):
    websockets = pytest.importorskip("websockets.sync.client")
    server = Server(tmp_path, extra=("--live", "0"))
    try:
        assert server.live
        with websockets.connect(server.live, subprotocols=["foxglove.sdk.v1"],
                                open_timeout=10) as ws:
            server.request("POST", "/api/v1/orders", PICK)
            channels, end = set(), time.monotonic() + 20
            wanted = {"/r1/joint_states", "/r3/flexbt/tick", "/orders/decisions"}
            while not wanted <= channels and time.monotonic() < end:
                message = ws.recv(timeout=10)
                if isinstance(message, str) and json.loads(message).get("op") == "advertise":
                    channels |= {c["topic"] for c in json.loads(message)["channels"]}
            assert wanted <= channels
    finally:
        server.stop()



def test_a_live_port_taken_is_a_clear_error(tmp_path):
    import socket

    taken = socket.socket()
    taken.bind(("127.0.0.1", 0))
    taken.listen(1)
    token = tmp_path / "token"
    token.write_text(TOKEN + "\n")
    try:
        out = subprocess.run(
            [sys.executable, "-m", "flexbt", "serve", "--port", "0", "--token-file", str(token),
             "--db", str(tmp_path / "orders.db"), "--live", str(taken.getsockname()[1])],
            capture_output=True, text=True, timeout=120)
    finally:
        taken.close()
    assert out.returncode == 2 and "could not start the server" in out.stderr
    assert "Traceback" not in out.stderr

FAKE_MES = '''
import json, sys
from http.server import BaseHTTPRequestHandler, HTTPServer
orders, out = json.load(open(sys.argv[1])), sys.argv[2]
class MES(BaseHTTPRequestHandler):
    def log_message(self, *args):
        pass
    def do_GET(self):
        body = json.dumps(orders).encode()
        self.send_response(200)
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)
    def do_POST(self):
        data = self.rfile.read(int(self.headers["Content-Length"]))
        with open(out, "a") as f:
            f.write(json.dumps({"path": self.path, "body": json.loads(data)}) + "\\n")
        self.send_response(204)
        self.end_headers()
server = HTTPServer(("127.0.0.1", 0), MES)
print(server.server_address[1], flush=True)
server.serve_forever()
'''


def test_orders_are_pulled_from_an_mes_and_their_states_posted_back(tmp_path):
    script, active, responses = tmp_path / "mes.py", tmp_path / "active.json", tmp_path / "out"
    script.write_text(FAKE_MES)
    active.write_text(json.dumps([{**PICK, "id": "MES-1"},
                                  {"id": "MES-BAD", "priority": 99, "steps": []}]))
    mes = subprocess.Popen([sys.executable, str(script), str(active), str(responses)],
                           stdout=subprocess.PIPE, text=True)
    url = f"http://127.0.0.1:{mes.stdout.readline().strip()}"
    server = Server(tmp_path, extra=("--mes", url, "--mes-interval", "0.5"))
    try:
        end, states = time.monotonic() + 120, {}
        while time.monotonic() < end and states.get("MES-1") != "completed":
            time.sleep(0.5)
            if responses.exists():
                for line in responses.read_text().splitlines():
                    sent = json.loads(line)
                    states[sent["body"]["id"]] = sent["body"]["state"]
        assert states.get("MES-1") == "completed" and states.get("MES-BAD") == "rejected"
        assert server.request("GET", "/api/v1/orders/MES-1")[1]["state"] == "completed"
        posted = [json.loads(line)["path"] for line in responses.read_text().splitlines()]
        assert "/api/v1/jobs/MES-1/response" in posted
    finally:
        server.stop()
        mes.kill()
