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

__all__ = [
    "REACH",
    "Segments",
    "Triangles",
    "closing_controls",
    "drawn_segments",
    "tangent_controls",
    "unit_vectors",
]


# A middle point whose projection falls within this fraction of a chord end (or outside the
# chord) makes its parabola degenerate: one tangent meet is at infinity (on the end) or the
# parabola visits the points out of order (beyond it).
_EDGE = 1e-9
# How far from its segment's midpoint, in segment lengths, a parabola's tangent meet counts
# fully (it fades out up to twice as far). A circular arc of angle θ drawn as one segment of
# length L has its tangents meet (L/2)·tan(θ/2) from the midpoint: 1.5 lengths is an arc of
# 2·atan(3) ≈ 143°, more than a smooth run turns between two read points (the coarsest
# segment of the bundled examples reaches 1.03). The paper's parabolas go past it when a
# middle point projects near an end of its chord, where the parabola becomes a narrow spike
# and its meet runs off to infinity (thousands of lengths for nearly collinear points).
REACH = 1.5
# A parabola counts fully while its middle point projects at least this share of the chord
# away from both ends, and fades linearly to nothing at an end (the hairpin rule, above).
# Below _TAME_LO, so the fast path of two tame parabolas is untouched.
HAIRPIN_BAND = 0.1
# Middle points projecting inside this part of the chord give both meets within REACH
# (|off| ≤ (ρ/2)·|segment| for L -> M and ≤ |segment|/(2ρ) for M -> R, ρ = s/(1 − s)): the
# fast path needs no distances there.
_TAME_LO = 1.0 / (1.0 + 2.0 * REACH)
_TAME_HI = 2.0 * REACH / (1.0 + 2.0 * REACH)
assert _TAME_HI == 1.0 - _TAME_LO  # the band is symmetric (used in _parabolas)
# Points per block: a block's temporaries (a few hundred kB) stay in the cache.
_BLOCK = 8192


def as_complex(points: FloatArray) -> ComplexArray:
    """An (n, 2) float64 array seen as n complex numbers x + iy (a copy only if needed)."""
    return np.ascontiguousarray(points, dtype=np.float64).view(np.complex128)[:, 0]


class _ParabolaArrays(NamedTuple):
    """Per middle point: the offsets of its parabola's two meets, and the flags."""

    off_in: ComplexArray
    off_out: ComplexArray
    ok: BoolArray
    tame: BoolArray
    edge: FloatArray  # the hairpin fade: 1 inside the chord, 0 at and beyond its ends

    def part(self, lo: int, hi: int) -> _ParabolaArrays:
        """Views of the entries lo..hi-1."""
        return _ParabolaArrays(
            self.off_in[lo:hi],
            self.off_out[lo:hi],
            self.ok[lo:hi],
            self.tame[lo:hi],
            self.edge[lo:hi],
        )


class _Work:
    """Scratch buffers for one block of ``size`` points, reused by every block of a call.

    At 100,000 points, fresh temporaries for each step cost page faults that took longer
    than the arithmetic (the system time of a call was most of its time).
    """

    def __init__(self, size: int, *, points: bool = False) -> None:
        c, f, b = np.complex128, np.float64, np.bool_
        self.chord, self.w, self.k = (np.empty(size, c) for _ in range(3))
        self.oms, self.ratio, self.wf = (np.empty(size, f) for _ in range(3))
        # The mend runs after the parabolas: it reuses their temporaries' memory, so that
        # a block's buffers stay in the cache.
        self.half, self.pull, self.term = self.chord, self.w, self.k
        self.reach, self.wb = self.oms, self.ratio
        self.flag, self.both, self.full = (np.empty(size, b) for _ in range(3))
        # With ``points``: the parabolas of a block's points (one more than its segments).
        m = size + 1 if points else 0
        self.usable = np.empty(m, b)
        self.par = _ParabolaArrays(
            np.empty(m, c), np.empty(m, c), np.empty(m, b), np.empty(m, b), np.empty(m, f)
        )


def _parabolas(
    z_l: ComplexArray,
    z_m: ComplexArray,
    z_r: ComplexArray,
    usable: BoolArray,
    *,
    out: _ParabolaArrays | None = None,
    work: _Work | None = None,
) -> _ParabolaArrays:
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
    not be used or is degenerate:

    - L = R: there is no chord;
    - M projects onto a chord end (s = 0 or 1, within ``_EDGE``): one of the two meets is
      at infinity (the parabola is a vertical line there);
    - M projects beyond a chord end (s < 0 or s > 1, a hairpin): both meets are finite,
      but the parabola visits the points out of order along its axis (L, R, M for s > 1:
      it passes R before reaching M), so the arc it gives L -> M runs through R and swings
      across the chord LR. Our rule, not the paper's: such a parabola is not used.

    Close to a chord end (s → 0 or 1) one meet runs off towards infinity: the parabola is a
    narrow spike. :func:`_combine` bounds that (``REACH``). ``tame`` marks the usable
    parabolas whose two meets are certainly within ``REACH`` (``_TAME_LO ≤ s ≤ _TAME_HI``).
    Results go into ``out`` when given, the temporaries into ``work``'s buffers.
    """
    n = len(z_m)
    if out is None:
        out = _ParabolaArrays(
            np.empty(n, np.complex128),
            np.empty(n, np.complex128),
            np.empty(n, bool),
            np.empty(n, bool),
            np.empty(n, np.float64),
        )
    off_in, off_out, ok, tame, edge = out
    w_ = _Work(n) if work is None else work
    chord, w, k = w_.chord[:n], w_.w[:n], w_.k[:n]
    one_minus_s, ratio, flag = w_.oms[:n], w_.ratio[:n], w_.flag[:n]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # Written with out= into buffers reused block after block: at 100,000 points,
        # fresh temporaries (page faults) cost as much as the arithmetic.
        np.subtract(z_r, z_l, out=chord)
        np.subtract(z_m, z_l, out=w)
        np.divide(w, chord, out=w)
        s, h = w.real, w.imag
        np.subtract(1.0, s, out=one_minus_s)
        np.multiply(h, 0.5j, out=k)  # k = i·h·(R − L)/2
        np.multiply(k, chord, out=k)
        np.multiply(k, np.divide(s, one_minus_s, out=ratio), out=off_in)
        np.multiply(k, np.divide(one_minus_s, s, out=ratio), out=off_out)
        # min(s, 1 − s): 1 − s is exact for s in [1/2, 1], so s ≤ _TAME_HI = 1 − _TAME_LO
        # is 1 − s ≥ _TAME_LO here. NaN (L = R) fails every comparison.
        np.minimum(s, one_minus_s, out=edge)
        np.greater(edge, _EDGE, out=ok)
        ok &= usable
        # Finite inputs and s inside the chord give finite offsets; only overflow (points
        # near the float range's end) is left to catch. Both ratios are finite here
        # (s and 1 − s within (_EDGE, 1)).
        ok &= np.isfinite(k, out=flag)
        np.greater_equal(edge, _TAME_LO, out=tame)
        tame &= ok
        # The hairpin fade: fmax first (a NaN s gives 0), then min(10·m, 1) where usable and
        # min(10·m, 0) = 0 elsewhere; no masked writes (slow on rough drawings).
        np.fmax(edge, 0.0, out=edge)
        edge *= 1.0 / HAIRPIN_BAND
        np.minimum(edge, ok, out=edge)
    return out


# One parabola's part in a segment: its meet's offset, ok, tame, and the hairpin fade.
_Side = tuple[ComplexArray, BoolArray, BoolArray, FloatArray]


def _fade(
    off: ComplexArray, reach_len: FloatArray, edge: FloatArray, *, out: FloatArray
) -> FloatArray:
    """How much a parabola's point (``off`` from its segment's midpoint) counts: 1 within
    ``REACH`` segment lengths (``reach_len``: REACH times the length), falling linearly to 0
    at twice that; times the hairpin fade ``edge``, which is 0 where the parabola is not
    usable. Written into ``out``.

    Our rule, not the paper's (SPEC section 2: "Q is bounded relative to the segment's
    length"). It is continuous in the points, so a curve does not jump between frames when
    a meet drifts past the bound; and the faded offset w·|off| never exceeds REACH·length.
    Called within :func:`_combine`'s ``errstate``.
    """
    weight = np.abs(off, out=out)
    weight /= reach_len
    np.subtract(2.0, weight, out=weight)
    # fmax first: a NaN (an unusable parabola, a zero-length segment) gives 0.
    np.fmax(weight, 0.0, out=weight)
    np.fmin(weight, 1.0, out=weight)
    weight *= edge
    return weight


def _combine(
    z_a: ComplexArray,
    z_b: ComplexArray,
    back: _Side,
    fwd: _Side,
    *,
    out: ComplexArray | None = None,
    work: _Work | None = None,
) -> ComplexArray:
    """Q_i: the mean of the two parabolas' points, the one usable point, or the midpoint.

    ``back`` and ``fwd`` are (offset, ok, tame, edge) of the backward and forward parabola, the
    offsets taken from the segment's midpoint. A zero-length segment (a repeated point)
    makes both its parabolas degenerate (s = 0 or 1), so its control is its midpoint: the
    point itself. A point far from the segment is faded out (:func:`_fade`); in general

        Q = midpoint + (w_b·off_b + w_f·off_f) / max(w_b + w_f, 1),

    which for weights 0 or 1 is exactly the paper's rule (both: the mean; one: its point;
    none: the midpoint), and keeps |Q − midpoint| ≤ 2·REACH·|segment| in every case.
    Written into ``out`` when given; with ``work``, the segments are one block (at most
    ``work``'s size) and its buffers hold the temporaries.
    """
    off_back, _, tame_back, edge_back = back
    off_fwd, _, tame_fwd, edge_fwd = fwd
    n = len(z_a)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # Q = (P_a + P_b + off_back + off_fwd) / 2, in four passes without temporaries.
        q = np.add(z_a, z_b, out=out)
        q += off_back
        q += off_fwd
        q *= 0.5
        # Most segments of a smooth drawing have two tame parabolas; mend the others one
        # by one.
        full = np.logical_and(tame_back, tame_fwd, out=None if work is None else work.full[:n])
        odd_count = n - np.count_nonzero(full)
        if odd_count <= _FEW * n:
            if odd_count:
                odd = np.flatnonzero(~full)
                pull, differs = _mend(
                    z_a[odd],
                    z_b[odd],
                    (off_back[odd], edge_back[odd]),
                    (off_fwd[odd], edge_fwd[odd]),
                    _Work(len(odd)),
                )
                q[odd] = np.where(differs, pull, q[odd])
            return q
        # Rough drawings (many nearly collinear or doubled-back triples): mend every
        # segment in blocks that stay in the cache, rather than gather and scatter most.
        w = _Work(min(n, _BLOCK)) if work is None else work
        for lo in range(0, n, _BLOCK):
            hi = min(lo + _BLOCK, n)
            pull, differs = _mend(
                z_a[lo:hi],
                z_b[lo:hi],
                (off_back[lo:hi], edge_back[lo:hi]),
                (off_fwd[lo:hi], edge_fwd[lo:hi]),
                w,
            )
            # differs and not full (True > False only).
            np.copyto(q[lo:hi], pull, where=np.greater(differs, full[lo:hi], out=differs))
    return q


# Above this share of segments to mend, _combine mends all of them in blocks.
_FEW = 1 / 8


def _mend(
    z_a: ComplexArray,
    z_b: ComplexArray,
    back: tuple[ComplexArray, FloatArray],
    fwd: tuple[ComplexArray, FloatArray],
    work: _Work,
) -> tuple[ComplexArray, BoolArray]:
    """Q of segments by the faded rule (:func:`_combine`), and where it may differ from the
    paper's mean (not both parabolas counting fully; elsewhere the mean stands, bit for
    bit): views of ``work``'s buffers. Called within :func:`_combine`'s ``errstate``."""
    (ob, eb), (of, ef) = back, fwd
    n = len(z_a)
    half, pull, term = work.half[:n], work.pull[:n], work.term[:n]
    reach_len, flag, differs = work.reach[:n], work.flag[:n], work.both[:n]
    np.subtract(z_b, z_a, out=half)
    half *= 0.5
    np.abs(half, out=reach_len)
    reach_len *= 2.0 * REACH
    wb = _fade(ob, reach_len, eb, out=work.wb[:n])
    wf = _fade(of, reach_len, ef, out=work.wf[:n])
    np.multiply(wb, ob, out=pull)
    pull += np.multiply(wf, of, out=term)
    # An unusable parabola's offset may be infinite: where its weight is 0, not counted.
    # A counted one is finite (w > 0 needs |off| < 2·REACH·length), so only 0·inf makes
    # a NaN here: rare, and mended without masked writes on the whole block.
    if np.isnan(pull, out=flag).any():
        bad = np.flatnonzero(flag)
        pull[bad] = np.where(wb[bad] > 0, wb[bad] * ob[bad], 0.0) + np.where(
            wf[bad] > 0, wf[bad] * of[bad], 0.0
        )
    d = np.add(wb, wf, out=reach_len)
    np.maximum(d, 1.0, out=d)
    # pull / d as numpy divides a complex by a real (each part times 1/d), in reals.
    np.divide(1.0, d, out=d)
    pull.real *= d
    pull.imag *= d
    pull += half
    pull += z_a
    np.not_equal(wb, 1.0, out=differs)
    differs |= np.not_equal(wf, 1.0, out=flag)
    return pull, differs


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
