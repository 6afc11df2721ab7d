"""Write files so that an interrupted write never leaves a broken file under the final name.

A file is written under a hidden temporary name beside its final one, ``.NAME.HOST-PID-XXXX
.part``, and renamed when complete. The name says which process on which machine writes
it, so a rerun can remove what a killed render left behind without touching the files that
another live process (here, or on another machine of a render farm) is still writing.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import stat
import tempfile
from collections.abc import Iterator
from pathlib import Path

from ..errors import OutputError

__all__ = [
    "atomic_path",
    "check_output_file",
    "check_writable",
    "file_kind",
    "remove_stale_parts",
    "write_text_atomic",
]

_OUTPUT_ERRNOS = {
    errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM, errno.EIO, errno.EFBIG,
    errno.ENAMETOOLONG, errno.EISDIR, errno.ENOTDIR,
}  # fmt: skip
_NAME_IN_PART = 100  # bytes of the final name kept in a temporary's (names are at most 255)
# The host name as socket.gethostname() gives it, without importing socket (10 ms at start).
_NODE = os.uname().nodename if hasattr(os, "uname") else os.environ.get("COMPUTERNAME", "")
_HOST = re.sub(r"[^A-Za-z0-9_]", "_", _NODE)[:40] or "host"
_PART = re.compile(r"^\.(?P<name>.+)\.(?P<host>[A-Za-z0-9_]+)-(?P<pid>\d+)-[^.]*\.part(\.\w+)?$")


@contextlib.contextmanager
def atomic_path(final: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``final``; rename it onto ``final`` only on success."""
    target = Path(final)
    try:
        fd, tmp_name = tempfile.mkstemp(
            prefix=f".{_short(target.name)}.{_HOST}-{os.getpid()}-",
            suffix=f".part{target.suffix}",
            dir=target.parent or ".",
        )
    except OSError as exc:
        if exc.errno in _OUTPUT_ERRNOS:
            raise OutputError(f"{target}: cannot be written ({exc.strerror})") from None
        raise
    os.close(fd)
    tmp = Path(tmp_name)
    # mkstemp makes the file private; give the result the usual permissions (umask applies).
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    try:
        yield tmp
        _refuse_special(target)  # a device or a FIFO made there meanwhile is not replaced
        os.replace(tmp, target)
    except OSError as exc:
        if exc.errno in _OUTPUT_ERRNOS:
            raise OutputError(f"{target}: cannot be written ({exc.strerror})") from None
        raise
    finally:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()


def check_writable(
    final: str | os.PathLike[str], folder: str | os.PathLike[str] | None = None
) -> None:
    """Refuse, before any work, a ``final`` file that cannot be written: a temporary of the
    same kind is made in ``folder`` (default: beside ``final``) and removed at once."""
    target = Path(final)
    where = Path(folder) if folder is not None else (target.parent or Path("."))
    try:
        fd, name = tempfile.mkstemp(
            prefix=f".{_short(target.name)}.{_HOST}-{os.getpid()}-", suffix=".part", dir=where
        )
    except OSError as exc:
        raise OutputError(f"{target}: cannot be written in {where} ({exc.strerror})") from None
    os.close(fd)
    os.unlink(name)


def _short(name: str) -> str:
    """``name`` as a temporary's name holds it: its first 100 bytes (a temporary's name
    must fit in 255 bytes too)."""
    raw = os.fsencode(name)
    if len(raw) <= _NAME_IN_PART:
        return name
    return os.fsdecode(raw[:_NAME_IN_PART]).rstrip("\udcff")


def file_kind(mode: int) -> str:
    """What a file of ``mode`` is, for messages: a folder, a device, a FIFO, a socket."""
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def _refuse_special(target: Path) -> None:
    try:
        mode = os.stat(target).st_mode
    except FileNotFoundError:
        return
    except OSError as exc:
        raise OutputError(f"{target}: cannot be written ({exc.strerror})") from None
    if not stat.S_ISREG(mode):
        raise OutputError(
            f"{target}: is {file_kind(mode)}; an output is a regular file, and this is never "
            "replaced: choose another name"
        )


def check_output_file(final: str | os.PathLike[str]) -> None:
    """Refuse, before any work, a file output that cannot be written: a folder, a device, a
    FIFO or a socket of that name, a folder that does not exist, a name too long, a
    read-only place."""
    target = Path(final)
    if len(os.fsencode(target.name)) > 255:
        raise OutputError(
            f"{target}: the name is {len(os.fsencode(target.name))} bytes long; file names "
            "are at most 255"
        )
    if str(target).endswith(("/", "\\")):
        raise OutputError(f"{target}: names a folder; give a file name")
    _refuse_special(target)
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise OutputError(f"{target}: the folder {folder} does not exist")
    check_writable(target)


def write_text_atomic(final: str | os.PathLike[str], text: str) -> None:
    with atomic_path(final) as tmp:
        tmp.write_text(text, encoding="utf-8")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # somebody else's process: alive unless a zombie
        pass
    # A zombie (ended, not yet reaped: a killed render's workers may wait a while for it)
    # writes nothing more. Linux names its state after the command's name in parentheses.
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            stat = f.read()
    except OSError:  # no /proc (not Linux): alive, as far as can be told
        return True
    return stat[stat.rfind(b")") + 2 : stat.rfind(b")") + 3] != b"Z"


def remove_stale_parts(folder: str | os.PathLike[str], *, name: str | None = None) -> int:
    """Remove the temporary files in ``folder`` (of the output ``name`` only, if given) that
    processes of this machine which are no longer alive left behind; returns how many.
    Files of live processes, of other machines, and everything else stay."""
    removed = 0
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return 0
    for entry in entries:
        m = _PART.match(entry.name)
        if m is None or m["host"] != _HOST or (name is not None and m["name"] != _short(name)):
            continue
        if _alive(int(m["pid"])):
            continue
        with contextlib.suppress(OSError):
            os.unlink(entry.path)
            removed += 1
    return removed
