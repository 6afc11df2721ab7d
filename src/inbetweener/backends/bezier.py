"""Smoothed strokes as cubic Bézier pieces within a tolerance (SVG paths and Lottie shapes).

A stroke's smoothed polyline (SPEC section 3) passes through every typed point; here each
span between two typed points becomes the fewest cubic Bézier pieces (split at equal arc
lengths; their count found by doubling, then by bisection) that stay within ``tolerance``
of the polyline both ways (the largest distance from a sample of the one to the other).
Each piece is the least-squares fit with fixed ends and fixed tangent directions
(Schneider's method, chord-length parameters): at a smooth point the direction is the
polyline's through it, so neighbouring pieces join smoothly; at a corner, at a start and
an end, each side keeps its own. A piece that still misses after
:data:`MAX_PIECES` is halved until it fits (a single polyline segment is drawn straight,
exactly the polyline).

Vertex counts are what outputs that interpolate paths need equal from frame to frame: the
piece counts of a stroke can be imposed (``pieces``), and :func:`split_to` adds vertices by
splitting pieces in two (exactly, by de Casteljau) without changing the curve.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import pairwise
from typing import NamedTuple

import numpy as np

from .._types import BoolArray, CodeArray, FloatArray, IntArray
from ..frame import Layer

__all__ = [
    "MAX_PIECES",
    "fit_stroke",
    "layer_pieces",
    "split_to",
    "stroke_breaks",
    "stroke_breaks_of",
]

# A span split into more pieces than this is drawn as its polyline's segments.
MAX_PIECES = 512
# Halvings of the gap between too few pieces and enough, after doubling.
_SEARCH = 3
_CORNER = 2
_SMOOTH = 1
# A polyline stroke's typed point where it turns by more than this is kept as a vertex.
_KINK_DEGREES = 30.0


class _Breaks(NamedTuple):
    breaks: IntArray
    corners: BoolArray
    closed: bool


def stroke_breaks(
    line: FloatArray, points: FloatArray, codes: CodeArray | IntArray, *, closed: bool
) -> tuple[IntArray, BoolArray]:
    """The polyline vertex of each typed point (searched in order: the polyline passes
    through every point) and whether it is a corner."""
    out = np.empty(len(points), dtype=np.int64)
    at = 0
    for k, p in enumerate(points):
        rest = line[at:]
        d = np.hypot(rest[:, 0] - p[0], rest[:, 1] - p[1])
        at += int(np.argmin(d))
        out[k] = at
    if not closed and len(points) > 1:
        out[-1] = len(line) - 1
    return out, np.asarray(codes) == _CORNER


def stroke_breaks_of(layer: Layer, lines: Sequence[FloatArray]) -> list[_Breaks]:
    """Where each stroke of a layer breaks into spans (for :func:`fit_stroke`), from its
    smoothed ``lines``.

    A stroke drawn with a curve generator breaks at every typed point (a vertex per typed
    point); a ``polyline`` stroke, whose typed points are often the dense samples of a
    figure, breaks only at its starts, ends, corners and points where it turns by more than
    30 degrees, and is fitted across the rest."""
    d = layer.drawing
    out = []
    for s, line in enumerate(lines):
        stroke = d.strokes[s]
        pts, codes = d.points[stroke.start : stroke.stop], d.codes[stroke.start : stroke.stop]
        closed = bool(d.closed[s])
        breaks, corners = stroke_breaks(line, pts, codes, closed=closed)
        if layer.styles[s].curve == "polyline" and len(pts) > 2:
            bent = (np.asarray(codes) == _CORNER) | _kinks(pts, closed=closed)
            keep = bent | (np.asarray(codes) != _SMOOTH)
            keep[0] = True
            corners, breaks = bent[keep], breaks[keep]
        out.append(_Breaks(breaks, corners, closed))
    return out


def layer_pieces(
    layer: Layer, lines: Sequence[FloatArray], *, tolerance: float
) -> list[tuple[list[FloatArray], list[int]]]:
    """:func:`fit_stroke` for every stroke of a layer (see :func:`stroke_breaks_of`)."""
    return [
        fit_stroke(line, b.breaks, b.corners, closed=b.closed, tolerance=tolerance)
        for line, b in zip(lines, stroke_breaks_of(layer, lines), strict=True)
    ]


def _kinks(pts: FloatArray, *, closed: bool) -> BoolArray:
    """Points of a polyline where it turns by more than :data:`_KINK_DEGREES`."""
    ahead = np.roll(pts, -1, axis=0) - pts
    behind = pts - np.roll(pts, 1, axis=0)
    cross = behind[:, 0] * ahead[:, 1] - behind[:, 1] * ahead[:, 0]
    dot = (behind * ahead).sum(axis=1)
    turn = np.degrees(np.abs(np.arctan2(cross, dot)))
    out = turn > _KINK_DEGREES
    if not closed:
        out[[0, -1]] = True
    return np.asarray(out, dtype=np.bool_)


def _unit(v: FloatArray) -> FloatArray:
    n = float(np.hypot(v[0], v[1]))
    return v / n if n > 1e-12 else np.zeros(2)


def _direction(line: FloatArray, i: int, *, closed: bool, side: int) -> FloatArray:
    """The tangent direction at vertex ``i``: ``side`` -1 looking back, +1 ahead, 0 through
    it (a smooth point)."""
    n = len(line)
    last = n - 2 if closed else n - 1  # a closed polyline repeats its first vertex last

    def at(j: int) -> FloatArray:
        row: FloatArray = line[j % (n - 1)] if closed else line[min(max(j, 0), last)]
        return row

    k = i % (n - 1) if closed else i
    if side > 0 or (not closed and k == 0):
        return _unit(at(k + 1) - at(k))
    if side < 0 or (not closed and k == last):
        return _unit(at(k) - at(k - 1))
    return _unit(at(k + 1) - at(k - 1))


def _bezier(ctrl: FloatArray, u: FloatArray) -> FloatArray:
    b = np.stack([(1 - u) ** 3, 3 * u * (1 - u) ** 2, 3 * u**2 * (1 - u), u**3], axis=1)
    out: FloatArray = b @ ctrl
    return out


def _to_polyline(q: FloatArray, poly: FloatArray) -> FloatArray:
    """The distance from every point of ``q`` to the polyline ``poly``."""
    if len(poly) == 1:
        alone: FloatArray = np.hypot(*(q - poly[0]).T)
        return alone
    a, b = poly[:-1], poly[1:]
    ab = b - a
    denom = np.maximum((ab**2).sum(axis=1), 1e-300)
    t = ((q[:, None, :] - a[None]) * ab[None]).sum(axis=2) / denom[None]
    t = np.clip(t, 0.0, 1.0)
    near = a[None] + t[..., None] * ab[None]
    out: FloatArray = np.sqrt(((q[:, None, :] - near) ** 2).sum(axis=2)).min(axis=1)
    return out


def _fit(p: FloatArray, t0: FloatArray, t1: FloatArray) -> tuple[FloatArray, float]:
    """The cubic through p[0] and p[-1] leaving along ``t0`` and arriving along ``t1`` that
    fits the samples ``p`` best, and its distance from them (both ways)."""
    p0, p3 = p[0], p[-1]
    chord = float(np.hypot(*(p3 - p0)))
    straight = np.array([p0, p0 + (p3 - p0) / 3, p3 - (p3 - p0) / 3, p3])
    if len(p) <= 2 or chord == 0.0:
        return straight, (0.0 if len(p) <= 2 else float(_to_polyline(p, straight[[0, 3]]).max()))
    seg = np.hypot(*np.diff(p, axis=0).T)
    u = np.concatenate([[0.0], np.cumsum(seg)])
    u /= u[-1]
    b0, b1, b2, b3 = (1 - u) ** 3, 3 * u * (1 - u) ** 2, 3 * u**2 * (1 - u), u**3
    a1, a2 = b1[:, None] * t0, b2[:, None] * (-t1)
    c00, c01, c11 = (a1 * a1).sum(), (a1 * a2).sum(), (a2 * a2).sum()
    rest = p - (b0 + b1)[:, None] * p0 - (b2 + b3)[:, None] * p3
    x0, x1 = (rest * a1).sum(), (rest * a2).sum()
    det = c00 * c11 - c01 * c01
    l1 = l2 = chord / 3
    if abs(det) > 1e-12 * max(c00 * c11, 1e-300):
        s1, s2 = (x0 * c11 - x1 * c01) / det, (c00 * x1 - c01 * x0) / det
        if s1 > 1e-6 * chord and s2 > 1e-6 * chord and s1 < 3 * chord and s2 < 3 * chord:
            l1, l2 = s1, s2
    ctrl = np.array([p0, p0 + l1 * t0, p3 - l2 * t1, p3])
    dense = _bezier(ctrl, np.linspace(0.0, 1.0, 2 * len(p) + 8))
    err = max(float(_to_polyline(dense, p).max()), float(_to_polyline(p, dense).max()))
    return ctrl, err


def _cuts(p: FloatArray, k: int) -> list[int]:
    """Vertex indices splitting ``p`` into ``k`` pieces of about equal arc length."""
    seg = np.hypot(*np.diff(p, axis=0).T)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    at = [0]
    for j in range(1, k):
        i = int(np.searchsorted(arc, arc[-1] * j / k))
        at.append(min(max(i, at[-1] + 1), len(p) - 1))
    at.append(len(p) - 1)
    return sorted(set(at))


def _span(
    p: FloatArray, t0: FloatArray, t1: FloatArray, k: int, tolerance: float, *, last: bool
) -> tuple[list[FloatArray], float]:
    """Span ``p`` in ``k`` pieces, and the largest error; on the ``last`` try a piece still
    beyond the tolerance is drawn as its polyline's segments, on another the first piece
    beyond it ends the try (its pieces are not used)."""
    cuts = _cuts(p, k)
    out: list[FloatArray] = []
    worst = 0.0
    for a, b in pairwise(cuts):
        start = t0 if a == 0 else _direction(p, a, closed=False, side=0)
        end = t1 if b == len(p) - 1 else _direction(p, b, closed=False, side=0)
        ctrl, err = _fit(p[a : b + 1], start, end)
        if last and err > tolerance:
            out.extend(_bisect(p, a, b, start, end, tolerance))
            continue
        out.append(ctrl)
        worst = max(worst, err)
        if not last and err > tolerance:
            break
    return out, worst


def _bisect(
    p: FloatArray, a: int, b: int, start: FloatArray, end: FloatArray, tolerance: float
) -> list[FloatArray]:
    """Samples ``a``..``b`` of ``p`` in pieces within the tolerance, halved where they miss
    (down to single segments, drawn straight: exactly the polyline)."""
    ctrl, err = _fit(p[a : b + 1], start, end)
    if err <= tolerance or b - a <= 1:  # a single segment is fitted straight, exactly
        return [ctrl]
    m = (a + b) // 2
    through = _direction(p, m, closed=False, side=0)
    return _bisect(p, a, m, start, through, tolerance) + _bisect(p, m, b, through, end, tolerance)


def fit_stroke(
    line: FloatArray,
    breaks: IntArray,
    corners: BoolArray,
    *,
    closed: bool,
    tolerance: float,
    pieces: Sequence[int] | None = None,
) -> tuple[list[FloatArray], list[int]]:
    """The cubic pieces ((4, 2) control arrays, in order) of one smoothed stroke, and how
    many pieces each span between typed points took (``pieces`` imposes them)."""
    idx = [int(i) for i in breaks]
    flags = [bool(c) for c in corners]
    if closed:
        idx.append(len(line) - 1)
        flags.append(flags[0])
    out: list[FloatArray] = []
    counts: list[int] = []
    for s, (a, b) in enumerate(pairwise(idx)):
        if b <= a:
            continue
        p = line[a : b + 1]
        start_side = 1 if flags[s] or (a == 0 and not closed) else 0
        t0 = _direction(line, a, closed=closed, side=start_side)
        end_side = -1 if flags[s + 1] or (b == len(line) - 1 and not closed) else 0
        t1 = _direction(line, b, closed=closed, side=end_side)
        most = min(MAX_PIECES, len(p) - 1)
        if pieces is not None and len(counts) < len(pieces):
            k = min(max(int(pieces[len(counts)]), 1), most)
            got, _ = _span(p, t0, t1, k, tolerance, last=True)
        else:
            k = min(max(1, (len(p) - 1) // 48), most)  # long spans: start near the answer
            got, err = _span(p, t0, t1, k, tolerance, last=k == most)
            low = 0  # the most pieces known to miss
            while err > tolerance and k < most:
                low, k = k, min(k * 2, most)
                got, err = _span(p, t0, t1, k, tolerance, last=k == most)
            # Fewer, between the last miss and the first fit: three halvings of the gap
            # (within an eighth of it of the fewest, at a third of a full search's cost).
            for _ in range(_SEARCH if err <= tolerance else 0):
                if k - low > 1:
                    mid = (low + k) // 2
                    g, e = _span(p, t0, t1, mid, tolerance, last=False)
                    if e <= tolerance:
                        k, got = mid, g
                    else:
                        low = mid
        out.extend(got)
        counts.append(k)
    if not out:  # every typed point in one place: a dot
        out.append(np.array([line[0], line[0], line[-1], line[-1]], dtype=np.float64))
    return out, counts


def split_to(ctrls: list[FloatArray], count: int) -> list[FloatArray]:
    """The same curve in ``count`` pieces (at least as many as given): the longest piece
    split in two at its middle (de Casteljau), again until there are enough."""
    out = list(ctrls)
    while len(out) < count and out:
        j = max(range(len(out)), key=lambda i: float(np.hypot(*(out[i][3] - out[i][0]))))
        c = out[j]
        m01, m12, m23 = (c[0] + c[1]) / 2, (c[1] + c[2]) / 2, (c[2] + c[3]) / 2
        ma, mb = (m01 + m12) / 2, (m12 + m23) / 2
        mid = (ma + mb) / 2
        out[j : j + 1] = [np.array([c[0], m01, ma, mid]), np.array([mid, mb, m23, c[3]])]
    return out
