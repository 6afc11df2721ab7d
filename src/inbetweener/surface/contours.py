"""Level curves of a function sampled on a grid, refined to a tolerance; outlines from pieces.

Used by the turning head (:mod:`inbetweener.surface`, SPEC section 6, beyond the paper) to
find where a surface turns away from the view (the contour generator) and where its body
ends (the rim). :func:`level_chains` is marching squares: the cells whose corners change sign
give segments between grid edges, chained into polylines (each grid edge is shared by two
cells, so the segments join up). :func:`refine_crossings` then moves each edge's crossing onto
the true level curve by bisection along the edge, with the exact function: the curve's
points are accurate to the tolerance, not to the grid. :func:`order_pieces` orders the pieces of
several curves along one outline.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .._types import FloatArray, IntArray

Arr = FloatArray

__all__ = [
    "Chain",
    "contour_path",
    "densify",
    "edge_start_values",
    "level_chains",
    "order_pieces",
    "refine_crossings",
    "runs_of",
    "signed_area",
    "visible_runs",
]


@dataclass(frozen=True)
class Chain:
    """A level curve as the grid edges it crosses, in order; ``closed`` for a loop."""

    edges: IntArray
    closed: bool


def _edge_nodes(edges: IntArray, nx: int, ny: int) -> tuple[IntArray, IntArray, IntArray, IntArray]:
    """Row and column of the two nodes of each edge. Horizontal edges (i, j)-(i, j+1) come
    first, numbered i·(nx − 1) + j; then vertical ones (i, j)-(i+1, j), H + i·nx + j."""
    n_h = ny * (nx - 1)
    horizontal = edges < n_h
    k = np.where(horizontal, edges, edges - n_h)
    i = np.where(horizontal, k // (nx - 1), k // nx)
    j = np.where(horizontal, k % (nx - 1), k % nx)
    return i, j, np.where(horizontal, i, i + 1), np.where(horizontal, j + 1, j)


def level_chains(values: Arr) -> list[Chain]:
    """The zero level of ``values`` (ny, nx) as chains of crossed edges (marching squares).

    A node is positive where its value is > 0. Cells with a NaN corner are skipped (the level
    curve stops at the cell before). A saddle cell (signs alternating around it) is resolved
    by the mean of its corners, as the centre's sign.
    """
    ny, nx = values.shape
    n_h = ny * (nx - 1)
    a, b = values[:-1, :-1], values[:-1, 1:]
    c, d = values[1:, 1:], values[1:, :-1]
    ok = np.isfinite(a) & np.isfinite(b) & np.isfinite(c) & np.isfinite(d)
    sa, sb, sc, sd = a > 0, b > 0, c > 0, d > 0
    ii, jj = np.mgrid[0 : ny - 1, 0 : nx - 1]
    # Bottom (a-b), right (b-c), top (d-c), left (a-d) edges of every cell.
    edge = np.stack(
        [ii * (nx - 1) + jj, n_h + ii * nx + jj + 1, (ii + 1) * (nx - 1) + jj, n_h + ii * nx + jj],
        axis=-1,
    )
    cross = np.stack([sa != sb, sb != sc, sd != sc, sa != sd], axis=-1) & ok[..., None]
    count = cross.sum(axis=-1)
    pairs: list[IntArray] = []
    two = count == 2
    if two.any():
        e, x = edge[two], cross[two]
        first = np.argmax(x, axis=1)
        second = 3 - np.argmax(x[:, ::-1], axis=1)
        rows = np.arange(len(e))
        pairs.append(np.stack([e[rows, first], e[rows, second]], axis=1))
    four = count == 4
    if four.any():
        e = edge[four]
        centre = (a + b + c + d)[four] > 0
        joined_ac = centre == sa[four]
        # a and c joined through the centre: cut off corners b (edges 0, 1) and d (2, 3);
        # otherwise cut off a (0, 3) and c (1, 2).
        first = np.where(joined_ac[:, None], e[:, [0, 2]], e[:, [0, 1]])
        second = np.where(joined_ac[:, None], e[:, [1, 3]], e[:, [3, 2]])
        pairs.append(np.stack([first.ravel(), second.ravel()], axis=1))
    if not pairs:
        return []
    return _chain(np.concatenate(pairs))


def _chain(segments: IntArray) -> list[Chain]:
    """Join segments (pairs of edge ids) that share edges into chains, open ones first."""
    at: dict[int, list[int]] = {}
    for s, (e0, e1) in enumerate(segments.tolist()):
        at.setdefault(e0, []).append(s)
        at.setdefault(e1, []).append(s)
    used = np.zeros(len(segments), dtype=bool)
    seg = segments.tolist()
    chains: list[Chain] = []

    def walk(start_edge: int, s: int) -> list[int]:
        out = [start_edge]
        edge = start_edge
        while True:
            used[s] = True
            e0, e1 = seg[s]
            edge = e1 if e0 == edge else e0
            out.append(edge)
            nxt = [t for t in at[edge] if not used[t]]
            if not nxt:
                return out
            s = nxt[0]

    ends = [e for e, ss in at.items() if len(ss) == 1]
    for e in ends:
        s = at[e][0]
        if not used[s]:
            chains.append(Chain(np.array(walk(e, s), dtype=np.int64), False))
    for s in range(len(seg)):
        if not used[s]:
            path = walk(seg[s][0], s)
            chains.append(Chain(np.array(path[:-1], dtype=np.int64), True))
    return chains


def edge_start_values(edges: IntArray, values: Arr) -> Arr:
    """``values`` (ny, nx) at the first node of each grid edge."""
    ny, nx = values.shape
    i0, j0, _, _ = _edge_nodes(edges, nx, ny)
    return np.asarray(values[i0, j0], dtype=np.float64)


def refine_crossings(
    edges: IntArray,
    xs: Arr,
    ys: Arr,
    first: Arr,
    fn: Callable[[Arr, Arr], Arr],
    *,
    tolerance: float,
    positive_side: bool = False,
) -> Arr:
    """The (k, 2) points where ``fn`` changes sign on each grid edge, by bisection.

    ``first`` is fn at each edge's first node (:func:`edge_start_values`), which tells
    which way the edge crosses; each step halves its bracket, until it is below
    ``tolerance``. A NaN midpoint counts as the far side. The point is the final bracket's
    middle, or with ``positive_side`` its end where fn > 0 (for a region's boundary: a point
    inside it).
    """
    i0, j0, i1, j1 = _edge_nodes(edges, len(xs), len(ys))
    p0 = np.stack([xs[j0], ys[i0]], axis=1)
    p1 = np.stack([xs[j1], ys[i1]], axis=1)
    near_positive = first > 0
    length = float(np.hypot(*(p1 - p0).T).max()) if len(edges) else 0.0
    steps = max(int(np.ceil(np.log2(max(length / tolerance, 1.0)))), 1)
    lo = np.zeros(len(edges))
    hi = np.ones(len(edges))
    delta = p1 - p0
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        pts = p0 + mid[:, None] * delta
        with np.errstate(invalid="ignore"):
            same = (fn(pts[:, 0], pts[:, 1]) > 0) == near_positive
        lo = np.where(same, mid, lo)
        hi = np.where(same, hi, mid)
    at = np.where(near_positive, lo, hi) if positive_side else 0.5 * (lo + hi)
    return np.asarray(p0 + at[:, None] * delta, dtype=np.float64)


def order_pieces(pieces: list[Arr]) -> list[Arr]:
    """Order polyline pieces lying along one closed outline, in any order and direction.

    Greedy, growing at both ends: from the longest piece, repeatedly take the piece with an
    end nearest either end of the chain so far, turned to continue it there. The gaps left
    between consecutive pieces (where one curve passes behind another, or near a rim) are
    the caller's to close.
    """
    pieces = [p for p in pieces if len(p)]
    if not pieces:
        return []
    lengths = [float(np.hypot(*np.diff(p, axis=0).T).sum()) if len(p) > 1 else 0.0 for p in pieces]
    first = int(np.argmax(lengths))
    chain = [pieces[first]]
    left = [p for k, p in enumerate(pieces) if k != first]
    starts = np.array([p[0] for p in left]).reshape(-1, 2)
    finishes = np.array([p[-1] for p in left]).reshape(-1, 2)
    used = np.zeros(len(left), dtype=bool)
    head, tail = chain[0][0], chain[0][-1]
    front: list[Arr] = []
    for _ in range(len(left)):
        # Distances: piece start to the tail, piece end to the tail, and likewise the head.
        d = np.stack(
            [
                np.hypot(*(starts - tail).T),
                np.hypot(*(finishes - tail).T),
                np.hypot(*(finishes - head).T),
                np.hypot(*(starts - head).T),
            ]
        )
        d[:, used] = np.inf
        how, k = np.unravel_index(int(np.argmin(d)), d.shape)
        used[k] = True
        piece = left[k] if how in (0, 2) else left[k][::-1]
        if how < 2:
            chain.append(piece)
            tail = piece[-1]
        else:
            front.append(piece)
            head = piece[0]
    return front[::-1] + chain


def signed_area(ring: Arr) -> float:
    """The shoelace area of a closed polyline (positive counter-clockwise in x-right,
    y-up axes)."""
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def densify(line: Arr, step: float) -> Arr:
    """Subdivide a polyline so that no piece is longer than ``step`` (its points are kept)."""
    seg = np.hypot(*np.diff(line, axis=0).T)
    pieces = np.maximum(np.ceil(seg / step).astype(np.int64), 1)
    if np.all(pieces == 1):
        return line
    starts = np.repeat(line[:-1], pieces, axis=0)
    deltas = np.repeat(np.diff(line, axis=0) / pieces[:, None], pieces, axis=0)
    offset = np.arange(int(pieces.sum())) - np.repeat(np.cumsum(pieces) - pieces, pieces)
    return np.asarray(np.vstack([starts + offset[:, None] * deltas, line[-1:]]), dtype=np.float64)


def visible_runs(pts2: Arr, facing: Arr, hidden: NDArray[np.bool_] | None = None) -> list[Arr]:
    """Split a projected polyline where it turns away or goes behind another part of the
    head. Where the facing value crosses zero (the terminator) the cut is interpolated
    there; where it goes behind, half-way between the samples (at most half a step off)."""
    vis = facing > 0
    if hidden is not None:
        vis &= ~hidden
    runs: list[Arr] = []
    current: list[Arr] = []
    for k in range(len(pts2)):
        if vis[k]:
            if not current and k > 0 and not vis[k - 1]:
                current.append(_cut(pts2, facing, k - 1, k))
            current.append(pts2[k])
        elif current:
            current.append(_cut(pts2, facing, k - 1, k))
            runs.append(np.array(current))
            current = []
    if current:
        runs.append(np.array(current))
    return [r for r in runs if len(r) >= 2]


def _cut(pts2: Arr, facing: Arr, i: int, j: int) -> Arr:
    a, b = facing[i], facing[j]
    u = a / (a - b) if (a > 0) != (b > 0) else 0.5
    return np.asarray(pts2[i] + u * (pts2[j] - pts2[i]), dtype=np.float64)


def runs_of(mask: NDArray[np.bool_], *, closed: bool = False) -> list[IntArray]:
    """Index runs where ``mask`` holds; on a closed curve a run may wrap around its end.
    A closed curve true everywhere is one run of all its indices."""
    n = len(mask)
    if not mask.any():
        return []
    if closed and mask.all():
        return [np.arange(n)]
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    runs = [np.arange(a, b) for a, b in zip(starts, stops, strict=True)]
    if closed and len(runs) > 1 and mask[0] and mask[-1]:
        runs[0] = np.concatenate([runs.pop(), runs[0]])
    return runs


def _nearest(point: Arr, line: Arr) -> tuple[float, float]:
    """Distance from ``point`` to a polyline, and where it is nearest (segment k plus the
    fraction along it)."""
    a, ab = line[:-1], np.diff(line, axis=0)
    l2 = np.einsum("ij,ij->i", ab, ab)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.where(l2 > 0, np.einsum("ij,ij->i", point - a, ab) / l2, 0.0)
    u = np.clip(u, 0.0, 1.0)
    d = np.hypot(*(a + u[:, None] * ab - point).T)
    k = int(np.argmin(d))
    return float(d[k]), k + float(u[k])


def contour_path(a: Arr, b: Arr, lines: list[tuple[Arr, bool]], *, max_gap: float) -> Arr | None:
    """The points of a polyline from near ``a`` to near ``b``: along whichever of ``lines``
    (each (polyline, closed); a closed one repeats its first point at the end) passes within
    ``max_gap`` of both, the nearest; around a closed one, the shorter way. None where no
    line passes near both. Only the line's own points between the two are returned."""
    best: tuple[float, Arr, bool, float, float] | None = None
    for line, closed in lines:
        if len(line) < 2:
            continue
        da, pa = _nearest(a, line)
        db, pb = _nearest(b, line)
        gap = max(da, db)
        if gap <= max_gap and (best is None or gap < best[0]):
            best = (gap, line, closed, pa, pb)
    if best is None:
        return None
    _, line, closed, pa, pb = best
    forward = np.arange(int(np.floor(pa)) + 1, int(np.ceil(pb))) if pa <= pb else None
    backward = np.arange(int(np.ceil(pa)) - 1, int(np.floor(pb)), -1) if pa > pb else None
    idx = forward if forward is not None else backward
    assert idx is not None
    if closed:
        n = len(line) - 1  # the last point repeats the first
        other = (
            np.arange(int(np.ceil(pa)) - 1, int(np.floor(pb)) - n, -1) % n
            if pa <= pb
            else np.arange(int(np.floor(pa)) + 1, int(np.ceil(pb)) + n) % n
        )
        arc = np.hypot(*np.diff(line, axis=0).T)
        if _length(line, other, arc) < _length(line, idx, arc):
            idx = other
    return np.asarray(line[idx], dtype=np.float64)


def _length(line: Arr, idx: IntArray, arc: Arr) -> float:
    if len(idx) < 2:
        return 0.0
    return float(np.hypot(*np.diff(line[idx], axis=0).T).sum())
