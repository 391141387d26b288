"""api_request: one request to a ``flexbt serve`` API, as its HTTP status and JSON body."""

from __future__ import annotations

import json
import urllib.error
import urllib.request
from typing import Any


def api_request(base: str, token: str, method: str, path: str, body: Any = None,
                timeout: float = 30.0) -> tuple[int, Any]:
    """``(status, JSON)`` for a 2xx or an HTTP error alike; a server that cannot be reached
    raises ``urllib.error.URLError`` (the caller says what that means to it)."""
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(base.rstrip("/") + path, data=data, method=method,
                                 headers={"Authorization": f"Bearer {token}",
                                          "Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=timeout) as resp:
            return resp.status, json.loads(resp.read() or b"null")
    except urllib.error.HTTPError as exc:
        return exc.code, json.loads(exc.read() or b"null")
