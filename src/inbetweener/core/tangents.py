"""Tangents by parabolic approximation (SPEC section 2, the paper's Figure 8).

For the segment P_{i-1} -> P_i the backward parabola through P_{i-2}, P_{i-1}, P_i and the
forward parabola through P_{i-1}, P_i, P_{i+1} (each with its axis perpendicular to its outer
chord) each give the intersection of their tangents at P_{i-1} and P_i; Q_i is the midpoint of
the two. Points are complex numbers x + iy here, and all segments are computed at once.

Two rules here are ours, not the paper's (SPEC section 2 lists them):

- A middle point projecting outside its chord (a hairpin) gives a parabola that visits the
  three points out of order along its axis; it is not used. It fades out on the way there:
  a parabola whose middle point projects within ``HAIRPIN_BAND`` of its chord's length of
  an end counts less and less, and not at all at the end, so that a point dragged across
  the rule moves the curve a little, not by a jump (the parabola's meet with the nearer end
  still has full weight at the threshold: a pop of 0.65 segment lengths before).
- A tangent meet far from its segment is faded out: a parabola's point counts fully while it
  is within ``REACH`` segment lengths of the segment's midpoint, less and less up to twice
  that, and not at all beyond (the other parabola or the midpoint serves). Nearly collinear
  or nearly doubled-back points otherwise put Q thousands of lengths away: a spike.

:mod:`inbetweener.core.joints` builds, on these Q, the control triangles of the
``"analog_smooth"`` generator: one tangent direction shared at each smooth joint.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .._types import BoolArray, ComplexArray, FloatArray, IntArray
from .drawing import END, SMOOTH, Drawing
from .parabolas import _BLOCK, HAIRPIN_BAND, REACH, _ParabolaArrays, _parabolas, _Work, as_complex
from .tangent_mend import _combine, _Side

__all__ = [
    "HAIRPIN_BAND",
    "REACH",
    "Segments",
    "Triangles",
    "closing_controls",
    "drawn_segments",
    "tangent_controls",
    "unit_vectors",
]


@dataclass(frozen=True)
class Segments:
    """The drawn segments of a drawing, stroke by stroke, as complex numbers.

    Each closing segment (end -> start of a closed stroke) follows its stroke's last open
    segment. ``prev`` and ``next`` are the points before P1 and after P2 along the stroke;
    they mean something only where ``back_ok`` / ``fwd_ok`` say P1 / P2 is a smooth joint
    (a ``smooth`` point, or the ``start``/``end`` of a closed stroke). ``a`` and ``b`` are
    the indices of P1 and P2 in the drawing.
    """

    p1: ComplexArray
    q: ComplexArray
    p2: ComplexArray
    prev: ComplexArray
    next: ComplexArray
    back_ok: BoolArray
    fwd_ok: BoolArray
    last_in_stroke: BoolArray
    a: IntArray
    b: IntArray


class Triangles(NamedTuple):
    """Control triangles P1 Q P2 in drawing order; ``last_in_stroke`` ends each stroke."""

    p1: ComplexArray
    q: ComplexArray
    p2: ComplexArray
    last_in_stroke: BoolArray


def _point_parabolas(drawing: Drawing) -> _ParabolaArrays:
    """off_in, off_out, ok and tame of the parabola centred on each point (n entries each).

    A parabola is used only where its middle point is a smooth joint: a ``smooth`` point, or
    the ``start``/``end`` of a closed stroke, whose neighbours wrap around the loop.
    """
    z = as_complex(drawing.points)
    codes = drawing.codes
    n = len(z)
    par = _ParabolaArrays(
        np.empty(n, dtype=np.complex128),
        np.empty(n, dtype=np.complex128),
        np.empty(n, dtype=bool),
        np.empty(n, dtype=bool),
        np.empty(n, dtype=np.float64),
    )
    for arr, empty in zip(par, (0.0, 0.0, False, False, 0.0), strict=True):
        arr[[0, -1]] = empty
    if n >= 3:
        smooth_mid = codes[1:-1] == SMOOTH
        work = _Work(min(_BLOCK, n - 2))
        # In blocks that keep the temporaries in the cache (see _BLOCK).
        for lo in range(1, n - 1, _BLOCK):
            hi = min(lo + _BLOCK, n - 1)
            _parabolas(
                z[lo - 1 : hi - 1],
                z[lo:hi],
                z[lo + 1 : hi + 1],
                smooth_mid[lo - 1 : hi - 1],
                out=_ParabolaArrays(
                    par.off_in[lo:hi],
                    par.off_out[lo:hi],
                    par.ok[lo:hi],
                    par.tame[lo:hi],
                    par.edge[lo:hi],
                ),
                work=work,
            )
    if any(drawing.closed):
        bounds = drawing.stroke_bounds[np.array(drawing.closed)]
        first, last = bounds[:, 0], bounds[:, 1]
        mids = np.concatenate([first, last])
        left = np.concatenate([last, last - 1])
        right = np.concatenate([first + 1, first])
        ends = _parabolas(z[left], z[mids], z[right], np.ones(len(mids), dtype=bool))
        for arr, value in zip(par, ends, strict=True):
            arr[mids] = value
    return par


def _back(par: _ParabolaArrays, at: IntArray) -> _Side:
    """The backward parabolas of the segments starting at points ``at``."""
    return par.off_out[at], par.ok[at], par.tame[at], par.edge[at]


def _fwd(par: _ParabolaArrays, at: IntArray) -> _Side:
    """The forward parabolas of the segments ending at points ``at``."""
    return par.off_in[at], par.ok[at], par.tame[at], par.edge[at]


def tangent_controls(drawing: Drawing) -> FloatArray:
    """Q for each segment i -> i+1 as an (n-1, 2) array (SPEC section 2).

    The segment is drawn with tangents P_i Q and P_{i+1} Q. Rows at pen-up gaps (from an
    ``end`` to the next ``start``) are NaN. Corners and stroke ends cut the smooth runs:
    only parabolas whose middle point is a smooth joint are used; with one parabola Q is its
    tangent intersection, with none (or only degenerate ones) Q is the segment's midpoint,
    a straight line. A meet far from its segment is faded out (our rule: see
    :func:`_combine`). The closing segments of closed strokes are in :func:`closing_controls`.
    """
    z = as_complex(drawing.points)
    codes = drawing.codes
    n = len(z)
    q = np.empty(max(n - 1, 0), np.complex128)
    work = _Work(min(_BLOCK, n) + 1, points=True)  # a block's points
    empty = (0.0, 0.0, False, False, 0.0)
    # Block by block: the parabolas of the block's points (one more than its segments),
    # then its segments' Q, all in the work buffers (see _Work).
    for lo in range(0, n - 1, _BLOCK):
        hi = min(lo + _BLOCK, n - 1)  # segments lo..hi-1, points lo..hi
        par = work.par.part(0, hi - lo + 1)
        first, stop = max(lo, 1), min(hi, n - 2) + 1  # the points with two neighbours
        if stop > first:
            _parabolas(
                z[first - 1 : stop - 1],
                z[first:stop],
                z[first + 1 : stop + 1],
                np.equal(codes[first:stop], SMOOTH, out=work.usable[: stop - first]),
                out=par.part(first - lo, stop - lo),
                work=work,
            )
        for at in {0, n - 1} & {lo, hi}:  # the drawing's first and last points
            for arr, value in zip(par, empty, strict=True):
                arr[at - lo] = value
        back = (par.off_out[:-1], par.ok[:-1], par.tame[:-1], par.edge[:-1])
        fwd = (par.off_in[1:], par.ok[1:], par.tame[1:], par.edge[1:])
        _combine(z[lo:hi], z[lo + 1 : hi + 1], back, fwd, out=q[lo:hi], work=work)
    if any(drawing.closed):
        # The segments leaving a closed stroke's start and reaching its end use the
        # parabolas that wrap around the loop.
        bounds = drawing.stroke_bounds[np.array(drawing.closed)]
        bounds = bounds[bounds[:, 1] > bounds[:, 0]]
        a = np.concatenate([bounds[:, 0], bounds[:, 1] - 1])
        par_a, par_b = _parabolas_at(drawing, a), _parabolas_at(drawing, a + 1)
        all_a = np.arange(len(a))
        q[a] = _combine(z[a], z[a + 1], _back(par_a, all_a), _fwd(par_b, all_a))
    q[codes[:-1] == END] = complex(np.nan, np.nan)
    return q.view(np.float64).reshape(-1, 2)


def _parabolas_at(drawing: Drawing, at: IntArray) -> _ParabolaArrays:
    """The parabolas centred on the points ``at``, as :func:`_point_parabolas` has them."""
    z = as_complex(drawing.points)
    n = len(z)
    left, right = at - 1, at + 1
    usable = (drawing.codes[at] == SMOOTH) & (at > 0) & (at < n - 1)
    bounds = drawing.stroke_bounds[np.array(drawing.closed, dtype=bool)]
    # A closed stroke's start and end see the other end; an end wins (a one-point stroke).
    for end, other, side in ((0, 1, left), (1, 0, right)):
        k = np.searchsorted(bounds[:, end], at).clip(0, max(len(bounds) - 1, 0))
        hit = (bounds[k, end] == at) if len(bounds) else np.zeros(len(at), dtype=bool)
        side[hit] = bounds[k[hit], other]
        usable |= hit
        if end == 1:
            left[hit] = at[hit] - 1
    par = _parabolas(z[left % n], z[at], z[right % n], usable)
    edge_points = (at == 0) | (at == n - 1)
    edge_points &= ~usable
    for arr, value in zip(par, (0.0, 0.0, False, False, 0.0), strict=True):
        arr[edge_points] = value
    return par


def closing_controls(drawing: Drawing) -> FloatArray:
    """Q of the closing segment (end -> start) of each stroke; NaN rows for open strokes."""
    out = np.full(len(drawing.stroke_bounds), complex(np.nan, np.nan))
    strokes = np.flatnonzero(drawing.closed)
    if len(strokes):
        z = as_complex(drawing.points)
        par = _point_parabolas(drawing)
        first, last = drawing.stroke_bounds[strokes, 0], drawing.stroke_bounds[strokes, 1]
        out[strokes] = _combine(z[last], z[first], _back(par, last), _fwd(par, first))
    return out.view(np.float64).reshape(-1, 2)


def drawn_segments(drawing: Drawing) -> Segments:
    """Every drawn segment with its control Q, in drawing order (SPEC sections 2-3)."""
    z = as_complex(drawing.points)
    codes = drawing.codes
    par = _point_parabolas(drawing)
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
    q = _combine(z_a, z_b, _back(par, a), _fwd(par, b))
    return Segments(
        p1=z_a,
        q=q,
        p2=z_b,
        prev=z[np.clip(before[a], 0, n - 1)],
        next=z[np.clip(after[b], 0, n - 1)],
        back_ok=joint[a],
        fwd_ok=joint[b],
        last_in_stroke=last_in_stroke,
        a=a,
        b=b,
    )


def unit_vectors(v: ComplexArray) -> ComplexArray:
    """Unit vectors (0 for 0); real divisions, which stay exact for subnormal inputs."""
    norm = np.abs(v)
    safe = np.where(norm > 0, norm, 1.0)
    out = (v.real / safe) + 1j * (v.imag / safe)
    return np.where(norm > 0, out, 0.0)
