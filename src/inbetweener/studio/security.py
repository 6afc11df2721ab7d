"""The studio's guards: who may talk to it, how much, and which files it may touch.

- **Host** (DNS rebinding): a page on another site can point its own domain name at
  127.0.0.1; the browser then sends that name in the ``Host`` header. Every request, HTTP or
  WebSocket, must name one of the studio's own hosts, or it is refused before any handler
  runs (such a page cannot even read the scene).
- **Origin** (cross-site requests): every request that changes something (POST, PUT,
  DELETE, PATCH) and every WebSocket must come from the studio's own page: its ``Origin``
  header must be ``http://`` followed by the request's own (allowed) host. A request that
  reads (GET) and names an Origin must name that one too (a browser names it for a
  cross-site script's requests; a link followed or a page loaded names none).
- **Token** (off this machine): a studio that listens on another interface than loopback
  answers only requests that carry its random token: in the URL it prints (``?token=``,
  as Jupyter does; the page then keeps it in a same-site cookie), in that cookie, or in
  an ``X-Inbetweener-Token`` header; the socket too.
- **Size**: request bodies are bounded (:data:`MAX_BODY`), by their declared length and by
  what actually arrives.
- **Files**: paths from the page are relative to the studio's folder (the scene's); they may
  not leave it, by ``..``, by an absolute path, or through a symbolic link
  (:func:`confined`).

Nothing the page sends is run as code: scenes go through the validator, and the figures'
expressions through :mod:`inbetweener.expr`.
"""

from __future__ import annotations

import hmac
import ipaddress
import json
import os
import socket
from collections.abc import Awaitable, Callable, Iterable, MutableMapping
from http.cookies import CookieError, SimpleCookie
from pathlib import Path
from typing import Any
from urllib.parse import parse_qs

from ..errors import InbetweenerError

__all__ = [
    "LOOPBACK_NAMES",
    "MAX_BODY",
    "Guard",
    "PathError",
    "allowed_hosts",
    "confined",
    "is_loopback",
]

MAX_BODY = 16 * 1024 * 1024  # bytes: a scene of some 400,000 points
LOOPBACK_NAMES = ("127.0.0.1", "localhost", "[::1]")
MUTATING = frozenset({"POST", "PUT", "DELETE", "PATCH"})
TOKEN_COOKIE = "inbetweener-token"

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]


class PathError(InbetweenerError):
    """A path from the page that is not allowed (outside the folder, or malformed)."""


def is_loopback(host: str) -> bool:
    """Whether ``host`` (a name or an address) stays on this machine."""
    name = host.strip("[]")
    if name == "localhost":
        return True
    try:
        return ipaddress.ip_address(name).is_loopback
    except ValueError:
        return False


def _bracketed(host: str) -> str:
    return f"[{host}]" if ":" in host and not host.startswith("[") else host


def allowed_hosts(bind: str, port: int) -> frozenset[str]:
    """The ``Host`` header values the studio answers: its loopback names and the host it
    was bound to, each with and without the port. Bound to every interface (0.0.0.0, ::)
    it also answers this machine's name and any address literal: DNS rebinding needs a
    domain name, and an address cannot be rebound."""
    names = set(LOOPBACK_NAMES) | {_bracketed(bind)}
    if bind in ("0.0.0.0", "::", ""):
        with_names = {socket.gethostname(), socket.getfqdn()}
        names |= {n for n in with_names if n}
    out = set()
    for n in names:
        out.add(n.lower())
        out.add(f"{n.lower()}:{port}")
    return frozenset(out)


def _host_ok(host: str, allowed: frozenset[str], wildcard: bool) -> bool:
    host = host.lower()
    if host in allowed:
        return True
    if not wildcard:
        return False
    name = host.rsplit(":", 1)[0] if not host.endswith("]") else host
    try:
        ipaddress.ip_address(name.strip("[]"))
    except ValueError:
        return False
    return True


class Guard:
    """ASGI middleware that applies the Host, Origin and size rules to every request."""

    def __init__(
        self,
        app: ASGIApp,
        *,
        hosts: Iterable[str],
        wildcard: bool = False,
        max_body: int = MAX_BODY,
        token: str | None = None,
    ) -> None:
        self.app = app
        self.hosts = frozenset(h.lower() for h in hosts)
        self.wildcard = wildcard
        self.max_body = max_body
        self.token = token

    def _token_of(self, scope: Scope, headers: dict[str, str]) -> tuple[bool, bool]:
        """Whether the request carries the token, and whether it came in the URL."""
        if self.token is None:
            return True, False
        want = self.token.encode()

        def same(v: str | None) -> bool:
            return v is not None and hmac.compare_digest(v.encode(), want)

        query = parse_qs(scope.get("query_string", b"").decode("latin-1"))
        if same((query.get("token") or [None])[0]):
            return True, True
        if same(headers.get("x-inbetweener-token")):
            return True, False
        try:
            jar = SimpleCookie(headers.get("cookie", ""))
        except CookieError:
            return False, False
        morsel = jar.get(TOKEN_COOKIE)
        return same(morsel.value if morsel is not None else None), False

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope["headers"]}
        host = headers.get("host", "")
        websocket = scope["type"] == "websocket"
        if not _host_ok(host, self.hosts, self.wildcard):
            await self._refuse(scope, receive, send, 421, f"unknown host {host!r}")
            return
        origin = headers.get("origin")
        checked = websocket or scope.get("method", "GET") in MUTATING or origin is not None
        if checked and origin != f"http://{host}":
            why = "no Origin header" if origin is None else f"foreign origin {origin!r}"
            await self._refuse(scope, receive, send, 403, f"refused: {why}")
            return
        carried, in_url = self._token_of(scope, headers)
        if not carried:
            why = "this studio listens beyond this machine: open the address it printed"
            await self._refuse(scope, receive, send, 403, f"refused: no token ({why})")
            return
        if in_url and not websocket:
            send = self._with_cookie(send)
        if websocket:
            await self.app(scope, receive, send)
            return
        declared = headers.get("content-length")
        if declared is not None:
            try:
                too_big = int(declared) > self.max_body
            except ValueError:
                await self._refuse(scope, receive, send, 400, "bad Content-Length")
                return
            if too_big:
                await self._refuse(scope, receive, send, 413, self._size_text())
                return
        started = False

        async def tracked(message: Message) -> None:
            nonlocal started
            started = started or message["type"] == "http.response.start"
            await send(message)

        try:
            await self.app(scope, self._bounded(receive), tracked)
        except BodyTooLarge:
            if started:
                raise
            await self._refuse(scope, receive, send, 413, self._size_text())

    def _with_cookie(self, send: Send) -> Send:
        """Keep the token the URL carried in a cookie of this site only, for the page's
        own requests (the URL can then be shared without the token)."""
        cookie = f"{TOKEN_COOKIE}={self.token}; Path=/; HttpOnly; SameSite=Strict"

        async def with_cookie(message: Message) -> None:
            if message["type"] == "http.response.start":
                message["headers"] = [*message.get("headers", []), (b"set-cookie", cookie.encode())]
            await send(message)

        return with_cookie

    def _size_text(self) -> str:
        return f"the request is larger than {self.max_body // (1024 * 1024)} MiB"

    def _bounded(self, receive: Receive) -> Receive:
        seen = 0

        async def bounded() -> Message:
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > self.max_body:
                    raise BodyTooLarge(self._size_text())
            return message

        return bounded

    async def _refuse(
        self, scope: Scope, receive: Receive, send: Send, status: int, text: str
    ) -> None:
        if scope["type"] == "websocket":
            await receive()  # websocket.connect
            await send({"type": "websocket.close", "code": 1008, "reason": text[:120]})
            return
        body = json.dumps({"error": {"message": text}}).encode()
        await send(
            {
                "type": "http.response.start",
                "status": status,
                "headers": [
                    (b"content-type", b"application/json"),
                    (b"content-length", str(len(body)).encode()),
                ],
            }
        )
        await send({"type": "http.response.body", "body": body})


class BodyTooLarge(Exception):
    """A body that grew past the limit while it arrived (no Content-Length was given)."""


def confined(root: Path, relative: str, *, suffixes: Iterable[str] | None = None) -> Path:
    """The real path of ``relative`` inside ``root``, or :class:`PathError`.

    Refused: an empty or absolute path, a NUL byte, ``..`` that climbs out, a symbolic link
    (anywhere on the way) that leads out, and a suffix not in ``suffixes``. The file need
    not exist, but its folder must, inside ``root``.
    """
    if not isinstance(relative, str) or not relative.strip():
        raise PathError("give a file name")
    if "\x00" in relative or len(relative) > 1000:
        raise PathError("that is not a file name")
    if any(len(part.encode("utf-8", "surrogatepass")) > 255 for part in relative.split("/")):
        raise PathError("that is not a file name: a part of it is longer than 255 bytes")
    if os.path.isabs(relative) or relative.startswith(("/", "\\")) or ":" in relative[:3]:
        raise PathError(f"{relative}: give a path inside the scene's folder, not an absolute one")
    base = Path(os.path.realpath(root))
    target = Path(os.path.realpath(base / relative))
    if target != base and base not in target.parents:
        raise PathError(f"{relative}: is outside the scene's folder {base}")
    if target == base or target.is_dir():
        raise PathError(f"{relative}: is a folder; give a file name")
    if not target.parent.is_dir():
        raise PathError(f"{relative}: the folder {target.parent.name} does not exist")
    if suffixes is not None:
        allowed = tuple(s.lower() for s in suffixes)
        if not target.name.lower().endswith(allowed):
            raise PathError(f"{relative}: expected a name ending in {' or '.join(allowed)}")
        if target.name.lower().endswith(".studio-journal.json"):
            raise PathError(f"{relative}: is the name of an autosave journal; choose another")
    return target
