"""Q of each segment from its two parabolas (SPEC section 2): the paper's mean where both
count fully, and our faded rule elsewhere (a meet far from its segment, a hairpin), mended
one by one when few segments need it and block by block when many do.
"""

from __future__ import annotations

import numpy as np

from .._types import BoolArray, ComplexArray, FloatArray
from .parabolas import _BLOCK, REACH, _Work

__all__: list[str] = []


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
