"""Reading JSON with errors that name the file and the place inside it."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

from ..errors import InbetweenerError

__all__ = ["FormatError", "dumps_readable", "read_json", "where"]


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


def read_json(source: str | os.PathLike[str]) -> Any:
    """Parse a JSON file; syntax errors become FormatError with line and column."""
    path = Path(source)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FormatError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise FormatError(f"{path}: is a folder, not a JSON file") from None
    except UnicodeDecodeError as exc:
        raise FormatError(f"{path}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    except OSError as exc:
        raise FormatError(f"{path}: cannot read ({exc.strerror})") from None
    try:
        return json.loads(text, parse_constant=_reject_constant)
    except json.JSONDecodeError as exc:
        raise FormatError(f"{path}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}") from None
    except ValueError as exc:
        raise FormatError(f"{path}: {exc}") from None


def finite_number(value: Any) -> bool:
    return (
        isinstance(value, (int, float))
        and not isinstance(value, bool)
        and math.isfinite(float(value))
    )


def _flat(value: Any) -> bool:
    return isinstance(value, (list, tuple)) and not any(
        isinstance(v, (list, tuple, dict)) for v in value
    )


def dumps_readable(obj: Any, *, indent: int = 1) -> str:
    """JSON for people: nested objects indented by ``indent`` spaces, but every list of plain
    values (a point ``[x, y, "kind"]``, a list of indices) on one line, so that a drawing
    reads and diffs one point per line. Non-finite numbers are refused (ValueError)."""

    def encode(value: Any, level: int) -> str:
        pad, inner = " " * (indent * level), " " * (indent * (level + 1))
        if isinstance(value, dict):
            if not value:
                return "{}"
            items = [
                f"{inner}{json.dumps(str(k))}: {encode(v, level + 1)}" for k, v in value.items()
            ]
            return "{\n" + ",\n".join(items) + "\n" + pad + "}"
        if isinstance(value, (list, tuple)):
            if _flat(value):
                return json.dumps(list(value), allow_nan=False)
            items = [inner + encode(v, level + 1) for v in value]
            return "[\n" + ",\n".join(items) + "\n" + pad + "]"
        return json.dumps(value, allow_nan=False)

    return encode(obj, 0) + "\n"
