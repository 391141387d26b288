"""``flexbt bench crash``: SIGKILLs at random moments of one shift served by ``flexbt serve``.

The shift's orders (a shift file, ``examples/shift_30.yaml`` by default: its ``orders`` and its
``arrivals``, all submitted at the start) go to a real server process over HTTP. Then, ``kills``
times: once the server answers its health check, a seeded random while of work (``work_s``), a
SIGKILL, and a new server on the same database. After the last restart the shift runs to its
end. Counted from the database and the API, never from the server's own word:

- ``lost``: orders accepted (201) that the restarted server does not have, or that never reached
  an end state (completed, failed, cancelled);
- ``duplicated``: steps completed more than once (two ``completed`` events for one step);
- ``recovered_steps``: in-flight steps the restarts found and ran again from their start;
- ``failures``: each failed order's last reason (a failure is an end, not a loss).
"""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import tempfile
import time
import urllib.error
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from flexbt import yamlio
from flexbt.errors import FlexbtError
from flexbt.orders.client import api_request
from flexbt.paths import robots_dir

SHIFT = robots_dir().parent / "examples" / "shift_30.yaml"
_TOKEN = "bench-crash-token-0123456789"
_ENDED = ("completed", "failed", "cancelled")


@dataclass(frozen=True)
class CrashOptions:
    """How many kills, how far apart, and how fast the cell runs."""

    kills: int = 20
    seed: int = 0
    speed: float = 20.0                      # simulated seconds per second
    work_s: tuple[float, float] = (0.3, 2.5)  # s of service between health and the kill
    finish_s: float = 600.0                  # s of wall time the shift may take after the kills

    def __post_init__(self) -> None:
        lo, hi = self.work_s
        if self.kills < 0 or self.speed <= 0 or not 0 <= lo <= hi or self.finish_s <= 0:
            raise FlexbtError("crash options: kills >= 0, speed > 0, 0 <= work_s[0] <= "
                              "work_s[1], finish_s > 0")


class _Served:
    """One ``flexbt serve`` process on a port of its choosing."""

    def __init__(self, db: Path, token: Path, speed: float) -> None:
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "flexbt", "serve", "--port", "0", "--token-file", str(token),
             "--db", str(db), "--speed", f"{speed:g}"],
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        assert self.proc.stderr is not None
        line = self.proc.stderr.readline()
        found = re.search(r"http://127\.0\.0\.1:(\d+)", line)
        if not found:
            self.proc.kill()
            raise FlexbtError(f"flexbt serve did not start: {line.strip()}")
        self.base = f"http://127.0.0.1:{found.group(1)}"

    def request(self, method: str, path: str, body: Any = None) -> tuple[int, Any]:
        return api_request(self.base, _TOKEN, method, path, body)

    def healthy(self, timeout: float = 60.0) -> dict[str, Any]:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            try:
                code, out = self.request("GET", "/api/v1/health")
                if code == 200:
                    return out
            except (urllib.error.URLError, ConnectionError):
                pass
            time.sleep(0.1)
        raise FlexbtError("flexbt serve did not answer its health check")

    def kill(self) -> None:
        self.proc.send_signal(signal.SIGKILL)
        self.proc.wait(timeout=30)

    def stop(self) -> None:
        self.proc.terminate()
        self.proc.wait(timeout=60)


def shift_orders(path: Path) -> list[dict[str, Any]]:
    """A shift file's order bodies: its ``orders`` then its ``arrivals``' (their times dropped)."""
    data = yamlio.plain(yamlio.load(path))
    return list(data.get("orders") or []) + [a["order"] for a in data.get("arrivals") or []]


def bench_crash(options: CrashOptions = CrashOptions(), shift: Path = SHIFT) -> dict[str, Any]:
    """Every figure of the module's docstring."""
    rng = np.random.default_rng(options.seed)
    bodies = shift_orders(shift)
    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        db, token = Path(tmp) / "orders.db", Path(tmp) / "token"
        token.write_text(_TOKEN + "\n")
        server = _Served(db, token, options.speed)
        recovered: list[str] = []
        try:
            server.healthy()
            accepted = [b["id"] for b in bodies
                        if server.request("POST", "/api/v1/orders", b)[0] == 201]
            for _ in range(options.kills):
                time.sleep(float(rng.uniform(*options.work_s)))
                server.kill()
                server = _Served(db, token, options.speed)
                recovered += server.healthy()["recovered_steps"]
            orders = _finish(server, options.finish_s)
        finally:
            if server.proc.poll() is None:
                server.stop()
        from flexbt.orders.queue import OrderQueue

        events = OrderQueue(db).events()
    states = {o["id"]: o["state"] for o in orders}
    completions = Counter((e["order_id"], e["seq"]) for e in events
                          if e["state"] == "completed" and e["seq"] is not None)
    return {
        "kills": options.kills, "orders": len(bodies), "accepted": len(accepted),
        "completed": sum(s == "completed" for s in states.values()),
        "failed": sum(s == "failed" for s in states.values()),
        "lost": sum(states.get(oid) not in _ENDED for oid in accepted),
        "duplicated": sum(n > 1 for n in completions.values()),
        "recovered_steps": len(recovered),
        "failures": {o["id"]: [r for st in o["steps"] for r in st["reasons"]][-1:]
                     for o in orders if o["state"] == "failed"},
        "seed": options.seed, "speed": options.speed,
        "wall_s": round(time.perf_counter() - start, 1),
    }


def _finish(server: _Served, seconds: float) -> list[dict[str, Any]]:
    """Every order once all have ended (or the time is up)."""
    end = time.monotonic() + seconds
    orders: list[dict[str, Any]] = []
    while time.monotonic() < end:
        orders = server.request("GET", "/api/v1/orders")[1]
        if all(o["state"] in _ENDED for o in orders):
            break
        time.sleep(0.5)
    return orders
