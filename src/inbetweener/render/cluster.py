"""A Dask scheduler's address, checked in seconds before any work.

``--dask`` takes ``local`` (a cluster of two worker processes started here), ``HOST:PORT``
or ``tcp://HOST:PORT``. Anything else is refused in one line: another scheme (``http://``
is the dashboard's; ``inproc://`` works only inside one process; ``tls://`` needs
certificates that only a Python caller can give; ``ucx://`` needs its own transport), a
missing port, an empty address. The scheduler is then asked, over a plain socket with a
timeout, for the first bytes a Dask scheduler sends (its handshake, which starts with its
length): a closed port, a silent host or a server that speaks another protocol (an HTTP
server's reply would read as a message of 3 EiB) is refused before a client is made.
"""

from __future__ import annotations

import socket
import struct
from urllib.parse import urlsplit

from ..errors import OptionError

__all__ = ["CONNECT_SECONDS", "check_dask_address"]

CONNECT_SECONDS = 5.0
_DEFAULT_PORT = 8786
_HANDSHAKE_MAX = 1 << 20  # a scheduler's handshake is a few hundred bytes

_OTHER_SCHEMES = {
    "http": "a web address (the dashboard's, port 8787); the scheduler's is tcp://HOST:8786",
    "https": "a web address (the dashboard's); the scheduler's is tcp://HOST:8786",
    "inproc": "inproc:// reaches a scheduler in the same process only",
    "tls": "tls:// needs certificates (a security context) the command line does not set; "
    "use tcp://, or call render() from Python with your own distributed.Client",
    "ucx": "ucx:// needs the UCX transport; use tcp://",
    "ws": "ws:// is not supported; use tcp://",
    "wss": "wss:// is not supported; use tcp://",
}


def check_dask_address(address: str, *, timeout: float = CONNECT_SECONDS) -> str:
    """``address`` as ``tcp://HOST:PORT`` (or ``"local"``), refused in one line naming what
    is wrong unless a Dask scheduler answers there within ``timeout`` seconds."""
    text = address.strip()
    if text == "local":
        return text
    if not text:
        raise OptionError("--dask: an empty address; give tcp://HOST:PORT, HOST:PORT or local")
    scheme, sep, rest = text.partition("://")
    if not sep:
        scheme, rest = "tcp", text
    scheme = scheme.lower()
    if scheme != "tcp":
        why = _OTHER_SCHEMES.get(
            scheme, f"the scheme {scheme}:// is not a Dask scheduler's; expected tcp://HOST:PORT"
        )
        raise OptionError(f"--dask {address}: {why}")
    try:
        parts = urlsplit(f"tcp://{rest}")
        host, port = parts.hostname, parts.port
    except ValueError as exc:
        raise OptionError(f"--dask {address}: {exc}; expected tcp://HOST:PORT") from None
    if not host or parts.path or parts.query or parts.fragment:
        raise OptionError(f"--dask {address}: expected tcp://HOST:PORT")
    if port is None:
        raise OptionError(
            f"--dask {address}: no port; a scheduler listens on {_DEFAULT_PORT} unless told "
            f"otherwise: tcp://{host}:{_DEFAULT_PORT}"
        )
    _probe(address, host, port, timeout)
    return f"tcp://{parts.netloc}"


def _probe(address: str, host: str, port: int, timeout: float) -> None:
    try:
        with socket.create_connection((host, port), timeout=timeout) as sock:
            head = b""
            while len(head) < 8:
                more = sock.recv(8 - len(head))
                if not more:
                    break
                head += more
    except socket.gaierror as exc:
        raise OptionError(f"--dask {address}: unknown host {host!r} ({exc.strerror})") from None
    except TimeoutError:
        raise OptionError(
            f"--dask {address}: no Dask scheduler answered within {timeout:g} s"
        ) from None
    except OSError as exc:
        raise OptionError(f"--dask {address}: cannot connect ({exc.strerror or exc})") from None
    if len(head) < 8:
        raise OptionError(
            f"--dask {address}: the server closed the connection; not a Dask scheduler"
        )
    (size,) = struct.unpack("<Q", head)
    if not 0 < size <= _HANDSHAKE_MAX:
        raise OptionError(
            f"--dask {address}: the server there does not speak Dask's protocol (its first bytes "
            f"{head!r} are not a scheduler's handshake)"
        )
