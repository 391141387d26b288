"""MesLink: orders pulled from a manufacturing execution system, each job's state posted back.

Every ``interval`` seconds: ``GET {url}/api/v1/orders/active`` (a JSON list of orders, or
``{"orders": [...]}``) and each order submitted (a repeat is the same order: submissions are
idempotent); whenever an order's state changes, ``POST {url}/api/v1/jobs/{id}/response`` with
``{"id", "state", "reason", "steps", "updated"}`` (an order the cell refused: state
``rejected`` and its field errors). An MES that cannot be reached is tried again at the next
poll; the cell goes on.
"""

from __future__ import annotations

import json
import threading
import urllib.error
import urllib.request
from typing import Any


class MesLink:
    """Polls ``url`` for orders and reports back, in a thread of its own."""

    def __init__(self, service: Any, url: str, interval: float = 2.0,
                 token: str | None = None) -> None:
        self.service, self.url, self.interval, self.token = service, url.rstrip("/"), \
            interval, token
        self.posted: dict[str, str] = {}  # order id -> the state last reported
        self.errors: list[str] = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, name="flexbt-mes", daemon=True)

    def start(self) -> None:
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        self._thread.join(timeout=10)

    def _loop(self) -> None:
        while not self._stop.is_set():
            try:
                self.poll()
            except (urllib.error.URLError, OSError, ValueError) as exc:
                self.errors = [*self.errors[-9:], f"{type(exc).__name__}: {exc}"]
            self._stop.wait(self.interval)

    def _request(self, method: str, path: str, body: Any = None) -> Any:
        headers = {"Content-Type": "application/json"}
        if self.token:
            headers["Authorization"] = f"Bearer {self.token}"
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(self.url + path, data=data, method=method, headers=headers)
        with urllib.request.urlopen(req, timeout=10) as resp:
            raw = resp.read()
        return json.loads(raw) if raw else None

    def poll(self) -> None:
        """One round: fetch the active orders, submit them, report every change."""
        active = self._request("GET", "/api/v1/orders/active") or []
        if isinstance(active, dict):
            active = active.get("orders", [])
        for body in active:
            code, out = self.service.submit(body)
            oid = body.get("id") if isinstance(body, dict) else None
            if code >= 400 and oid and self.posted.get(str(oid)) != "rejected":
                self._post(str(oid), {"id": oid, "state": "rejected", "reason": "",
                                      "errors": out.get("detail", []), "steps": []})
        for order in self.service.orders(None)[1]:
            if self.posted.get(order["id"]) != order["state"]:
                self._post(order["id"], {"id": order["id"], "state": order["state"],
                                         "reason": order["reason"], "steps": order["steps"],
                                         "updated": order["updated"]})

    def _post(self, oid: str, body: dict[str, Any]) -> None:
        self._request("POST", f"/api/v1/jobs/{oid}/response", body)
        self.posted[oid] = body["state"]
