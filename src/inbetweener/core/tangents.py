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


def _parabolas(
    z_l: ComplexArray,
    z_m: ComplexArray,
    z_r: ComplexArray,
    usable: BoolArray,
    *,
    out: _ParabolaArrays | None = None,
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
    Results go into ``out`` when given.
    """
    if out is None:
        n = len(z_m)
        out = _ParabolaArrays(
            np.empty(n, np.complex128),
            np.empty(n, np.complex128),
            np.empty(n, bool),
            np.empty(n, bool),
            np.empty(n, np.float64),
        )
    off_in, off_out, ok, tame, edge = out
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
        # min(s, 1 − s): 1 − s is exact for s in [1/2, 1], so s ≤ _TAME_HI = 1 − _TAME_LO
        # is 1 − s ≥ _TAME_LO here.
        np.minimum(s, one_minus_s, out=edge)
        np.greater_equal(edge, _TAME_LO, out=tame)
        tame &= ok
        edge *= 1.0 / HAIRPIN_BAND
        # fmax first: a NaN s (L = R) gives 0; no masked writes (slow on rough drawings).
        np.fmax(edge, 0.0, out=edge)
        np.fmin(edge, 1.0, out=edge)
        edge *= ok
    return out


# One parabola's part in a segment: its meet's offset, ok, tame, and the hairpin fade.
_Side = tuple[ComplexArray, BoolArray, BoolArray, FloatArray]


def _fade(off: ComplexArray, reach_len: FloatArray, edge: FloatArray) -> FloatArray:
    """How much a parabola's point (``off`` from its segment's midpoint) counts: 1 within
    ``REACH`` segment lengths (``reach_len``: REACH times the length), falling linearly to 0
    at twice that; times the hairpin fade ``edge``, which is 0 where the parabola is not
    usable.

    Our rule, not the paper's (SPEC section 2: "Q is bounded relative to the segment's
    length"). It is continuous in the points, so a curve does not jump between frames when
    a meet drifts past the bound; and the faded offset w·|off| never exceeds REACH·length.
    """
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        weight = np.abs(off)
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
) -> ComplexArray:
    """Q_i: the mean of the two parabolas' points, the one usable point, or the midpoint.

    ``back`` and ``fwd`` are (offset, ok, tame, edge) of the backward and forward parabola, the
    offsets taken from the segment's midpoint. A zero-length segment (a repeated point)
    makes both its parabolas degenerate (s = 0 or 1), so its control is its midpoint: the
    point itself. A point far from the segment is faded out (:func:`_fade`); in general

        Q = midpoint + (w_b·off_b + w_f·off_f) / max(w_b + w_f, 1),

    which for weights 0 or 1 is exactly the paper's rule (both: the mean; one: its point;
    none: the midpoint), and keeps |Q − midpoint| ≤ 2·REACH·|segment| in every case.
    """
    off_back, _, tame_back, edge_back = back
    off_fwd, _, tame_fwd, edge_fwd = fwd
    with np.errstate(invalid="ignore", over="ignore"):
        # Q = (P_a + P_b + off_back + off_fwd) / 2, in four passes without temporaries.
        q = z_a + z_b
        q += off_back
        q += off_fwd
        q *= 0.5
    # Most segments of a smooth drawing have two tame parabolas; mend the others one by one.
    full = tame_back & tame_fwd
    odd = np.flatnonzero(~full)
    n = len(q)
    if len(odd) <= _FEW * n:
        if len(odd):
            pull, both = _mend(
                z_a[odd],
                z_b[odd],
                (off_back[odd], edge_back[odd]),
                (off_fwd[odd], edge_fwd[odd]),
            )
            q[odd] = np.where(both, q[odd], pull)
        return q
    # Rough drawings (many nearly collinear or doubled-back triples): mend every segment in
    # blocks that stay in the cache, rather than gather and scatter most of them.
    for lo in range(0, n, _BLOCK):
        hi = min(lo + _BLOCK, n)
        pull, both = _mend(
            z_a[lo:hi],
            z_b[lo:hi],
            (off_back[lo:hi], edge_back[lo:hi]),
            (off_fwd[lo:hi], edge_fwd[lo:hi]),
        )
        both |= full[lo:hi]
        np.copyto(q[lo:hi], pull, where=~both)
    return q


# Above this share of segments to mend, _combine mends all of them in blocks.
_FEW = 1 / 8


def _mend(
    z_a: ComplexArray,
    z_b: ComplexArray,
    back: tuple[ComplexArray, FloatArray],
    fwd: tuple[ComplexArray, FloatArray],
) -> tuple[ComplexArray, BoolArray]:
    """Q of segments by the faded rule (:func:`_combine`), and where both parabolas count
    fully (there the paper's mean stands, bit for bit)."""
    (ob, eb), (of, ef) = back, fwd
    half = np.subtract(z_b, z_a)
    half *= 0.5
    reach_len = np.abs(half)
    reach_len *= 2.0 * REACH
    wb = _fade(ob, reach_len, eb)
    wf = _fade(of, reach_len, ef)
    with np.errstate(invalid="ignore", over="ignore"):
        # An unusable parabola's offset may be infinite: where its weight is 0, not counted.
        pull = np.where(wb > 0, wb * ob, 0.0)
        pull += np.where(wf > 0, wf * of, 0.0)
        d = np.add(wb, wf, out=reach_len)
        np.maximum(d, 1.0, out=d)
        pull /= d
        pull += half
        pull += z_a
    both = wb == 1.0
    both &= wf == 1.0
    return pull, both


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
    par = _point_parabolas(drawing)
    n = len(z)
    # Slices, not index arrays: views cost nothing on the hot path.
    back = (par.off_out[:-1], par.ok[:-1], par.tame[:-1], par.edge[:-1])
    fwd = (par.off_in[1:], par.ok[1:], par.tame[1:], par.edge[1:])
    q = _combine(z[: n - 1], z[1:], back, fwd)
    q[drawing.codes[:-1] == END] = complex(np.nan, np.nan)
    return q.view(np.float64).reshape(-1, 2)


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
