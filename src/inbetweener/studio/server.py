"""Starting the studio: a socket on this machine, the app, uvicorn, and the URL printed."""

from __future__ import annotations

import logging
import secrets
import socket
import sys
import webbrowser
from pathlib import Path

import click

from ..errors import OptionError
from .security import MAX_BODY, allowed_hosts, is_loopback
from .workspace import Workspace

__all__ = ["bind", "serve"]


def bind(host: str, port: int) -> socket.socket:
    """A listening socket on ``host``:``port`` (port 0: a free one)."""
    family = socket.AF_INET6 if ":" in host.strip("[]") else socket.AF_INET
    # IPPROTO_TCP named explicitly: asyncio then sets TCP_NODELAY on every connection (with
    # protocol 0 it does not, and each answer waits some 40 ms for a delayed ACK).
    sock = socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((host.strip("[]"), port))
    except OSError as exc:
        sock.close()
        raise OptionError(f"cannot listen on {host}:{port}: {exc.strerror}") from None
    sock.listen(64)
    sock.set_inheritable(True)
    return sock


HEADER_SECONDS = 10.0  # a request's head (its line and headers) must be whole this soon


def _protocol() -> type:
    """uvicorn's HTTP protocol, closing a connection whose request head is not whole within
    :data:`HEADER_SECONDS` of the connection or of the previous answer (uvicorn has no such
    timeout: half-sent requests would be held open for ever)."""
    import asyncio

    import h11
    from uvicorn.protocols.http.h11_impl import H11Protocol

    class HeaderTimeout(H11Protocol):
        _head_timer: asyncio.TimerHandle | None = None

        def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
            super().connection_made(transport)
            self._arm()

        def on_response_complete(self) -> None:
            super().on_response_complete()
            self._arm()

        def connection_lost(self, exc: Exception | None) -> None:
            if self._head_timer is not None:
                self._head_timer.cancel()
            super().connection_lost(exc)

        def _arm(self) -> None:
            if self._head_timer is not None:
                self._head_timer.cancel()
            self._head_timer = self.loop.call_later(HEADER_SECONDS, self._late)

        def _late(self) -> None:
            self._head_timer = None
            upgraded = self.transport.get_protocol() is not self  # now a WebSocket's
            if not upgraded and self.conn.their_state is h11.IDLE:
                self.transport.close()

    return HeaderTimeout


def serve(
    scene: Path | None,
    *,
    host: str = "127.0.0.1",
    port: int = 0,
    open_browser: bool = False,
) -> None:
    """Serve the studio on ``scene`` (None: the bundled example) until interrupted."""
    import uvicorn

    from .app import create_app

    if scene is not None and scene.is_dir():
        raise OptionError(f"{scene}: is a folder; give a scene file (it may not exist yet)")
    if scene is not None and not scene.parent.resolve().is_dir():
        raise OptionError(f"{scene}: the folder {scene.parent} does not exist")
    workspace = Workspace.for_scene(scene)
    sock = bind(host, port)
    actual = sock.getsockname()[1]
    wildcard = host in ("0.0.0.0", "::")
    # Off this machine every request must carry a random token, printed in the URL.
    token = None if is_loopback(host) else secrets.token_urlsafe(24)
    app = create_app(workspace, hosts=allowed_hosts(host, actual), wildcard=wildcard, token=token)
    shown = "127.0.0.1" if wildcard or is_loopback(host) else host
    url = f"http://{shown if ':' not in shown else f'[{shown}]'}:{actual}/"
    if token is not None:
        url += f"?token={token}"
        click.echo(
            f"warning: the studio listens on {host}, not only on this machine: anyone who can "
            f"reach it and has the address below (its token) can read and write scenes in "
            f"{workspace.root}",
            err=True,
        )
    what = workspace.path or "the bundled example (save it under a name of your own)"
    # On stderr, as every command's messages (stdout is for data only).
    click.echo(f"inbetweener studio: {what} in {workspace.root}", err=True)
    click.echo(f"open {url}  (Ctrl+C stops the studio)", err=True)
    sys.stderr.flush()
    config = uvicorn.Config(
        app,
        log_level="warning",
        ws_max_size=MAX_BODY,
        ws_per_message_deflate=False,  # live redraws are sent as they are: no time compressing
        h11_max_incomplete_event_size=64 * 1024,
        http=_protocol(),
        lifespan="off",
    )
    server = uvicorn.Server(config)
    if open_browser:
        webbrowser.open(url)
    logging.getLogger("uvicorn.error").setLevel(logging.WARNING)
    server.run(sockets=[sock])
