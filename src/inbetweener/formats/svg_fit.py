"""Fitting typed points to curves: the fewest points that redraw an outline within a tolerance.

The second half of the SVG import (SPEC sections 1-3 run backwards). An outline is a chain
of cubic Béziers; we look for points on it, typed ``start``/``smooth``/``corner``/``end``,
whose parabolic tangents (SPEC section 2) and curve generator (SPEC section 3) draw it again
within ``tolerance``:

1. sample every outline densely (spacing h ≤ tolerance/2, bounded in total);
2. nodes where the tangent turns by more than ``corner_angle`` become ``corner`` points; the
   first points are the stroke ends and the corners (a closed stroke starts at a smooth node
   when it has one; a closed stroke of corners only repeats its first point as its ``end``,
   so that the loop keeps its corner there);
3. redraw every stroke with :func:`inbetweener.core.smooth.smooth_segments`, and measure per
   span (between two consecutive points) the two one-sided distances between the original
   samples and the redraw, densified to the same spacing: the largest is the span's error
   (a Hausdorff distance per span, never smaller than the true one by more than h/2);
4. put a point into every span whose error exceeds the tolerance, on the original curve
   where it is farthest from the redraw (kept away from the span's ends), and repeat.

Every step works on all strokes of a drawing at once (numpy arrays, k-d trees for the
distances, with each span kept apart by a third coordinate of its own).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .._types import BoolArray, ComplexArray, FloatArray, IntArray
from ..core.drawing import CORNER, END, SMOOTH, START, Drawing
from ..core.smooth import Method, smooth_segments

__all__ = ["MAX_SAMPLES", "Fit", "fit_outlines"]


# Dense samples per drawing at most; past it the spacing grows (and so does the error bound).
MAX_SAMPLES = 250_000
_MAX_ROUNDS = 30
# The redraw's own flatness tolerance, as a share of the fitting tolerance.
_REDRAW_SHARE = 0.125
_SPACING_SHARE = 0.5
# Samples of a closed outline at least (however small), so that it has room for its points.
_LOOP_SAMPLES = 12
# Errors are measured up to this many tolerances (beyond, a span is simply far off).
_DISTANCE_CAP = 16.0
# Segments shorter than this share of the coordinates' size are round-off, not drawing.
_NEGLIGIBLE = 1e-9
# How a span's error falls with the number of points put into it (see _split).
_ORDER = 3.0
_DAMPING = 0.9
# Pruning: removals this many points apart do not share a tangent; spans need this slack.
_PRUNE_STRIDE = 7
_PRUNE_SLACK = 0.8
# Drawings with more samples than this are not pruned (each pruning phase measures again).
_PRUNE_SAMPLES = 150_000


@dataclass(frozen=True)
class Fit:
    """The fitted drawing, the achieved error of each stroke (in the outline's units) and
    which outlines became strokes (degenerate ones, of zero length, are dropped)."""

    drawing: Drawing
    errors: FloatArray
    kept: tuple[int, ...]
    rounds: int

    @property
    def error(self) -> float:
        return float(self.errors.max()) if len(self.errors) else 0.0


@dataclass
class _Stroke:
    samples: ComplexArray  # dense, along the outline; a closed one ends on its first sample
    nodes: IntArray  # sample index of each node (segment junction)
    corner: BoolArray  # per node
    closed: bool
    repeat: bool  # closed with corners only: the end point repeats the start point
    chosen: IntArray  # sample indices of the points, sorted (closed: 0 … n-1)


def _bezier(ctrl: ComplexArray, row: IntArray, t: FloatArray) -> ComplexArray:
    s = 1.0 - t
    p0, c1, c2, p3 = (ctrl[row, k] for k in range(4))
    out: ComplexArray = (s * s * s) * p0 + (3 * s * s * t) * c1 + (3 * s * t * t) * c2
    out += (t * t * t) * p3
    return out


def _directions(ctrl: ComplexArray) -> tuple[ComplexArray, ComplexArray]:
    """Unit tangent leaving each row's start and arriving at its end (0 if degenerate)."""
    p0, c1, c2, p3 = ctrl.T
    leave = np.where(c1 != p0, c1 - p0, np.where(c2 != p0, c2 - p0, p3 - p0))
    arrive = np.where(p3 != c2, p3 - c2, np.where(p3 != c1, p3 - c1, p3 - p0))
    unit = [
        np.where(np.abs(v) > 0, v / np.where(np.abs(v) > 0, np.abs(v), 1), 0)
        for v in (leave, arrive)
    ]
    return unit[0], unit[1]


def _prepare(ctrl: ComplexArray, closed: bool, h: float, cos_corner: float) -> _Stroke | None:
    span = np.abs(np.diff(ctrl, axis=1)).max(axis=1)
    # Segments of no length (or of round-off length) are left out.
    ctrl = ctrl[span > _NEGLIGIBLE * (1.0 + np.abs(ctrl).max(initial=0.0))]
    if len(ctrl) == 0:
        return None
    least = -(-_LOOP_SAMPLES // len(ctrl)) if closed else 1  # room for a loop's points
    steps = np.ceil(3.0 * np.abs(np.diff(ctrl, axis=1)).max(axis=1) / h)
    steps = np.maximum(steps, least).astype(np.int64)
    first = np.concatenate([[0], np.cumsum(steps)[:-1]])
    total = int(steps.sum())
    row = np.repeat(np.arange(len(ctrl)), steps)
    t = (np.arange(total) - first[row]) / steps[row]
    samples = np.append(_bezier(ctrl, row, t), ctrl[-1, 3])
    nodes = np.append(first, total)
    leave, arrive = _directions(ctrl)
    turn = np.ones(len(nodes), dtype=bool)  # stroke ends: corners unless the loop closes
    inner = (arrive[:-1].conjugate() * leave[1:]).real < cos_corner
    turn[1:-1] = inner
    if closed:
        if abs(samples[-1] - samples[0]) < 0.5 * h:  # closed up to round-off: exactly
            samples[-1] = samples[0]
        if samples[-1] != samples[0]:  # close the loop with a straight line
            a, b = samples[-1], samples[0]
            n = max(int(np.ceil(abs(b - a) / h)), 1)
            samples = np.append(samples, a + (b - a) * (np.arange(1, n + 1) / n))
            nodes = np.append(nodes, len(samples) - 1)
            d = (b - a) / abs(b - a)
            turn = np.append(turn, True)
            turn[-2] = (arrive[-1].conjugate() * d).real < cos_corner
            turn[0] = turn[-1] = (d.conjugate() * leave[0]).real < cos_corner
        else:
            turn[0] = turn[-1] = (arrive[-1].conjugate() * leave[0]).real < cos_corner
        if len(samples) < 4:
            return None
    nodes, turn = _merge_close_nodes(samples, nodes, turn, h)
    stroke = _Stroke(samples, nodes, turn, closed, False, np.empty(0, np.int64))
    if closed:
        _restart_at_smooth_node(stroke)
    chosen = stroke.nodes[stroke.corner] if closed else stroke.nodes[[0, -1]]
    if not closed:
        chosen = np.union1d(chosen, stroke.nodes[stroke.corner])
    stroke.chosen = np.union1d(chosen, [0, len(stroke.samples) - 1]).astype(np.int64)
    _ensure_minimum(stroke)
    return stroke


def _merge_close_nodes(
    samples: ComplexArray, nodes: IntArray, turn: BoolArray, h: float
) -> tuple[IntArray, BoolArray]:
    """Nodes closer than the spacing h (a segment of a fraction of it, as a tiny closing
    line) are one node, a corner if either was: a point between them would be noise."""
    near = np.abs(np.diff(samples[nodes])) < h
    if not near.any():
        return nodes, turn
    keep = [0]
    corner = [bool(turn[0])]
    for k in range(1, len(nodes)):
        if abs(samples[nodes[k]] - samples[nodes[keep[-1]]]) >= h:
            keep.append(k)
            corner.append(bool(turn[k]))
        elif k == len(nodes) - 1 and len(keep) > 1:  # the last node stays: it ends the line
            keep[-1] = k
            corner[-1] = corner[-1] or bool(turn[k])
        else:
            corner[-1] = corner[-1] or bool(turn[k])
    merged = nodes[keep]
    flags = np.array(corner, dtype=bool)
    # A loop's first and last nodes are one point (an open line's ends are corners anyway).
    flags[0] = flags[-1] = bool(flags[0] or flags[-1])
    return merged, flags


def _restart_at_smooth_node(stroke: _Stroke) -> None:
    """Start a closed stroke at its first smooth node (a closed stroke's start is a smooth
    joint); with corners only, keep the start and repeat it as the end point."""
    smooth_nodes = np.flatnonzero(~stroke.corner[:-1])
    if len(smooth_nodes) == 0:
        stroke.repeat = True
        return
    r = int(stroke.nodes[smooth_nodes[0]])
    if r == 0:
        stroke.corner[0] = stroke.corner[-1] = False
        return
    base = stroke.samples[:-1]
    m = len(base)
    stroke.samples = np.append(np.roll(base, -r), base[r])
    nodes = (stroke.nodes[:-1] - r) % m
    corner = stroke.corner[:-1]
    order = np.argsort(nodes)
    stroke.nodes = np.append(nodes[order], m)
    stroke.corner = np.append(corner[order], False)
    stroke.corner[0] = False


def _ensure_minimum(stroke: _Stroke) -> None:
    """A closed stroke needs three points; the end of a smooth-start loop must not be a
    corner (it is a smooth joint): split the largest gaps until both hold."""
    if not stroke.closed:
        return
    for _ in range(4):
        points = len(stroke.chosen) - (0 if stroke.repeat else 1)
        last_corner = (not stroke.repeat) and _is_corner(stroke, int(stroke.chosen[-2]))
        if points >= 3 and not last_corner:
            return
        gaps = np.diff(stroke.chosen)
        k = len(gaps) - 1 if last_corner else int(np.argmax(gaps))
        a, b = int(stroke.chosen[k]), int(stroke.chosen[k + 1])
        if b - a < 2:
            return
        stroke.chosen = np.union1d(stroke.chosen, [(a + b) // 2])


def _is_corner(stroke: _Stroke, index: int) -> bool:
    at = np.searchsorted(stroke.nodes, index)
    return bool(at < len(stroke.nodes) and stroke.nodes[at] == index and stroke.corner[at])


def _drawing(strokes: Sequence[_Stroke]) -> Drawing:
    pts: list[ComplexArray] = []
    codes: list[NDArray[np.int8]] = []
    for st in strokes:
        idx = st.chosen if (st.repeat or not st.closed) else st.chosen[:-1]
        kinds = np.full(len(idx), SMOOTH, dtype=np.int8)
        at = np.searchsorted(st.nodes, idx)
        at = np.minimum(at, len(st.nodes) - 1)
        kinds[(st.nodes[at] == idx) & st.corner[at]] = CORNER
        kinds[0], kinds[-1] = START, END
        pts.append(st.samples[idx])
        codes.append(kinds)
    z = np.concatenate(pts)
    return Drawing.from_arrays(
        np.stack([z.real, z.imag], axis=1),
        np.concatenate(codes),
        closed=[st.closed for st in strokes],
    )


def _ranges(lo: IntArray, hi: IntArray) -> IntArray:
    """Concatenated ranges lo[k] … hi[k] - 1 (vectorised)."""
    n = hi - lo
    offs = np.repeat(lo - (np.cumsum(n) - n), n)
    out: IntArray = offs + np.arange(int(n.sum()))
    return out


def _boundaries(
    redraw: ComplexArray, offsets: IntArray, drawing: Drawing, strokes: Sequence[_Stroke]
) -> list[IntArray]:
    """Per stroke, the sample index (in ``redraw``) of each point, in order.

    The redraw lands exactly on every point (and a closed stroke's on its start again), so
    the points are found by equality; where a curve sample happens to coincide with a
    point too, that stroke is searched in order.
    """
    pts = drawing.points.view(np.complex128)[:, 0]
    ends = np.append(offsets, len(redraw))
    firsts = drawing.stroke_bounds[:, 0]
    wants = [pts[a : b + 1] for a, b in drawing.stroke_bounds]
    wants = [np.append(w, w[0]) if st.closed else w for w, st in zip(wants, strokes, strict=True)]
    hits = np.flatnonzero(np.isin(redraw, pts))
    per = np.split(hits, np.searchsorted(hits, ends[1:-1]))
    out: list[IntArray] = []
    for s, st in enumerate(strokes):
        h, want = per[s], wants[s]
        if len(h) != len(want) or not np.array_equal(redraw[h], want):
            line = redraw[ends[s] : ends[s + 1]]
            found: list[int] = []
            at = 0
            for w in want.tolist():  # rare: a curve sample coincides with a point
                k = at + int(np.flatnonzero(line[at:] == w)[0])
                found.append(k)
                at = min(k + 1, len(line) - 1)
            h = np.array(found, dtype=np.int64) + ends[s]
        out.append(h[:-1] if st.repeat else h)  # drop the zero-length closing of a repeat
    del firsts
    return out


def _span_errors(
    strokes: Sequence[_Stroke], method: Method, tol: float, h: float
) -> tuple[list[FloatArray], list[IntArray]]:
    """Per stroke: the error of each span and where to split it (a sample index)."""
    from scipy.spatial import cKDTree

    drawing = _drawing(strokes)
    flat, offsets = smooth_segments(drawing, method=method, tolerance=_REDRAW_SHARE * tol)
    redraw = flat.view(np.complex128)[:, 0]
    bounds = _boundaries(redraw, offsets, drawing, strokes)
    # Redraw: the edges of each span, subdivided to spacing h, plus the span's last point.
    starts = np.concatenate([b[:-1] for b in bounds])
    stops = np.concatenate([b[1:] for b in bounds])
    n_spans = len(starts)
    edge = _ranges(starts, stops)
    edge_span = np.repeat(np.arange(n_spans), stops - starts)
    d = redraw[edge + 1] - redraw[edge]
    # A redraw far off (early rounds) can be much longer than the outline: it is then
    # measured at a coarser spacing (its spans fail by far whatever the spacing).
    h_redraw = max(h, float(np.abs(d).sum()) / (2 * MAX_SAMPLES))
    sub = np.maximum(np.ceil(np.abs(d) / h_redraw), 1).astype(np.int64)
    e_of = np.repeat(np.arange(len(edge)), sub)
    frac = (np.arange(int(sub.sum())) - (np.cumsum(sub) - sub)[e_of]) / sub[e_of]
    r_pts = np.concatenate([redraw[edge[e_of]] + d[e_of] * frac, redraw[stops]])
    r_lab = np.concatenate([edge_span[e_of], np.arange(n_spans)])
    # Original: the samples of each span, both ends included.
    sample_base = np.cumsum([0] + [len(st.samples) for st in strokes])
    all_samples = np.concatenate([st.samples for st in strokes])
    c_lo = np.concatenate([st.chosen[:-1] + sample_base[s] for s, st in enumerate(strokes)])
    c_hi = np.concatenate([st.chosen[1:] + sample_base[s] for s, st in enumerate(strokes)])
    o_idx = _ranges(c_lo, c_hi + 1)
    o_lab = np.repeat(np.arange(n_spans), c_hi + 1 - c_lo)
    o_pts = all_samples[o_idx]
    reach = max(float(np.abs(all_samples).max()), float(np.abs(r_pts).max()), 1.0)
    sep = 8.0 * reach + 1.0  # farther than any two points of the same span can be

    def embed(z: ComplexArray, lab: IntArray) -> FloatArray:
        return np.stack([z.real, z.imag, lab * sep], axis=1)

    o_emb, r_emb = embed(o_pts, o_lab), embed(r_pts, r_lab)
    # Distances past the cap only say "far too far": the search stops there (much faster).
    cap = _DISTANCE_CAP * tol
    d1, _ = cKDTree(r_emb).query(o_emb, distance_upper_bound=cap)  # original -> redraw
    d2, _ = cKDTree(o_emb).query(r_emb, distance_upper_bound=cap)  # redraw -> original
    d1, d2 = np.minimum(d1, cap), np.minimum(d2, cap)
    err = np.zeros(n_spans)
    np.maximum.at(err, o_lab, d1)
    np.maximum.at(err, r_lab, d2)
    order = np.lexsort((-d1, o_lab))
    _, first = np.unique(o_lab[order], return_index=True)
    worst = o_idx[order[first]]
    cuts = np.cumsum([len(st.chosen) - 1 for st in strokes])[:-1]
    worst_local = [w - sample_base[s] for s, w in enumerate(np.split(worst, cuts))]
    return np.split(err, cuts), worst_local


def _measure(
    strokes: Sequence[_Stroke], which: Sequence[int], errs: list[FloatArray], ctx: _Context
) -> None:
    """Measure the strokes ``which`` again (the others have not changed)."""
    if not which:
        return
    e, _ = _span_errors([strokes[s] for s in which], ctx.method, ctx.tol, ctx.h)
    for s, es in zip(which, e, strict=True):
        errs[s] = es
    ctx.rounds += 1


@dataclass
class _Context:
    method: Method
    tol: float
    h: float
    rounds: int = 0


def _fixed(st: _Stroke) -> IntArray:
    """Sample indices that stay points whatever the tolerance: the ends and the corners."""
    return np.union1d(st.nodes[st.corner], [0, len(st.samples) - 1]).astype(np.int64)


def _respace(st: _Stroke, err: FloatArray, tol: float) -> bool:
    """Spread the points anew over every cluster of consecutive failing spans.

    A cluster runs between two points that stay: fixed points (ends, corners) or the ends
    of spans within the tolerance. Its span k wants n_k = (err_k / tol)^(1/_ORDER) sub-spans
    (the redraw's error falls roughly with the cube of the spacing); the cluster gets
    N = ceil(Σ n_k) spans, at least one more than it had, placed by equidistributing that
    density along its samples (as a mesh is adapted to an error estimate). Returns False
    when no cluster has room for more.
    """
    fail = err > tol
    keep = ~(np.concatenate([[False], fail]) & np.concatenate([fail, [False]]))
    keep |= np.isin(st.chosen, _fixed(st))
    if st.closed and not st.repeat:
        keep[-2] = True  # the loop's end point must stay smooth (not the corner before it)
    anchors = np.flatnonzero(keep)
    changed = False
    new_chosen: list[IntArray] = [st.chosen[anchors]]
    for lo, hi in zip(anchors[:-1].tolist(), anchors[1:].tolist(), strict=True):
        pts = st.chosen[lo : hi + 1]
        e = err[lo:hi]
        if not fail[lo:hi].any() or pts[-1] - pts[0] < 2:
            new_chosen.append(pts)
            continue
        want = np.maximum(e / tol, 1.0) ** (1.0 / _ORDER)
        spans = max(int(np.ceil(want.sum() * _DAMPING)), len(e) + 1)
        spans = min(spans, int(pts[-1] - pts[0]))
        phi = np.concatenate([[0.0], np.cumsum(want)])
        inner = np.interp(np.arange(1, spans) * (phi[-1] / spans), phi, pts.astype(float))
        new = np.unique(np.clip(np.rint(inner).astype(np.int64), pts[0] + 1, pts[-1] - 1))
        new_chosen.append(new)
        changed |= len(new) + 1 > len(e) or not np.array_equal(new, pts[1:-1])
    st.chosen = np.unique(np.concatenate(new_chosen))
    _ensure_minimum(st)
    return changed


def _refine(strokes: list[_Stroke], errs: list[FloatArray], ctx: _Context) -> None:
    """Respace the runs that have a span beyond the tolerance until none has (or no room)."""
    while ctx.rounds < _MAX_ROUNDS:
        changed = [
            s
            for s, st in enumerate(strokes)
            if (errs[s] > ctx.tol).any() and _respace(st, errs[s], ctx.tol)
        ]
        if not changed:
            return
        _measure(strokes, changed, errs, ctx)


def _removable(st: _Stroke, phase: int) -> IntArray:
    """Positions in ``chosen`` of points that may go: inner, not corners, not a loop's end."""
    n = len(st.chosen)
    last = n - 2 if (st.closed and not st.repeat) else n - 1
    pos: IntArray = np.arange(1, last)
    pos = pos[pos % _PRUNE_STRIDE == phase]
    if len(pos) == 0:
        return pos
    at = np.minimum(np.searchsorted(st.nodes, st.chosen[pos]), len(st.nodes) - 1)
    corner = (st.nodes[at] == st.chosen[pos]) & st.corner[at]
    out: IntArray = pos[~corner]
    return out


def _prune(strokes: list[_Stroke], errs: list[FloatArray], ctx: _Context) -> None:
    """Take out points the redraw does not need: in each of ``_PRUNE_STRIDE`` phases, every
    stride-th point (far enough apart that their spans' tangents do not interact) whose two
    spans have slack is removed, the strokes measured again, and removals that broke the
    tolerance near them are undone."""
    for phase in range(_PRUNE_STRIDE):
        trial: dict[int, IntArray] = {}
        for s, st in enumerate(strokes):
            pos = _removable(st, phase)
            if len(pos):
                e = errs[s]
                pos = pos[np.maximum(e[pos - 1], e[pos]) < _PRUNE_SLACK * ctx.tol]
                if st.closed:  # a loop keeps three points
                    spare = len(st.chosen) - (0 if st.repeat else 1) - 3
                    pos = pos[: max(spare, 0)]
            if len(pos):
                trial[s] = st.chosen[pos]
                st.chosen = np.delete(st.chosen, pos)
        _measure(strokes, list(trial), errs, ctx)
        undone: list[int] = []
        for s, removed in trial.items():
            st, e = strokes[s], errs[s]
            q = np.searchsorted(st.chosen, removed)
            near = np.stack([np.clip(q + k, 0, len(e) - 1) for k in range(-3, 2)], axis=1)
            broke = e[near].max(axis=1) > ctx.tol
            if broke.any():
                st.chosen = np.union1d(st.chosen, removed[broke])
                undone.append(s)
        _measure(strokes, undone, errs, ctx)


def fit_outlines(
    outlines: Sequence[tuple[ComplexArray, bool]],
    *,
    tolerance: float,
    method: Method,
    corner_angle: float = 10.0,
    prune: bool = True,
) -> Fit:
    """Typed points for every outline (a (k, 4) array of cubic controls and a closed flag),
    as one drawing whose redraw by ``method`` stays within ``tolerance`` (see the module
    docstring). Raises ValueError when no outline has any length.
    """
    cos_corner = float(np.cos(np.radians(corner_angle)))
    bound = sum(
        float(3.0 * np.abs(np.diff(c, axis=1)).max(axis=1).sum()) for c, _ in outlines if len(c)
    )
    h = max(_SPACING_SHARE * tolerance, bound / MAX_SAMPLES)
    strokes: list[_Stroke] = []
    kept: list[int] = []
    for k, (ctrl, closed) in enumerate(outlines):
        st = _prepare(np.asarray(ctrl, dtype=np.complex128).reshape(-1, 4), closed, h, cos_corner)
        if st is not None:
            strokes.append(st)
            kept.append(k)
    if not strokes:
        raise ValueError("no outline has any length")
    ctx = _Context(method, float(tolerance), h)
    errs: list[FloatArray] = [np.empty(0)] * len(strokes)
    _measure(strokes, range(len(strokes)), errs, ctx)
    _refine(strokes, errs, ctx)
    if prune and sum(len(st.samples) for st in strokes) <= _PRUNE_SAMPLES:
        _prune(strokes, errs, ctx)
        _refine(strokes, errs, ctx)
    per_stroke = np.array([float(e.max()) if len(e) else 0.0 for e in errs])
    return Fit(_drawing(strokes), per_stroke, tuple(kept), ctx.rounds)
