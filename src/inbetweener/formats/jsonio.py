"""Reading JSON with errors that name the file and the place inside it."""

from __future__ import annotations

import json
import math
import os
import stat
from pathlib import Path
from typing import Any

from ..errors import InbetweenerError

__all__ = [
    "COORD_LIMIT",
    "MAX_BYTES",
    "FormatError",
    "check_input_file",
    "dumps_readable",
    "read_json",
    "short_json",
    "where",
]

COORD_LIMIT = 1e6  # coordinates read from files lie within this distance of the origin
MAX_BYTES = 64_000_000  # the largest drawing or scene file read


class FormatError(InbetweenerError):
    """A file does not hold what its format requires; the message names the file and place."""


def where(path: list[str | int]) -> str:
    """A JSON path like ``shots[2].parts[0].tip`` from its keys and indices."""
    out = ""
    for key in path:
        out += f"[{key}]" if isinstance(key, int) else (f".{key}" if out else key)
    return out or "(top level)"


def _reject_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number JSON allows; write a finite number")


def _finite_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"the number {text[:30]} is too large; numbers must be finite")
    return value


def check_input_file(source: str | os.PathLike[str]) -> os.stat_result:
    """Refuse, without opening it, an input that is not a regular file (a folder, a FIFO or
    a device, which could block or never end) or that does not exist."""
    path = Path(source)
    try:
        info = path.stat()
    except FileNotFoundError:
        raise FormatError(f"{path}: no such file") from None
    except OSError as exc:
        raise FormatError(f"{path}: cannot read ({exc.strerror})") from None
    if stat.S_ISDIR(info.st_mode):
        raise FormatError(f"{path}: is a folder, not a file")
    if not stat.S_ISREG(info.st_mode):
        raise FormatError(f"{path}: is not a regular file (a FIFO or a device is never read)")
    return info


def read_json(source: str | os.PathLike[str], *, max_bytes: int = MAX_BYTES) -> Any:
    """Parse a JSON file; syntax errors become FormatError with line and column.

    Only regular files up to ``max_bytes`` are read (a device such as /dev/zero, or a file
    too large to be a drawing or a scene, is refused before reading), numbers must be
    finite, and nesting is bounded."""
    path = Path(source)
    try:
        info = path.stat()
        if stat.S_ISDIR(info.st_mode):
            raise FormatError(f"{path}: is a folder, not a JSON file")
        if not stat.S_ISREG(info.st_mode):
            raise FormatError(f"{path}: is not a regular file")
        if info.st_size > max_bytes:
            raise FormatError(
                f"{path}: is {info.st_size / 1e6:,.0f} MB; files of more than "
                f"{max_bytes / 1e6:,.0f} MB are refused"
            )
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FormatError(f"{path}: no such file") from None
    except UnicodeDecodeError as exc:
        raise FormatError(f"{path}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    except OSError as exc:
        raise FormatError(f"{path}: cannot read ({exc.strerror})") from None
    try:
        return json.loads(text, parse_constant=_reject_constant, parse_float=_finite_float)
    except json.JSONDecodeError as exc:
        raise FormatError(f"{path}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}") from None
    except RecursionError:
        raise FormatError(f"{path}: the JSON is nested too deeply") from None
    except ValueError as exc:
        raise FormatError(f"{path}: {exc}") from None


def finite_number(value: Any) -> bool:
    """A JSON number that is a finite float (an integer of 310 digits is not: it has no
    float)."""
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:
        return False


def short_json(value: Any, limit: int = 40) -> str:
    """``value`` as JSON for a message, cut to ``limit`` characters (a number of 400 digits
    is said by its length)."""
    text = json.dumps(value)
    if len(text) <= limit:
        return text
    if isinstance(value, int):
        return f"{text[:12]}… ({len(text.lstrip('-'))} digits)"
    return text[:limit] + "…"


def dumps_readable(obj: Any, *, indent: int = 1, width: int = 100) -> str:
    """JSON for people: nested objects indented, but a list or an object of plain values
    (a point ``[x, y, "kind"]``, a key ``[frame, value]``, a style) kept on one line when it
    fits, so drawings read one point per line and diff well. Numbers keep their shortest
    exact form; non-finite ones are refused (ValueError)."""

    def write(v: Any, depth: int) -> str:
        pad = " " * (indent * (depth + 1))
        end = " " * (indent * depth)
        if isinstance(v, tuple):
            v = list(v)
        if isinstance(v, dict):
            flat = json.dumps(v, separators=(", ", ": "), allow_nan=False)
            if all(not isinstance(x, (dict, list)) for x in v.values()) and len(flat) <= width:
                return flat
            items = [f"{pad}{json.dumps(str(k))}: {write(x, depth + 1)}" for k, x in v.items()]
            return "{\n" + ",\n".join(items) + "\n" + end + "}"
        if isinstance(v, list):
            flat = json.dumps(v, separators=(", ", ": "), allow_nan=False)
            if all(not isinstance(x, (dict, list)) for x in v) and len(flat) <= width:
                return flat
            if not v:
                return "[]"
            return "[\n" + ",\n".join(pad + write(x, depth + 1) for x in v) + "\n" + end + "]"
        return json.dumps(v, allow_nan=False)

    return write(obj, 0) + "\n"
