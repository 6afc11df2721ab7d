"""The polynomial generators on the same control triangles: ``"quadratic"`` (the parabola
itself), ``"cubic"`` (a Hermite curve, tangent-continuous at smooth points) and
``"catmull_rom"``; their parameter runs evenly over [0, 1].
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .._types import BoolArray, ComplexArray, FloatArray
from .joints import HAIRPIN_SUM
from .sampling import _CHORD_SHARE, _UNIT, Rows, _dist_to_segment
from .tangents import Segments, Triangles, unit_vectors

__all__ = ["rows_catmull_rom", "rows_cubic", "rows_quadratic"]


def _catmull_rom_controls(seg: Segments) -> tuple[ComplexArray, ComplexArray]:
    """Inner Bézier controls (C1, C2) of each segment of a uniform Catmull-Rom spline."""
    p1, p2 = seg.p1, seg.p2
    # Outside a smooth run the missing neighbour is mirrored, which ends the run gently.
    p0 = np.where(seg.back_ok, seg.prev, 2 * p1 - p2)
    p3 = np.where(seg.fwd_ok, seg.next, 2 * p2 - p1)
    return p1 + (p2 - p0) / 6.0, p2 - (p3 - p1) / 6.0


def _hermite_controls(seg: Segments) -> tuple[ComplexArray, ComplexArray]:
    """Inner Bézier controls (C1, C2) of each segment of the cubic Hermite curve on Q."""
    p1, p2, q = seg.p1, seg.p2, seg.q
    # Cubic Hermite on Q: at each smooth joint the unit tangents of the segments arriving and
    # leaving are averaged, so both segments share one tangent there (G1 continuity).
    leave = unit_vectors(q - p1)
    arrive = unit_vectors(p2 - q)
    n = len(p1)
    prev_seg = np.roll(np.arange(n), 1)
    next_seg = np.roll(np.arange(n), -1)
    # A smooth joint at P1 is shared with the segment before (the previous one in drawing
    # order, or for a closed stroke's first segment its closing segment).
    last = np.flatnonzero(seg.last_in_stroke)
    first = np.concatenate([[0], last[:-1] + 1])
    prev_seg[first] = last
    next_seg[last] = first
    # A joint whose two unit tangents (nearly) cancel is a hairpin: each segment keeps its
    # own direction there, the shared one fading in as their sum grows to HAIRPIN_SUM (as in
    # joints.py: no jump when a point is dragged through the rule). The sum is of unit
    # vectors, so the rule does not depend on scale.
    sum1, sum2 = leave + arrive[prev_seg], arrive + leave[next_seg]
    w1 = np.where(seg.back_ok, np.clip(np.abs(sum1) / HAIRPIN_SUM, 0.0, 1.0), 0.0)
    w2 = np.where(seg.fwd_ok, np.clip(np.abs(sum2) / HAIRPIN_SUM, 0.0, 1.0), 0.0)
    d1 = unit_vectors(w1 * unit_vectors(sum1) + (1.0 - w1) * leave)
    d2 = unit_vectors(w2 * unit_vectors(sum2) + (1.0 - w2) * arrive)
    return p1 + d1 * (np.abs(q - p1) * (2.0 / 3.0)), p2 - d2 * (np.abs(p2 - q) * (2.0 / 3.0))


def rows_quadratic(seg: Segments, tri: Triangles, tol: float) -> Rows:
    """The parabola P1 Q P2 of each triangle."""
    p1, q, p2, _ = tri

    def weights(t: FloatArray) -> list[FloatArray]:
        return [2.0 * t * (1.0 - t), t * t]

    return _polynomial_rows(
        tri,
        tol,
        bound=2.0 * np.abs(p1 - 2.0 * q + p2),
        straight=_dist_to_segment(q, p1, p2) <= tol,
        base=p1,
        offsets=[q - p1, p2 - p1],
        weights=weights,
    )


def _polynomial_rows(
    tri: Triangles,
    tol: float,
    *,
    bound: FloatArray,
    straight: BoolArray,
    base: ComplexArray,
    offsets: list[ComplexArray],
    weights: Callable[[FloatArray], list[FloatArray]],
) -> Rows:
    """One row per triangle of a polynomial curve: its parameter runs evenly over [0, 1]."""
    p1, _, p2, last_in_stroke = tri
    return Rows(
        p1=p1,
        p2=p2,
        last=last_in_stroke,
        triangle=np.arange(len(p1)),
        warp_t=_UNIT,
        warp_phi=_UNIT[None, :],
        choice=np.zeros(len(p1), dtype=np.int64),
        t_end=np.ones(len(p1)),
        bound=bound,
        straight=straight,
        base=base,
        offsets=offsets,
        weights=weights,
        chord_tol=_CHORD_SHARE * tol,
    )


def _cubic_rows(tri: Triangles, tol: float, controls: tuple[ComplexArray, ComplexArray]) -> Rows:
    """The cubic Bézier P1 C1 C2 P2 of each triangle, given its inner controls."""
    p1, _, p2, _ = tri
    c1, c2 = controls

    def weights(t: FloatArray) -> list[FloatArray]:
        r = 1.0 - t
        return [3.0 * r * r * t, 3.0 * r * t * t, t * t * t]

    return _polynomial_rows(
        tri,
        tol,
        bound=6.0 * np.maximum(np.abs(p1 - 2 * c1 + c2), np.abs(c1 - 2 * c2 + p2)),
        straight=np.maximum(_dist_to_segment(c1, p1, p2), _dist_to_segment(c2, p1, p2)) <= tol,
        base=p1,
        offsets=[c1 - p1, c2 - p1, p2 - p1],
        weights=weights,
    )


def rows_cubic(seg: Segments, tri: Triangles, tol: float) -> Rows:
    """The cubic Hermite curve on Q (:func:`_hermite_controls`)."""
    return _cubic_rows(tri, tol, _hermite_controls(seg))


def rows_catmull_rom(seg: Segments, tri: Triangles, tol: float) -> Rows:
    """The uniform Catmull-Rom spline (:func:`_catmull_rom_controls`)."""
    return _cubic_rows(tri, tol, _catmull_rom_controls(seg))
