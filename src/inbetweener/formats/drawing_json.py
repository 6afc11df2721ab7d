"""The drawing file format: JSON, versioned, exact round trip (SPEC section 1).

.. code-block:: json

    {"format": "inbetweener/drawing", "version": 1,
     "points": [[0, 0, "start"], [10, 5, "smooth"], [20, 0, "end"]],
     "closed": []}

``points`` are (x, y, kind) rows with kinds ``start``, ``smooth``, ``corner``, ``end``;
a row may end with the point's width factor, (x, y, kind, width): the line weight there as
a multiple of the stroke's style width (rows without one: 1). ``closed`` lists the indices
of closed strokes (optional). Coordinates are written with Python's shortest exact float
repr, so save-then-load gives back the same bits.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._types import FloatArray
from ..core.drawing import MAX_WIDTH_FACTOR, Drawing, DrawingError, PointKind
from .atomic import write_text_atomic
from .jsonio import COORD_LIMIT, FormatError, finite_number, read_json, short_json, where

__all__ = [
    "DRAWING_FORMAT",
    "DRAWING_VERSION",
    "drawing_from_json",
    "drawing_to_json",
    "load_drawing",
    "parse_point_rows",
    "point_rows",
    "save_drawing",
]

DRAWING_FORMAT = "inbetweener/drawing"
DRAWING_VERSION = 1


def parse_point_rows(
    rows: Any,
    closed: Any,
    *,
    source: str,
    path: list[str | int],
    locate: Callable[[list[str | int]], str] = where,
) -> Drawing:
    """Validate (x, y, kind) rows, each with an optional fourth element, the point's width
    factor (lists, or tuples as a validated model holds them) at ``path`` of ``source``
    into a Drawing, or FormatError.

    ``locate`` writes a JSON path as the message shows it (``where`` by default)."""
    loc = f"{source}: {locate(path)}"
    if not isinstance(rows, list) or not rows:
        raise FormatError(f"{loc}: expected a non-empty list of [x, y, kind] rows")
    checked = _well_formed(rows)
    kinds = {k.value for k in PointKind}
    for i, row in enumerate(rows if checked is None else ()):
        if not isinstance(row, (list, tuple)) or len(row) not in (3, 4):
            here = f"{source}: {locate([*path, i])}"  # written only when it is needed
            raise FormatError(f"{here}: expected [x, y, kind], got {json.dumps(row)}")
        if len(row) == 4 and (not finite_number(row[3]) or not 0 <= row[3] <= MAX_WIDTH_FACTOR):
            raise FormatError(
                f"{source}: {locate([*path, i, 3])}: expected a width factor, a number in "
                f"0 … {MAX_WIDTH_FACTOR:g}, got {short_json(row[3])}"
            )
        for axis in (0, 1):
            if not finite_number(row[axis]) or abs(row[axis]) > COORD_LIMIT:
                raise FormatError(
                    f"{source}: {locate([*path, i, axis])}: expected a finite number within "
                    f"{COORD_LIMIT:g} of the origin, got {short_json(row[axis])}"
                )
        if not isinstance(row[2], str) or row[2] not in kinds:
            raise FormatError(
                f"{source}: {locate([*path, i, 2])}: unknown point kind {json.dumps(row[2])}; "
                f"expected one of {', '.join(sorted(kinds))}"
            )
    if closed is None:
        closed = []
    cpath: list[str | int] = [*path[:-1], "closed"] if path else ["closed"]
    if not isinstance(closed, list) or not all(
        isinstance(c, int) and not isinstance(c, bool) for c in closed
    ):
        raise FormatError(f"{source}: {locate(cpath)}: expected a list of stroke indices")
    try:
        if checked is not None:
            return Drawing.from_arrays(checked[0], checked[1], closed=closed, widths=checked[2])
        return Drawing.from_rows(rows, closed=closed)
    except DrawingError as exc:
        raise FormatError(f"{loc}: {exc}") from None


_CODES = {k.value: k.code for k in PointKind}


def _well_formed(
    rows: list[Any],
) -> tuple[FloatArray, NDArray[np.int8], FloatArray | None] | None:
    """The coordinates, kind codes and width factors (None: no row has one) of rows that
    are all ``[x, y, kind]`` (or all ``[x, y, kind, width]``) with finite numbers within
    :data:`COORD_LIMIT` and known kinds, checked a column at a time (a drawing of thousands
    of points in a fraction of a millisecond); None if any row is not, and the row-by-row
    check then names the first one that is wrong (or reads a mixture)."""
    if not set(map(type, rows)) <= {list, tuple}:
        return None
    lengths = set(map(len, rows))
    if lengths == {4}:
        base = _well_formed([row[:3] for row in rows])
        ws = [row[3] for row in rows]
        if base is None or not set(map(type, ws)) <= {int, float}:
            return None
        factors = np.array(ws, dtype=np.float64)
        if not (np.isfinite(factors).all() and (factors >= 0).all()):
            return None
        if factors.max() > MAX_WIDTH_FACTOR:
            return None
        return base[0], base[1], factors
    if lengths != {3}:
        return None
    xs, ys, names = zip(*rows, strict=True)
    if not {type(v) for v in xs}.union(map(type, ys)) <= {int, float}:  # no bool, no text
        return None
    try:
        xy = np.column_stack([np.array(xs, dtype=np.float64), np.array(ys, dtype=np.float64)])
    except OverflowError:
        return None
    if not np.isfinite(xy).all() or np.abs(xy).max() > COORD_LIMIT:
        return None
    if not set(map(type, names)) <= {str}:
        return None
    codes = list(map(_CODES.get, names))
    if None in codes:
        return None
    return xy, np.array(codes, dtype=np.int8), None


def drawing_from_json(obj: Any, *, source: str = "<data>") -> Drawing:
    if not isinstance(obj, dict):
        raise FormatError(f"{source}: expected a JSON object with 'points'")
    fmt = obj.get("format", DRAWING_FORMAT)
    if fmt != DRAWING_FORMAT:
        raise FormatError(f"{source}: format: expected {DRAWING_FORMAT!r}, got {fmt!r}")
    version = obj.get("version", DRAWING_VERSION)
    if version != DRAWING_VERSION:
        raise FormatError(
            f"{source}: version: this inbetweener reads version {DRAWING_VERSION}, "
            f"the file is version {version!r}"
        )
    unknown = sorted(set(obj) - {"format", "version", "points", "closed"})
    if unknown:
        raise FormatError(f"{source}: {unknown[0]}: unknown field; expected points, closed")
    return parse_point_rows(obj.get("points"), obj.get("closed"), source=source, path=["points"])


def point_rows(drawing: Drawing) -> list[list[Any]]:
    """The drawing's rows as JSON: [x, y, kind], each with its width factor where the
    drawing carries them."""
    if drawing.widths is None:
        return [[x, y, kind] for x, y, kind in drawing.rows()]
    return [
        [x, y, kind, w]
        for (x, y, kind), w in zip(drawing.rows(), drawing.widths.tolist(), strict=True)
    ]


def drawing_to_json(drawing: Drawing) -> dict[str, Any]:
    return {
        "format": DRAWING_FORMAT,
        "version": DRAWING_VERSION,
        "points": point_rows(drawing),
        "closed": [i for i, c in enumerate(drawing.closed) if c],
    }


def load_drawing(path: str | os.PathLike[str]) -> Drawing:
    """Read a drawing file; errors name the file and the place inside it."""
    return drawing_from_json(read_json(path), source=str(path))


def save_drawing(drawing: Drawing, path: str | os.PathLike[str]) -> None:
    """Write a drawing file atomically (never half-written); coordinates beyond the files'
    range (see :data:`COORD_LIMIT`) are refused, since they could not be read back."""
    far = np.flatnonzero(np.abs(drawing.points).max(axis=1) > COORD_LIMIT)
    if len(far):
        i = int(far[0])
        raise FormatError(
            f"{path}: point {i} at {drawing.points[i].tolist()} is more than {COORD_LIMIT:g} "
            "from the origin; drawing files hold coordinates within that range"
        )
    obj = drawing_to_json(drawing)
    lines = ",\n    ".join(json.dumps(row) for row in obj["points"])
    text = (
        f'{{"format": {json.dumps(obj["format"])}, "version": {obj["version"]},\n'
        f' "points": [\n    {lines}\n ],\n "closed": {json.dumps(obj["closed"])}}}\n'
    )
    write_text_atomic(path, text)
