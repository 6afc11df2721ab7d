"""Sampling by flatness (SPEC section 3), common to every curve generator: a generator lays
out its :class:`Rows` (its pieces, their parameter ranges, curvature bounds and weights);
each row's parameter range is cut into intervals at the warp's breaks, and each interval
gets just enough uniform steps h that h²/8 · max|B''| stays below the tolerance.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from .._types import BoolArray, ComplexArray, FloatArray, IntArray
from ..errors import OptionError
from .drawing import Drawing

__all__ = ["MAX_SAMPLES", "Rows"]


# The most samples one call may give (16 bytes each): a tolerance asking for more is refused.
MAX_SAMPLES = 20_000_000


# Share of the tolerance for the chords; the rest is for stopping the analog response early.
_CHORD_SHARE = 0.75


# Samples evaluated per block (a few hundred kB of temporaries, cache-resident).
_BLOCK = 8192


# The chord bounds are local estimates (curvature at the step, not over it): keep a margin.
_SAFETY = 1.0


_UNIT = np.array([0.0, 1.0])


def _dist_to_segment(p: ComplexArray, a: ComplexArray, b: ComplexArray) -> FloatArray:
    """Distance of each p from the segment a-b."""
    ab = b - a
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.clip(((p - a) / ab).real, 0.0, 1.0)
    u = np.where(ab != 0, u, 0.0)
    return np.abs(p - a - u * ab)


class _Drawn(NamedTuple):
    """Samples row by row: each row's start and count, the triangle of each row, and
    which rows end a stroke."""

    samples: ComplexArray
    starts: IntArray
    counts: IntArray
    triangle: IntArray
    last: BoolArray


def _finish(drawn: _Drawn) -> tuple[FloatArray, IntArray]:
    first = np.flatnonzero(np.concatenate([[True], drawn.last[:-1]]))
    return _as_xy(drawn.samples), drawn.starts[first]


class Rows(NamedTuple):
    """What a generator gives the sampler (see :data:`inbetweener.records.CURVES`): one row
    per drawn piece (its P1 and P2, whether it ends a stroke, its triangle), where its
    parameter runs (``warp_t``, the flatness warps ``warp_phi`` and each row's ``choice`` of
    them, ``t_end``), its curvature ``bound`` and whether it is ``straight``, and the curve
    as ``base + Σ weights(t)_k · offsets_k``, sampled within ``chord_tol``."""

    p1: ComplexArray
    p2: ComplexArray
    last: BoolArray
    triangle: IntArray
    warp_t: FloatArray
    warp_phi: FloatArray
    choice: IntArray
    t_end: FloatArray
    bound: FloatArray
    straight: BoolArray
    base: ComplexArray
    offsets: list[ComplexArray]
    weights: Callable[[FloatArray], list[FloatArray]]
    chord_tol: float


def _draw(rows: Rows) -> _Drawn:
    """Sample every row (see :func:`smooth_segments`)."""
    p1, p2, last_in_stroke, row_triangle = rows.p1, rows.p2, rows.last, rows.triangle
    base, offsets, weights = rows.base, rows.offsets, rows.weights
    rate = np.sqrt(_SAFETY * rows.bound / (8.0 * rows.chord_tol))
    rate[rows.straight] = 0.0
    t, seg_of, seg_counts = _equidistribute(
        rows.warp_t, rows.warp_phi, rows.choice, rows.t_end, rate, last_in_stroke
    )
    samples = np.empty(len(t), dtype=np.complex128)
    # Evaluated in blocks that stay in the cache: whole-length temporaries would each cost
    # fresh memory (page faults) as much as the arithmetic itself.
    for lo in range(0, len(t), _BLOCK):
        block = slice(lo, lo + _BLOCK)
        idx = seg_of[block]
        out = samples[block]
        np.take(base, idx, out=out, mode="clip")
        for w, off in zip(weights(t[block]), offsets, strict=True):
            term = off.take(idx)
            term *= w
            out += term
    seg_start = np.cumsum(seg_counts) - seg_counts
    # Land exactly on every point: each segment's first sample is P1, a stroke's last is P2.
    samples[seg_start] = p1
    ends = np.flatnonzero(last_in_stroke)
    samples[seg_start[ends] + seg_counts[ends] - 1] = p2[ends]
    return _Drawn(samples, seg_start, seg_counts, row_triangle, last_in_stroke)


def _polylines(drawing: Drawing) -> tuple[FloatArray, IntArray]:
    """The points themselves, stroke by stroke (closed strokes back to their start)."""
    closed = np.array(drawing.closed)
    if not closed.any():
        return drawing.points, drawing.stroke_bounds[:, 0].copy()
    firsts = drawing.stroke_bounds[closed, 0]
    at = drawing.stroke_bounds[closed, 1] + 1
    pts = np.insert(drawing.points, at, drawing.points[firsts], axis=0)
    shift = np.concatenate([[0], np.cumsum(closed)[:-1]])
    return pts, drawing.stroke_bounds[:, 0] + shift


def _as_xy(values: ComplexArray) -> FloatArray:
    return np.ascontiguousarray(values).view(np.float64).reshape(-1, 2)


def _equidistribute(
    warp_t: FloatArray,
    warp_phi: FloatArray,
    choice: IntArray,
    t_end: FloatArray,
    rate: FloatArray,
    last_in_stroke: NDArray[np.bool_],
) -> tuple[FloatArray, IntArray, IntArray]:
    """Parameters at which to sample every segment so that no chord strays from its curve.

    A step h is safe where h²/8 · |curvature bound| ≤ tol, i.e. at a density of
    sqrt(bound/(8·tol)) samples per unit parameter. For every method that density factors
    into a per-segment ``rate`` times a shape φ'(t) common to all segments (one of a few,
    picked per segment by ``choice``), whose integral φ is tabulated piecewise linearly by
    ``warp_t`` and the rows of ``warp_phi``. A segment needs N = ceil(rate·φ(t_end)) steps,
    spread evenly in φ, so every step is at most the safe one: dense where the curve bends,
    sparse where it is straight. Returns the parameters, segment by segment (each from its P1
    at t = 0, plus one for P2 at a stroke's end), the segment of each sample, and the number
    of samples of each segment.
    """
    # Lay the warps end to end in one increasing table, each shifted past the one before.
    shift = np.concatenate([[0.0], np.cumsum(warp_phi[:-1, -1] + 1.0)])
    table_phi = (warp_phi + shift[:, None]).ravel()
    table_t = np.tile(warp_t, len(warp_phi))
    phi_end = (
        np.interp(t_end, warp_t, warp_phi[0])
        if len(warp_phi) == 1
        else np.choose(choice, [np.interp(t_end, warp_t, w) for w in warp_phi])
    )
    with np.errstate(over="ignore", invalid="ignore"):
        n_steps = np.maximum(np.ceil(rate * phi_end), 1.0)
    total = float(np.sum(n_steps))
    if not np.isfinite(total) or total > MAX_SAMPLES:
        much = "more than 10^300" if not np.isfinite(total) else f"{total:,.0f}"
        raise OptionError(
            f"tolerance: the curves would take {much} samples (at most {MAX_SAMPLES:,}); "
            "choose a coarser tolerance"
        )
    seg_counts = n_steps.astype(np.int64) + last_in_stroke
    seg_start = np.cumsum(seg_counts) - seg_counts
    seg_of = np.repeat(np.arange(len(seg_counts)), seg_counts)
    # Sample k overall is sample j = k − start of its segment: φ = j·step + shift, written
    # as k·step + (shift − start·step) so that it takes two gathers, not three.
    step = phi_end / n_steps
    offset = -seg_start * step
    if len(warp_phi) > 1:
        offset += shift[choice]
    phi = np.arange(int(seg_counts.sum()), dtype=np.float64)
    phi *= step.take(seg_of)
    phi += offset.take(seg_of)
    return np.interp(phi, table_phi, table_t), seg_of, seg_counts
