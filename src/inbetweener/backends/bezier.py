"""Smoothed strokes as cubic Bézier pieces within a tolerance (SVG paths and Lottie shapes).

A stroke's smoothed polyline (SPEC section 3) passes through every typed point; here each
span between two typed points becomes the fewest cubic Bézier pieces a greedy walk finds
that stay within ``tolerance`` of the polyline both ways (the largest distance from a
sample of the one to the other): from the span's start, the longest piece that fits (its
end found by doubling, then by bisection), then on from its end. Each piece is the
least-squares fit with fixed ends and fixed tangent directions (Schneider's method,
chord-length parameters): at a smooth point the direction is the polyline's through it,
so neighbouring pieces join smoothly; at a corner, at a start and an end, each side keeps
its own. A single polyline segment is drawn straight (exactly the polyline), so every walk
ends. The fits are numpy batches: every span of every stroke given to :func:`fit_strokes`
advances by one batch of fits a step.

Vertex counts are what outputs that interpolate paths need equal from frame to frame: a
stroke's spans can be asked for more pieces (``pieces``), and :func:`split_to` adds
vertices by splitting pieces in two (exactly, by de Casteljau) without changing the curve.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import pairwise
from typing import NamedTuple

import numpy as np

from .._types import BoolArray, CodeArray, FloatArray, IntArray
from ..frame import Layer

__all__ = [
    "fit_stroke",
    "fit_strokes",
    "layer_pieces",
    "split_to",
    "stroke_breaks",
    "stroke_breaks_of",
]

_CORNER = 2
_SMOOTH = 1
# A polyline stroke's typed point where it turns by more than this is kept as a vertex.
_KINK_DEGREES = 45.0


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
    n = len(points)
    if 1 < n <= len(line) and np.array_equal(line[:n], points):  # a polyline: the points
        out[:] = np.arange(n)
        if not closed:
            out[-1] = len(line) - 1
        return out, np.asarray(codes) == _CORNER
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
    45 degrees, and is fitted across the rest (within the tolerance all the same: a smaller
    turn is rounded off by at most the tolerance). Not 30: the walk's turning head draws its
    eyes as 20-gons turning by up to 33 degrees, whose breaks came and went from frame to
    frame, so their frames could not be interpolated."""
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


def _unit_rows(v: FloatArray) -> FloatArray:
    n = np.hypot(v[:, 0], v[:, 1])
    out: FloatArray = np.where(n[:, None] > 1e-12, v / np.maximum(n, 1e-300)[:, None], 0.0)
    return out


def _at(ctrl: FloatArray, u: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Rows at once: the cubics ``ctrl`` (r, 4, 2) at parameters ``u`` (r, n): points and
    first and second derivatives, each (r, n, 2)."""
    c0, c1, c2, c3 = (ctrl[:, None, j] for j in range(4))
    w = u[..., None]
    v = 1 - w
    vv, vw, ww = v * v, v * w, w * w
    point = vv * v * c0 + 3 * vv * w * c1 + 3 * vw * w * c2 + ww * w * c3
    d0, d1, d2 = c1 - c0, c2 - c1, c3 - c2
    first = 3 * (vv * d0 + 2 * vw * d1 + ww * d2)
    second = 6 * (v * (d1 - d0) + w * (d2 - d1))
    return point, first, second


# Points of a piece measured against each polyline segment it spans (its ends included).
_BETWEEN = np.linspace(0.0, 1.0, 9)


def _misses(ctrl: FloatArray, p: FloatArray, u: FloatArray, last: IntArray) -> FloatArray:
    """Rows at once: how far the cubics ``ctrl`` stray from the polylines ``p`` (r, n, 2;
    sample ``last[r]`` the last, any after it repeating it) both ways, measured from
    above (never less than the truth, so a piece said to fit does). Each sample's
    distance is to the curve's nearest point that Newton's method finds from its
    chord-length parameter ``u``; the curve between two samples' parameters is measured
    (at nine points, plus what can lie between them) against the segment between them."""
    t = u.copy()
    for _ in range(3):
        point, first, second = _at(ctrl, t)
        gap = point - p
        slope = (gap * first).sum(axis=2)
        bend = (first * first).sum(axis=2) + (gap * second).sum(axis=2)
        t = np.clip(t - slope / np.where(bend > 1e-12, bend, np.inf), 0.0, 1.0)
    rows = np.arange(len(p))
    t[:, 0] = 0.0
    t[rows, last] = 1.0
    t = np.where(np.arange(p.shape[1])[None] > last[:, None], 1.0, t)
    point, _, _ = _at(ctrl, t)
    to_curve = np.hypot(*(point - p).transpose(2, 0, 1)).max(axis=1)
    t = np.maximum.accumulate(t, axis=1)
    lo, hi = t[:, :-1], t[:, 1:]  # (r, n-1) each segment's span of the curve
    at = lo[..., None] + (hi - lo)[..., None] * _BETWEEN  # (r, n-1, 4)
    q, _, _ = _at(ctrl, at.reshape(len(p), -1))
    q = q.reshape(len(p), -1, len(_BETWEEN), 2)
    a, ab = p[:, :-1, None], (p[:, 1:] - p[:, :-1])[:, :, None]
    rel = q - a
    s = np.clip((rel * ab).sum(axis=3) / np.maximum((ab**2).sum(axis=3), 1e-300), 0.0, 1.0)
    off = rel - s[..., None] * ab
    # Between two of the points the curve is within h² max|B''| / 8 of their chord, whose
    # distance to the segment is at most theirs (a distance to a convex set is convex).
    d0, d1, d2 = (ctrl[:, j + 1] - ctrl[:, j] for j in range(3))
    bend = 6 * np.maximum(np.hypot(*(d1 - d0).T), np.hypot(*(d2 - d1).T))
    h = (hi - lo) / (len(_BETWEEN) - 1)
    to_line = (np.sqrt((off**2).sum(axis=3)).max(axis=2) + h * h * bend[:, None] / 8).max(axis=1)
    out: FloatArray = np.maximum(to_curve, to_line)
    return out


# Rows times samples evaluated in one go (memory, not speed).
_BATCH = 1 << 16


def _fit_many(
    pts: FloatArray, a: IntArray, b: IntArray, t0: FloatArray, t1: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Many pieces at once: for each row r, the cubic through ``pts[a[r]]`` and
    ``pts[b[r]]`` (b > a) leaving along ``t0[r]`` and arriving along ``t1[r]`` that fits
    the samples between best (least squares, chord-length parameters; a single segment
    drawn straight), and how far it strays from them (see :func:`_misses`): controls
    (r, 4, 2) and errors (r,)."""
    m = len(a)
    ctrls = np.empty((m, 4, 2))
    errs = np.zeros(m)
    if m == 0:
        return ctrls, errs
    order = np.argsort(a - b, kind="stable")  # the longest first
    lengths = (b - a + 1)[order]
    start = 0
    while start < m:
        longest = int(lengths[start])
        stop = min(m, start + max(1, _BATCH // longest))
        # rows of about the same length together (a row is padded to the longest)
        stop = start + max(1, int(np.searchsorted(-lengths[start:stop], -(longest // 2))))
        pick = order[start:stop]
        c, e = _fit_rows(pts, a[pick], b[pick], t0[pick], t1[pick], longest)
        ctrls[pick], errs[pick] = c, e
        start = stop
    return ctrls, errs


def _fit_rows(
    pts: FloatArray, a: IntArray, b: IntArray, t0: FloatArray, t1: FloatArray, n: int
) -> tuple[FloatArray, FloatArray]:
    """:func:`_fit_many` for rows of at most ``n`` samples (padded with their last)."""
    idx = np.minimum(a[:, None] + np.arange(n)[None], b[:, None])
    p = pts[idx]  # (r, n, 2); a padded sample repeats the last: weight 0 in the fit
    p0, p3 = p[:, 0], p[np.arange(len(a)), b - a]
    chord = np.hypot(*(p3 - p0).T)
    seg = np.hypot(*np.diff(p, axis=1).transpose(2, 0, 1))
    u = np.concatenate([np.zeros((len(a), 1)), np.cumsum(seg, axis=1)], axis=1)
    total = u[:, -1:]
    u = np.where(total > 0, u / np.maximum(total, 1e-300), 0.0)
    b0, b1, b2, b3 = (1 - u) ** 3, 3 * u * (1 - u) ** 2, 3 * u**2 * (1 - u), u**3
    a1, a2 = b1[..., None] * t0[:, None], b2[..., None] * (-t1[:, None])
    c00, c01, c11 = (
        (a1 * a1).sum(axis=(1, 2)),
        (a1 * a2).sum(axis=(1, 2)),
        (a2 * a2).sum(axis=(1, 2)),
    )
    rest = p - (b0 + b1)[..., None] * p0[:, None] - (b2 + b3)[..., None] * p3[:, None]
    x0, x1 = (rest * a1).sum(axis=(1, 2)), (rest * a2).sum(axis=(1, 2))
    det = c00 * c11 - c01 * c01
    safe = np.where(det != 0, det, 1.0)
    s1, s2 = (x0 * c11 - x1 * c01) / safe, (c00 * x1 - c01 * x0) / safe
    good = (
        (np.abs(det) > 1e-12 * np.maximum(c00 * c11, 1e-300))
        & (s1 > 1e-6 * chord) & (s2 > 1e-6 * chord) & (s1 < 3 * chord) & (s2 < 3 * chord)
    )  # fmt: skip
    l1, l2 = np.where(good, s1, chord / 3), np.where(good, s2, chord / 3)
    curved = np.stack([p0, p0 + l1[:, None] * t0, p3 - l2[:, None] * t1, p3], axis=1)
    straight = np.stack([p0, p0 + (p3 - p0) / 3, p3 - (p3 - p0) / 3, p3], axis=1)
    flat = (chord == 0.0) | (b - a <= 1)
    ctrl = np.where(flat[:, None, None], straight, curved)
    err = _misses(ctrl, p, u, b - a)
    err = np.where(b - a <= 1, 0.0, err)
    return ctrl, err


class _Span(NamedTuple):
    """A span's samples ``a`` to ``b`` of the points fitted, and its end tangents."""

    a: int
    b: int
    t0: FloatArray
    t1: FloatArray


def _spans(line: FloatArray, breaks: IntArray, corners: BoolArray, *, closed: bool) -> list[_Span]:
    """The spans of one stroke between its typed points (in its own sample indices)."""
    idx = [int(i) for i in breaks]
    flags = [bool(c) for c in corners]
    if closed:
        idx.append(len(line) - 1)
        flags.append(flags[0])
    out = []
    for s, (a, b) in enumerate(pairwise(idx)):
        if b <= a:
            continue
        start_side = 1 if flags[s] or (a == 0 and not closed) else 0
        end_side = -1 if flags[s + 1] or (b == len(line) - 1 and not closed) else 0
        out.append(_Span(a, b, _direction(line, a, closed=closed, side=start_side),
                         _direction(line, b, closed=closed, side=end_side)))  # fmt: skip
    return out


def _through(pts: FloatArray) -> FloatArray:
    """The direction through every sample (its neighbours' chord; at the ends, the end
    segment's), as unit rows."""
    ahead = np.concatenate([pts[1:], pts[-1:]])
    behind = np.concatenate([pts[:1], pts[:-1]])
    return _unit_rows(ahead - behind)


def _greedy(
    pts: FloatArray, spans: Sequence[_Span], tolerance: FloatArray
) -> list[list[FloatArray]]:
    """Every span of ``pts`` (global sample indices) as the fewest pieces a greedy walk
    finds: from the span's start, the longest piece within the tolerance (found by
    doubling from the last piece's length, then by bisection), then on from its end.
    All spans advance together, one batch of fits a step (``tolerance`` one a span)."""
    count = len(spans)
    out: list[list[FloatArray]] = [[] for _ in range(count)]
    if count == 0:
        return out
    through = _through(pts)
    s0 = np.array([s.a for s in spans], dtype=np.int64)
    s1 = np.array([s.b for s in spans], dtype=np.int64)
    t0 = np.array([s.t0 for s in spans]).reshape(count, 2)
    t1 = np.array([s.t1 for s in spans]).reshape(count, 2)
    cur = s0.copy()
    lo = cur + 1  # the farthest end known to fit (a single segment, drawn straight, does)
    fail = np.full(count, -1, dtype=np.int64)  # the nearest end known to miss (-1: none)
    step = np.ones(count, dtype=np.int64)  # the last piece's length: the first guess
    guess = np.ones(count, dtype=bool)
    best = np.stack([pts[cur], pts[cur] * 2 / 3 + pts[lo] / 3, pts[cur] / 3 + pts[lo] * 2 / 3,
                     pts[lo]], axis=1)  # fmt: skip
    active = np.ones(count, dtype=bool)
    while active.any():
        # Spans whose piece is settled emit it and start the next.
        settled = active & ((lo == s1) | ((fail >= 0) & (fail - lo <= 1)))
        for r in np.flatnonzero(settled):
            out[r].append(best[r].copy())
        if settled.any():
            step = np.where(settled, lo - cur, step)
            cur = np.where(settled, lo, cur)
            active &= ~(settled & (cur == s1))
            fresh = settled & active
            lo = np.where(fresh, cur + 1, lo)
            fail = np.where(fresh, -1, fail)
            guess = np.where(fresh, True, guess)
            f = np.flatnonzero(fresh)
            if len(f):
                p0, p1 = pts[cur[f]], pts[lo[f]]
                best[f] = np.stack([p0, p0 * 2 / 3 + p1 / 3, p0 / 3 + p1 * 2 / 3, p1], axis=1)
            if not active.any():
                break
        rows = np.flatnonzero(active)
        c, known, fl = cur[rows], lo[rows], fail[rows]
        e = np.where(
            fl >= 0,
            (known + fl) // 2,
            np.where(guess[rows], c + np.maximum(step[rows], 2), c + 2 * (known - c)),
        )
        e = np.minimum(np.maximum(e, known + 1), s1[rows])
        if (fl >= 0).any():
            e = np.where(fl >= 0, np.minimum(e, fl - 1), e)
        start = np.where((c == s0[rows])[:, None], t0[rows], through[c])
        end = np.where((e == s1[rows])[:, None], t1[rows], through[e])
        ctrl, err = _fit_many(pts, c, e, start, end)
        ok = err <= tolerance[rows]
        guess[rows] = False
        lo[rows] = np.where(ok, e, known)
        fail[rows] = np.where(ok, fl, e)
        best[rows[ok]] = ctrl[ok]
    return out


class _Stroke(NamedTuple):
    """What :func:`fit_strokes` fits: a smoothed stroke and where it breaks into spans."""

    line: FloatArray
    breaks: IntArray
    corners: BoolArray
    closed: bool


def fit_strokes(
    strokes: Sequence[tuple[FloatArray, IntArray, BoolArray, bool]],
    *,
    tolerance: float | Sequence[float],
) -> list[tuple[list[FloatArray], list[int]]]:
    """:func:`fit_stroke` for many strokes at once (one batch of fits a step for all of
    them): each given as (line, breaks, corners, closed); ``tolerance`` for all or one a
    stroke."""
    tol = np.broadcast_to(np.asarray(tolerance, dtype=np.float64), (len(strokes),))
    offsets = np.cumsum([0] + [len(s[0]) for s in strokes])
    pts = (
        np.concatenate([np.asarray(s[0], dtype=np.float64) for s in strokes])
        if strokes else np.zeros((0, 2))
    )  # fmt: skip
    spans: list[_Span] = []
    owner: list[int] = []
    for k, (line, breaks, corners, closed) in enumerate(strokes):
        for sp in _spans(line, breaks, corners, closed=closed):
            o = int(offsets[k])
            spans.append(_Span(sp.a + o, sp.b + o, sp.t0, sp.t1))
            owner.append(k)
    fitted = _greedy(pts, spans, tol[np.asarray(owner, dtype=np.int64)])
    out: list[tuple[list[FloatArray], list[int]]] = [([], []) for _ in strokes]
    for k, got in zip(owner, fitted, strict=True):
        out[k][0].extend(got)
        out[k][1].append(len(got))
    for k, (line, _, _, _) in enumerate(strokes):
        if not out[k][0]:  # every typed point in one place: a dot
            out[k][0].append(np.array([line[0], line[0], line[-1], line[-1]], dtype=np.float64))
    return out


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
    many pieces each span between typed points took; ``pieces`` asks for at least so many
    in each span (pieces split in two, the curve unchanged)."""
    ((ctrls, counts),) = fit_strokes([(line, breaks, corners, closed)], tolerance=tolerance)
    if pieces is None:
        return ctrls, counts
    out: list[FloatArray] = []
    got: list[int] = []
    at = 0
    for s, k in enumerate(counts):
        span = split_to(ctrls[at : at + k], max(k, int(pieces[s]) if s < len(pieces) else k))
        out.extend(span)
        got.append(len(span))
        at += k
    return out or ctrls, got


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
