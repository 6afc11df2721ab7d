"""Tangents by parabolic approximation (SPEC section 2, the paper's Figure 8).

For the segment P_{i-1} -> P_i the backward parabola through P_{i-2}, P_{i-1}, P_i and the
forward parabola through P_{i-1}, P_i, P_{i+1} (each with its axis perpendicular to its outer
chord) each give the intersection of their tangents at P_{i-1} and P_i; Q_i is the midpoint of
the two. Points are complex numbers x + iy here, and all segments are computed at once.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .drawing import END, SMOOTH, Drawing

__all__ = ["Segments", "closing_controls", "drawn_segments", "tangent_controls"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.int64]

# A middle point whose projection falls within this fraction of a chord end (or outside the
# chord) makes its parabola degenerate: the tangents meet at infinity or behind the points.
_EDGE = 1e-9
# Points per block: a block's temporaries (a few hundred kB) stay in the cache.
_BLOCK = 8192


def as_complex(points: FloatArray) -> ComplexArray:
    """An (n, 2) float64 array seen as n complex numbers x + iy (a copy only if needed)."""
    return np.ascontiguousarray(points, dtype=np.float64).view(np.complex128)[:, 0]


def _parabolas(
    z_l: ComplexArray,
    z_m: ComplexArray,
    z_r: ComplexArray,
    usable: BoolArray,
    *,
    out: tuple[ComplexArray, ComplexArray, BoolArray] | None = None,
) -> tuple[ComplexArray, ComplexArray, BoolArray]:
    """The parabola through L, M, R (axis perpendicular to LR) for each middle point M.

    It serves two segments (SPEC section 2): it is the forward parabola of L -> M and the
    backward parabola of M -> R. In the chord's frame (L at 0, R at 1) M sits at
    w = (M − L)/(R − L) = s + ih and the parabola is v = a·u·(u − 1), a = h/(s(s − 1)).
    Its tangents at u1 and u2 meet at u = (u1 + u2)/2, v = a(u1·u2 − (u1 + u2)/2); hence

    - tangents at L and M (for L -> M):  u + iv = s/2 + i·h/(2(1 − s)),
    - tangents at M and R (for M -> R):  u + iv = (s + 1)/2 + i·h/(2s).

    Since M = L + (R − L)(s + ih), these points are the segments' midpoints plus
    k·ρ and k/ρ, with k = i·h·(R − L)/2 and ρ = s/(1 − s). The two offsets are returned
    (``off_in`` for L -> M, ``off_out`` for M -> R), with ``ok`` False where the parabola may
    not be used or is degenerate (L = R, or M projecting onto or beyond a chord end, which
    puts a tangent intersection at infinity). Results go into ``out`` when given.
    """
    if out is None:
        n = len(z_m)
        out = (np.empty(n, np.complex128), np.empty(n, np.complex128), np.empty(n, bool))
    off_in, off_out, ok = out
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # Written with out= into a few buffers: at 100,000 points, fresh temporaries cost
        # as much as the arithmetic.
        n = len(z_m)
        chord = np.subtract(z_r, z_l)
        w = np.subtract(z_m, z_l)
        np.divide(w, chord, out=w)
        s, h = w.real, w.imag
        one_minus_s = np.subtract(1.0, s)
        ratio = np.empty(n)
        k = np.multiply(h, 0.5j)  # k = i·h·(R − L)/2
        np.multiply(k, chord, out=k)
        np.multiply(k, np.divide(s, one_minus_s, out=ratio), out=off_in)
        np.multiply(k, np.divide(one_minus_s, s, out=ratio), out=off_out)
        np.logical_and(usable, s > _EDGE, out=ok)
        ok &= one_minus_s > _EDGE
        # Finite inputs and s inside the chord give finite offsets; only overflow (points
        # near the float range's end) is left to catch.
        ok &= np.isfinite(k)
        ok &= np.isfinite(ratio)
    return off_in, off_out, ok


def _combine(
    z_a: ComplexArray,
    z_b: ComplexArray,
    off_back: ComplexArray,
    ok_back: BoolArray,
    off_fwd: ComplexArray,
    ok_fwd: BoolArray,
) -> ComplexArray:
    """Q_i: the mean of the two parabolas' points, the one usable point, or the midpoint.

    The parabolas' points are given as offsets from the segment's midpoint. A zero-length
    segment (a repeated point) makes both its parabolas degenerate (s = 0 or 1), so its
    control is its midpoint: the point itself.
    """
    with np.errstate(invalid="ignore", over="ignore"):
        # Q = (P_a + P_b + off_back + off_fwd) / 2, in four passes without temporaries.
        q = z_a + z_b
        q += off_back
        q += off_fwd
        q *= 0.5
    # Most segments have both parabolas; mend the others one by one.
    odd = np.flatnonzero(~(ok_back & ok_fwd))
    if len(odd):
        ob, of = ok_back[odd], ok_fwd[odd]
        mid = 0.5 * (z_a[odd] + z_b[odd])
        fix = np.where(ob, mid + off_back[odd], mid)
        q[odd] = np.where(of, mid + off_fwd[odd], fix)
    return q


@dataclass(frozen=True)
class Segments:
    """The drawn segments of a drawing, stroke by stroke, as complex numbers.

    Each closing segment (end -> start of a closed stroke) follows its stroke's last open
    segment. ``prev`` and ``next`` are the points before P1 and after P2 along the stroke;
    they mean something only where ``back_ok`` / ``fwd_ok`` say P1 / P2 is a smooth joint
    (a ``smooth`` point, or the ``start``/``end`` of a closed stroke).
    """

    p1: ComplexArray
    q: ComplexArray
    p2: ComplexArray
    prev: ComplexArray
    next: ComplexArray
    back_ok: BoolArray
    fwd_ok: BoolArray
    last_in_stroke: BoolArray


def _point_parabolas(drawing: Drawing) -> tuple[ComplexArray, ComplexArray, BoolArray]:
    """off_in, off_out and ok of the parabola centred on each point (n entries each).

    A parabola is used only where its middle point is a smooth joint: a ``smooth`` point, or
    the ``start``/``end`` of a closed stroke, whose neighbours wrap around the loop.
    """
    z = as_complex(drawing.points)
    codes = drawing.codes
    n = len(z)
    off_in = np.empty(n, dtype=np.complex128)
    off_out = np.empty(n, dtype=np.complex128)
    ok = np.empty(n, dtype=bool)
    off_in[[0, -1]] = off_out[[0, -1]] = 0.0
    ok[[0, -1]] = False
    if n >= 3:
        smooth_mid = codes[1:-1] == SMOOTH
        # In blocks that keep the temporaries in the cache (see _BLOCK).
        for lo in range(1, n - 1, _BLOCK):
            hi = min(lo + _BLOCK, n - 1)
            _parabolas(
                z[lo - 1 : hi - 1],
                z[lo:hi],
                z[lo + 1 : hi + 1],
                smooth_mid[lo - 1 : hi - 1],
                out=(off_in[lo:hi], off_out[lo:hi], ok[lo:hi]),
            )
    if any(drawing.closed):
        bounds = drawing.stroke_bounds[np.array(drawing.closed)]
        first, last = bounds[:, 0], bounds[:, 1]
        mids = np.concatenate([first, last])
        left = np.concatenate([last, last - 1])
        right = np.concatenate([first + 1, first])
        off_in[mids], off_out[mids], ok[mids] = _parabolas(
            z[left], z[mids], z[right], np.ones(len(mids), dtype=bool)
        )
    return off_in, off_out, ok


def tangent_controls(drawing: Drawing) -> FloatArray:
    """Q for each segment i -> i+1 as an (n-1, 2) array (SPEC section 2).

    The segment is drawn with tangents P_i Q and P_{i+1} Q. Rows at pen-up gaps (from an
    ``end`` to the next ``start``) are NaN. Corners and stroke ends cut the smooth runs:
    only parabolas whose middle point is a smooth joint are used; with one parabola Q is its
    tangent intersection, with none (or only degenerate ones) Q is the segment's midpoint,
    a straight line. The closing segments of closed strokes are in :func:`closing_controls`.
    """
    z = as_complex(drawing.points)
    off_in, off_out, ok = _point_parabolas(drawing)
    q = _combine(z[:-1], z[1:], off_out[:-1], ok[:-1], off_in[1:], ok[1:])
    q[drawing.codes[:-1] == END] = complex(np.nan, np.nan)
    return q.view(np.float64).reshape(-1, 2)


def closing_controls(drawing: Drawing) -> FloatArray:
    """Q of the closing segment (end -> start) of each stroke; NaN rows for open strokes."""
    out = np.full(len(drawing.stroke_bounds), complex(np.nan, np.nan))
    strokes = np.flatnonzero(drawing.closed)
    if len(strokes):
        z = as_complex(drawing.points)
        off_in, off_out, ok = _point_parabolas(drawing)
        first, last = drawing.stroke_bounds[strokes, 0], drawing.stroke_bounds[strokes, 1]
        out[strokes] = _combine(
            z[last], z[first], off_out[last], ok[last], off_in[first], ok[first]
        )
    return out.view(np.float64).reshape(-1, 2)


def drawn_segments(drawing: Drawing) -> Segments:
    """Every drawn segment with its control Q, in drawing order (SPEC sections 2-3)."""
    z = as_complex(drawing.points)
    codes = drawing.codes
    off_in, off_out, ok = _point_parabolas(drawing)
    a = np.flatnonzero(codes[:-1] != END)
    closed = np.flatnonzero(drawing.closed)
    last_in_stroke = codes[a + 1] == END
    if len(closed):
        first, last = drawing.stroke_bounds[closed, 0], drawing.stroke_bounds[closed, 1]
        # Each closing segment goes right after the row ending on its stroke's last point.
        at = np.searchsorted(a, last - 1, side="right")
        a = np.insert(a, at, last)
        last_in_stroke = np.insert(last_in_stroke, at, True)
        last_in_stroke[at + np.arange(len(at)) - 1] = False
        b = a + 1
        b[at + np.arange(len(at))] = first
    else:
        b = a + 1
    # The neighbours along the loop (used by the cubic generators).
    n = len(z)
    before = np.arange(-1, n - 1)
    after = np.arange(1, n + 1)
    joint = codes == SMOOTH
    if len(closed):
        before[first] = last
        after[last] = first
        joint[first] = joint[last] = True
    z_a, z_b = z[a], z[b]
    q = _combine(z_a, z_b, off_out[a], ok[a], off_in[b], ok[b])
    return Segments(
        p1=z_a,
        q=q,
        p2=z_b,
        prev=z[np.clip(before[a], 0, n - 1)],
        next=z[np.clip(after[b], 0, n - 1)],
        back_ok=joint[a],
        fwd_ok=joint[b],
        last_in_stroke=last_in_stroke,
    )
