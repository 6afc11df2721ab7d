"""What the studio's page draws, computed by the core: curves, frames, ticks, figures.

The page never smooths or inbetweens anything itself: it sends points and scenes, and gets
polylines back. Polylines travel as base64 of little-endian float32 (x, y) pairs with a
count per stroke, which is small and quick to decode in the browser.

Errors from the core keep their located messages (``layers[0].shots[1].keys[1]: …``);
:func:`located` splits them into the place (a JSON path the page can point at), the point
index they name, and a kind the page can offer a remedy for (keys that do not correspond:
align them; a reference vector that vanishes).
"""

from __future__ import annotations

import base64
import json
import re
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from .._types import FloatArray
from ..backends.pen import stroke_polylines
from ..backends.weight import profiled, stroke_weights
from ..core.drawing import CORNER, END, SMOOTH, START, Drawing, DrawingError
from ..core.smooth import DEFAULT_METHOD, METHODS, smooth
from ..errors import InbetweenerError
from ..formats.jsonio import COORD_LIMIT
from ..frame import Frame, Layer
from ..style import Style

__all__ = [
    "encode_frame",
    "encode_layer",
    "encode_layer_binary",
    "encode_lines",
    "located",
    "motion_ticks",
    "smooth_rows",
    "style_css",
]

KIND_CODES = {"start": START, "smooth": SMOOTH, "corner": CORNER, "end": END}
_TOKEN = re.compile(r"\.?([A-Za-z_][A-Za-z0-9_]*)|\[(\d+)\]")


def b64(values: FloatArray) -> str:
    return base64.b64encode(np.ascontiguousarray(values, dtype="<f4").tobytes()).decode("ascii")


def encode_lines(lines: Sequence[FloatArray]) -> dict[str, Any]:
    """Polylines as one base64 float32 block and the number of points of each."""
    counts = [len(line) for line in lines]
    block = np.concatenate(lines) if lines else np.zeros((0, 2))
    return {"xy": b64(block), "counts": counts}


def _css(rgba: tuple[float, float, float, float] | None) -> str | None:
    if rgba is None:
        return None
    r, g, b, a = rgba
    return f"rgba({round(r * 255)},{round(g * 255)},{round(b * 255)},{a:.3g})"


def style_css(style: Style) -> dict[str, Any]:
    return {"width": style.width, "color": _css(style.color), "fill": _css(style.fill)}


def _layer_parts(layer: Layer, tolerance: float) -> tuple[dict[str, Any], FloatArray]:
    lines = stroke_polylines(layer, tolerance=tolerance)
    table: list[Style] = []
    which = []
    for s in layer.styles:
        if s not in table:
            table.append(s)
        which.append(table.index(s))
    head = {
        "name": layer.name,
        "opacity": layer.opacity,
        "styles": [style_css(s) for s in table],
        "stroke_style": which,
        "closed": list(layer.drawing.closed),
        "counts": [len(line) for line in lines],
    }
    d = layer.drawing
    weights = {
        str(k): b64(stroke_weights(lines[k], d, k, st))
        for k, st in enumerate(layer.styles)
        if profiled(d, st)
    }
    if weights:  # a line weight along these strokes: the full width at every sample
        head["weights"] = weights
    return head, (np.concatenate(lines) if lines else np.zeros((0, 2)))


def encode_layer(layer: Layer, *, tolerance: float) -> dict[str, Any]:
    """One layer of a frame: its strokes' smoothed lines, styles, and its typed points."""
    head, block = _layer_parts(layer, tolerance)
    d = layer.drawing
    return {
        **head,
        "xy": b64(block),
        "points": b64(d.points),
        "codes": (np.asarray(d.codes, dtype=np.uint8) + ord("0")).tobytes().decode("ascii"),
    }


def encode_layer_binary(layer: Layer, *, tolerance: float, extra: dict[str, Any]) -> bytes:
    """A layer's lines as one binary message (for the live socket): a 4-byte length, a JSON
    header (``extra`` and the layer's counts, styles, closed flags), then float32 (x, y)."""
    head, block = _layer_parts(layer, tolerance)
    text = json.dumps({**extra, "layer": head}).encode("utf-8")
    text += b" " * (-len(text) % 4)  # the floats start 4-byte aligned
    data = np.ascontiguousarray(block, dtype="<f4").tobytes()
    return len(text).to_bytes(4, "little") + text + data


def encode_frame(frame: Frame, *, tolerance: float) -> dict[str, Any]:
    return {
        "index": frame.index,
        "key": frame.is_key,
        "time": frame.time,
        "layers": [encode_layer(layer, tolerance=tolerance) for layer in frame.layers],
    }


# -- a drawing being drawn ----------------------------------------------------------------


def _rows_kinds(rows: Sequence[Any]) -> tuple[FloatArray, list[int]]:
    xy = np.zeros((len(rows), 2))
    kinds = []
    for i, row in enumerate(rows):
        if not (isinstance(row, (list, tuple)) and len(row) in (3, 4)):
            raise DrawingError(f"point {i}: expected [x, y, kind], got {str(row)[:40]}")
        x, y, kind = row[:3]  # (a fourth element, the line weight, draws no other curve)
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in (x, y)):
            raise DrawingError(f"point {i}: coordinates must be numbers")
        if not (abs(x) <= COORD_LIMIT and abs(y) <= COORD_LIMIT):  # (False for NaN too)
            raise DrawingError(
                f"point {i}: coordinates must be finite, within {COORD_LIMIT:g} of the origin"
            )
        if kind not in KIND_CODES:
            raise DrawingError(f"point {i}: unknown point kind {kind!r}")
        xy[i] = (x, y)
        kinds.append(KIND_CODES[kind])
    return xy, kinds


def smooth_rows(
    rows: Sequence[Any],
    *,
    closed: Iterable[int] = (),
    method: str = DEFAULT_METHOD,
    tolerance: float = 0.25,
) -> dict[str, Any]:
    """The smoothed strokes of a drawing that may still be being drawn.

    A last stroke that has no ``end`` yet is drawn as if its last point were one (it is
    shown as "open"); a dangling lone ``start`` is left out. Other breaks of the grammar are
    reported with their point index, and the strokes before them still drawn.
    """
    if method not in (*METHODS, "polyline"):
        raise DrawingError(f"unknown curve generator {method!r}; expected {', '.join(METHODS)}")
    xy, kinds = _rows_kinds(rows)
    note = None
    open_from = None
    for i, k in enumerate(kinds):
        if k == START:
            open_from = i
        elif k == END:
            open_from = None
    n = len(kinds)
    if open_from is not None:
        note = f"stroke from point {open_from} is still open: end it with an 'end' point"
        if open_from == n - 1:
            n -= 1
        else:
            kinds = [*kinds[:-1], END]
    problem = None
    try:
        d = Drawing.from_arrays(xy[:n], np.array(kinds[:n], np.int8), closed=[]) if n else None
    except DrawingError as exc:
        problem = str(exc)
        d, n = _valid_prefix(xy, kinds)
    if d is None:
        return {"lines": encode_lines([]), "closed": [], "note": note, "problem": problem}
    strokes = len(d.strokes)
    shut = sorted({int(s) for s in closed if 0 <= int(s) < strokes})
    shut = [s for s in shut if len(d.strokes[s]) >= 3]
    d = Drawing.from_arrays(d.points, d.codes, closed=shut)
    lines = smooth(d, method=method, tolerance=tolerance)
    return {
        "lines": encode_lines(lines),
        "closed": [s for s, c in enumerate(d.closed) if c],
        "note": note,
        "problem": problem,
    }


def _valid_prefix(xy: FloatArray, kinds: list[int]) -> tuple[Drawing | None, int]:
    """The longest run of whole strokes from the first point (what can be drawn)."""
    last_end = -1
    depth = 0
    for i, k in enumerate(kinds):
        if k == START:
            if depth:
                break
            depth = 1
        elif depth == 0:
            break
        elif k == END:
            depth = 0
            last_end = i
    n = last_end + 1
    if n < 2:
        return None, 0
    try:
        return Drawing.from_arrays(xy[:n], np.array(kinds[:n], np.int8)), n
    except DrawingError:
        return None, 0


# -- errors the page can point at ---------------------------------------------------------


def parse_where(text: str) -> list[str | int]:
    """``layers[0].shots[1].tip`` as ["layers", 0, "shots", 1, "tip"]."""
    out: list[str | int] = []
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            return []
        out.append(m.group(1) if m.group(1) is not None else int(m.group(2)))
        pos = m.end()
    return out


def located(exc: InbetweenerError | str, *, source: str) -> dict[str, Any]:
    """A core error as {message, loc, point, kind} for the page."""
    text = str(exc)
    body = text[len(source) + 2 :] if text.startswith(f"{source}: ") else text
    loc: list[str | int] = []
    head, sep, rest = body.partition(": ")
    if sep and " " not in head:
        loc = parse_where(head)
        if loc:
            body = rest
    point = re.search(r"\bpoint (\d+)\b", body)
    kind = "invalid"
    if "does not correspond" in body:
        kind = "mismatch"
    elif "reference vector" in body or "coincide" in body:
        kind = "zero_vector"
    return {
        "message": body,
        "where": head if loc else "",
        "loc": loc,
        "point": int(point.group(1)) if point else None,
        "kind": kind,
    }


# -- spacing ticks on motion paths --------------------------------------------------------


def motion_ticks(scene: Any, layer: int, shot: int) -> list[dict[str, Any]]:
    """Where every part's representative points fall on their paths, frame by frame (the
    ticks an animator writes on a path), for shot ``shot`` of layer ``layer``."""
    from ..core.paths import MotionPath, motion
    from ..scene.clips import MotionClip

    try:
        clip = scene.layers[layer].clips[shot]
        shot_model = scene.model.layers[layer].shots[shot]
    except (IndexError, AttributeError):
        return []
    if not isinstance(clip, MotionClip):
        return []
    out = []
    for t, tr in enumerate(clip.transitions):
        for k, part in enumerate(tr.parts):
            pm = shot_model.parts[k]
            for which, path, ref in (
                ("tip", part.tip_path, pm.tip_path),
                ("base", part.base_path, pm.base_path),
            ):
                if not isinstance(path, MotionPath):
                    continue
                name = ref[t] if isinstance(ref, list) else ref
                try:
                    pos = motion(path, tr.frames, part.timing, name=str(name)).positions
                except InbetweenerError:
                    continue
                out.append(
                    {"part": k, "which": which, "path": name, "transition": t, "xy": b64(pos)}
                )
    return out
