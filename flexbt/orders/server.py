"""The cell's HTTP API (FastAPI, served by uvicorn): orders in, their state and the robots out.

Every ``/api/v1`` request needs ``Authorization: Bearer TOKEN`` (the token read from a file;
there is no default); a body over 1 MB is refused (413) before it is read. Errors name their
field: ``{"detail": [{"field", "message"}]}``. The OpenAPI description is at ``/docs`` (it
holds no data, so it asks for no token).
"""

from __future__ import annotations

import hmac
import json
from pathlib import Path
from typing import Any

from fastapi import APIRouter, Depends, FastAPI, Header, HTTPException, Request
from fastapi.responses import JSONResponse

from flexbt import __version__
from flexbt.errors import FlexbtError
from flexbt.orders.service import OrderService

MAX_BODY = 1 << 20


def read_token(path: str | Path) -> str:
    """The API's token: the file's first line, at least 16 characters."""
    path = Path(path)
    if not path.is_file():
        raise FlexbtError(f"--token-file {path}: no such file (write a secret of 16 or more "
                          "characters into it; there is no default token)")
    token = path.read_text().strip().splitlines()[0].strip() if path.read_text().strip() else ""
    if len(token) < 16:
        raise FlexbtError(f"--token-file {path}: the token must be 16 or more characters")
    return token


class BodyLimit:
    """ASGI middleware: a request body over ``limit`` bytes gets 413, declared or streamed."""

    def __init__(self, app: Any, limit: int = MAX_BODY) -> None:
        self.app, self.limit = app, limit

    async def __call__(self, scope: dict, receive: Any, send: Any) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        declared = dict(scope.get("headers") or []).get(b"content-length")
        if declared is not None and declared.isdigit() and int(declared) > self.limit:
            await _too_large(send, self.limit)
            return
        seen = 0

        async def limited() -> dict:
            nonlocal seen
            message = await receive()
            seen += len(message.get("body", b""))
            if seen > self.limit:
                raise _TooLarge()
            return message

        try:
            await self.app(scope, limited, send)
        except _TooLarge:
            await _too_large(send, self.limit)


class _TooLarge(Exception):
    pass


async def _too_large(send: Any, limit: int) -> None:
    body = json.dumps({"detail": [{"field": "(body)", "message":
                                   f"the body is over {limit} bytes"}]}).encode()
    await send({"type": "http.response.start", "status": 413,
                "headers": [(b"content-type", b"application/json"),
                            (b"content-length", str(len(body)).encode())]})
    await send({"type": "http.response.body", "body": body})


def make_app(service: OrderService, token: str) -> Any:
    """The ASGI app: the API under /api/v1 behind the token, within the body limit."""
    app = FastAPI(title="flexbt cell", version=__version__,
                  description="Work orders for a simulated flexbt cell")

    def authorized(authorization: str | None = Header(default=None)) -> None:
        if authorization is None or not hmac.compare_digest(authorization.encode(),
                                                            f"Bearer {token}".encode()):
            raise HTTPException(401, "send Authorization: Bearer TOKEN (the server's token "
                                "file)", headers={"WWW-Authenticate": "Bearer"})

    api = APIRouter(prefix="/api/v1", dependencies=[Depends(authorized)])

    async def body_of(request: Request) -> tuple[Any, JSONResponse | None]:
        try:
            return json.loads(await request.body()), None
        except (ValueError, UnicodeDecodeError) as exc:
            return None, JSONResponse({"detail": [{"field": "(body)", "message":
                                                   f"not JSON: {exc}"}]}, 422)

    @api.post("/orders")
    async def submit(request: Request) -> JSONResponse:
        body, bad = await body_of(request)
        if bad is not None:
            return bad
        status, out = service.submit(body)
        return JSONResponse(out, status)

    @api.get("/orders")
    def orders(status: str | None = None) -> JSONResponse:
        code, out = service.orders(status)
        return JSONResponse(out, code)

    @api.get("/orders/{oid}")
    def order(oid: str) -> JSONResponse:
        out = service.order(oid)
        return JSONResponse(out if out else {"detail": f"no order '{oid}'"}, 200 if out else 404)

    @api.post("/orders/{oid}/cancel")
    def cancel(oid: str) -> JSONResponse:
        code, out = service.cancel(oid)
        return JSONResponse(out, code)

    @api.patch("/orders/{oid}")
    async def change(oid: str, request: Request) -> JSONResponse:
        body, bad = await body_of(request)
        if bad is not None:
            return bad
        code, out = service.set_priority(oid, body)
        return JSONResponse(out, code)

    @api.get("/robots")
    def robots() -> JSONResponse:
        return JSONResponse(service.robots)

    @api.get("/health")
    def health() -> JSONResponse:
        return JSONResponse(service.health())

    app.include_router(api)
    return BodyLimit(app)  # type: ignore[return-value]
