"""The studio's web application: the page, its static files, the API and the live socket."""

from __future__ import annotations

import asyncio
import json
from importlib import resources
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.middleware import Middleware
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.types import ASGIApp, Message, Receive, Scope, Send
from starlette.websockets import WebSocket, WebSocketDisconnect

from ..errors import InbetweenerError
from .api import Api, BadRequest
from .geometry import located
from .security import MAX_BODY, Guard
from .workspace import Workspace

__all__ = ["create_app", "static_folder"]

# The page loads only what the package serves: no script, style, font or image from elsewhere.
_CSP = (
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' blob: data:; "
    "connect-src 'self'; font-src 'self'; object-src 'none'; base-uri 'none'; "
    "frame-ancestors 'none'; form-action 'none'"
)
_HEADERS = [
    (b"content-security-policy", _CSP.encode()),
    (b"x-content-type-options", b"nosniff"),
    (b"referrer-policy", b"no-referrer"),
    (b"x-frame-options", b"DENY"),
    (b"cache-control", b"no-store"),
]


def static_folder() -> Path:
    return Path(str(resources.files("inbetweener").joinpath("studio/static")))


class _Headers:
    """Adds the security headers to every HTTP answer."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return

        async def with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                message["headers"] = [*message.get("headers", []), *_HEADERS]
            await send(message)

        await self.app(scope, receive, with_headers)


async def _live(api: Api, websocket: WebSocket) -> None:
    """Slider redraws and previews. A message {id, kind: analog|turn, layer, shot, values,
    doc?} is answered with one binary message (a JSON header {id, layer} and the float32
    points, see :func:`.geometry.encode_layer_binary`); {id, kind: preview, frames, ticks,
    doc?} with a text message {id, preview}, the answer of POST /api/preview; a refusal with
    a text message {id, error}. The document is sent only when it changed. Requests are
    answered in parallel, in any order."""
    await websocket.accept()
    state: dict[str, Any] = {"doc": None}
    loop = asyncio.get_running_loop()
    tasks: set[asyncio.Task[None]] = set()

    async def answer(msg: dict[str, Any], doc: Any) -> None:
        try:
            layer, shot = int(msg.get("layer", 0)), int(msg.get("shot", 0))
            if msg.get("kind") == "preview":
                out = await loop.run_in_executor(None, api.preview_of, doc, msg)
                await websocket.send_text(json.dumps({"id": msg.get("id"), "preview": out}))
                return
            values = msg.get("values") or {}
            if not isinstance(values, dict):
                raise ValueError("values: expected an object")
            fn = api.sweeps.turn_binary if msg.get("kind") == "turn" else api.live.analog_binary
            extra = {"id": msg.get("id")}
            data = await loop.run_in_executor(None, fn, doc, layer, shot, values, extra)
            await websocket.send_bytes(data)
        except InbetweenerError as exc:
            await websocket.send_text(
                json.dumps({"id": msg.get("id"), "error": located(exc, source="scene")})
            )
        except (TypeError, ValueError, BadRequest) as exc:
            error = {"id": msg.get("id"), "error": {"message": str(exc)}}
            await websocket.send_text(json.dumps(error))

    try:
        while True:
            text = await websocket.receive_text()
            try:
                msg = json.loads(text)
                if not isinstance(msg, dict):
                    raise ValueError("expected an object")
            except ValueError as exc:
                await websocket.send_text(json.dumps({"error": {"message": str(exc)}}))
                continue
            if "doc" in msg:
                state["doc"] = msg["doc"]
            task = asyncio.create_task(answer(msg, state["doc"]))
            tasks.add(task)
            task.add_done_callback(tasks.discard)
    except WebSocketDisconnect:
        for task in tasks:
            task.cancel()


def create_app(
    workspace: Workspace,
    *,
    hosts: frozenset[str],
    wildcard: bool = False,
    max_body: int = MAX_BODY,
    token: str | None = None,
) -> ASGIApp:
    """The studio for ``workspace``, answering only requests for ``hosts`` (and, with a
    ``token``, only those that carry it)."""
    api = Api(workspace)
    static = static_folder()
    e = api.endpoint
    routes = [
        Route("/", _index(static)),
        Route("/api/ping", e("ping")),
        Route("/api/session", e("session")),
        Route("/api/open", e("open_file"), methods=["POST"]),
        Route("/api/save", e("save"), methods=["POST"]),
        Route("/api/journal", e("journal_get"), methods=["GET"]),
        Route("/api/journal", e("journal_put"), methods=["PUT"]),
        Route("/api/journal", e("journal_patch"), methods=["PATCH"]),
        Route("/api/journal", e("journal_delete"), methods=["DELETE"]),
        Route("/api/smooth", e("smooth"), methods=["POST"]),
        Route("/api/fit", e("fit"), methods=["POST"]),
        Route("/api/preview", e("preview"), methods=["POST"]),
        Route("/api/frames", e("frames"), methods=["POST"]),
        Route("/api/align", e("align"), methods=["POST"]),
        Route("/api/sheet", e("sheet"), methods=["POST"]),
        Route("/api/pots", e("pots"), methods=["POST"]),
        Route("/api/sweep", e("sweep"), methods=["POST"]),
        Route("/api/export", e("export"), methods=["POST"]),
        Route("/api/jobs/{job_id}", e("job")),
        Route("/api/jobs/{job_id}/cancel", e("job_cancel"), methods=["POST"]),
        WebSocketRoute("/ws/live", lambda ws: _live(api, ws)),
        Mount("/static", StaticFiles(directory=static), name="static"),
    ]
    app = Starlette(routes=routes, middleware=[Middleware(_Headers)])
    app.state.api = api
    return Guard(app, hosts=hosts, wildcard=wildcard, max_body=max_body, token=token)


def _index(static: Path) -> Any:
    from starlette.responses import HTMLResponse

    async def index(request: Any) -> HTMLResponse:
        return HTMLResponse((static / "index.html").read_text(encoding="utf-8"))

    return index
