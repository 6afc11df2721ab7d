"""Smooth polylines through a drawing's points (SPEC section 3), sampled adaptively.

Every method draws each segment P1 -> P2 on the tangent control Q of SPEC section 2. Each
has one record in :data:`inbetweener.records.CURVES` (its name, its ``rows_*`` function in
:mod:`.smooth_analog`, :mod:`.smooth_landed` or :mod:`.smooth_cubic`, whether it shares
tangents and what it fades, its SPEC reference), which the dispatch below reads;
the command line's choices, the scene files' curve names and the studio's list come from
the same records:

- ``"analog"``: the paper's circuit response (:func:`inbetweener.core.curves.analog_curve`);
- ``"analog_smooth"`` (ours): the same response on control triangles that share one tangent
  direction at every smooth joint
  (:func:`inbetweener.core.joints.shared_tangent_triangles`), so the curve does not turn
  at a smooth point; a segment that one triangle cannot draw so (an S-shape, a near U-turn)
  is drawn as two;
- ``"analog_landed"`` (ours, the default): the triangles of ``"analog_smooth"``, each drawn
  by the paper's response until its remaining weight a + b falls to
  :data:`~inbetweener.core.curves.LANDING_WEIGHT`, then by a quintic that takes over with
  the response's curvature and lands on P2 along QP2 with the curvature the next segment
  leaves with (:func:`inbetweener.core.curves.landed_weights`, :func:`landed_bends`): the
  response alone settles into P2 like 6/t², a hook of unbounded curvature at every point;
- ``"quadratic"``: the parabola itself, a quadratic Bézier P1 Q P2;
- ``"cubic"``: a cubic Hermite curve on the same Q whose tangent at each smooth point is the
  mean of the two segments' tangents there, so the curve is tangent-continuous (G1);
- ``"catmull_rom"``: a uniform Catmull-Rom spline through the points of each smooth run.

Sampling (:mod:`.sampling`) is by flatness in output units: each segment's parameter
range is cut into a few intervals, and each interval gets just enough uniform steps h that
h²/8 · max|B''| (which bounds the distance between the curve and its chords) stays below
the tolerance. Straight segments get no inner samples; segments land exactly on every
point. The bands between one control triangle and two are blended in :mod:`.bands`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import cache
from typing import Literal, cast

import numpy as np

from .._types import FloatArray, IntArray
from ..errors import OptionError
from ..records import CURVE_NAMES, DEFAULT_CURVE, curve_generator, resolve
from .bands import _blend_bands
from .drawing import Drawing
from .joints import shared_triangles
from .sampling import Rows, _draw, _finish, _polylines
from .smooth_analog import analog_parameters
from .smooth_landed import landed_bends
from .tangents import Segments, Triangles, drawn_segments

__all__ = [
    "DEFAULT_METHOD",
    "JOIN_POINTS",
    "METHODS",
    "Method",
    "Rows",
    "analog_parameters",
    "join_drawings",
    "landed_bends",
    "smooth",
    "smooth_each",
    "smooth_segments",
]

Method = Literal[
    "analog", "analog_smooth", "analog_landed", "quadratic", "cubic", "catmull_rom", "polyline"
]
# The names of records.CURVES, written out for mypy (a test ties the two); "polyline"
# (straight lines between the points, for drawings that are already dense samples of a
# curve, like analog figures and turned heads) is accepted but not offered.
METHODS = cast(tuple[Method, ...], CURVE_NAMES)
DEFAULT_METHOD = cast(Method, DEFAULT_CURVE)

# Coordinates beyond this are brought down by a power of two before smoothing.
_HUGE = 1e70  # (a fourth power of it stays finite)
# Drawings of at most this many points are smoothed together by :func:`smooth_each`.
JOIN_POINTS = 1000


def smooth_segments(
    drawing: Drawing, *, method: Method = DEFAULT_METHOD, tolerance: float = 0.05
) -> tuple[FloatArray, IntArray]:
    """All strokes' samples as one (N, 2) array and the start offset of each stroke.

    This is :func:`smooth` without the split into per-stroke arrays; renderers use it to
    draw a whole frame from one buffer.
    """
    generator = curve_generator(method)
    if generator.rows is None:
        return _polylines(drawing)
    tol = float(tolerance)
    if not (np.isfinite(tol) and tol > 0):
        raise OptionError(f"tolerance: must be a positive number, got {tolerance!r}")
    span = float(np.abs(drawing.points).max())
    if span > _HUGE:
        # Coordinates near the float range's end: squares of their differences overflow. The
        # same curves are drawn at a scale where they do not, then scaled back (exactly for
        # powers of two).
        k = 2.0 ** -int(np.ceil(np.log2(span / _HUGE)))
        small, starts = smooth_segments(
            drawing.with_points(drawing.points * k), method=method, tolerance=tol * k
        )
        return small / k, starts
    seg = drawn_segments(drawing)
    rows = _rows_function(generator.name)
    if not generator.shares_tangents:
        tri = Triangles(seg.p1, seg.q, seg.p2, seg.last_in_stroke)
        return _finish(_draw(rows(seg, tri, tol)))
    # A generator may ask more of the meet than joints.py's own least distance.
    front = {"front": float(resolve(generator.front))} if generator.front else {}
    split = shared_triangles(drawing, segments=seg, band="split", **front)
    drawn = _draw(rows(seg, split.triangles, tol))
    band = np.flatnonzero((split.weight > 0.0) & (split.weight < 1.0))
    if len(band) == 0:
        return _finish(drawn)
    # Segments between one triangle and two are drawn both ways and blended (joints.py).
    direct = shared_triangles(drawing, segments=seg, band="direct", **front)
    alt = _draw(rows(seg, direct.triangles, tol))
    return _blend_bands(drawn, split.segment, alt, direct.segment, split.weight, band, seg)


@cache
def _rows_function(name: str) -> Callable[[Segments, Triangles, float], Rows]:
    """The function of the generator ``name``'s record that lays out its rows."""
    ref = curve_generator(name).rows
    assert ref is not None
    function: Callable[[Segments, Triangles, float], Rows] = resolve(ref)
    return function


def smooth(
    drawing: Drawing, *, method: Method = DEFAULT_METHOD, tolerance: float = 0.05
) -> list[FloatArray]:
    """One polyline per stroke, through every point, within ``tolerance`` of the exact curve.

    SPEC section 3. Each polyline is an (N, 2) array that starts on the stroke's first point,
    passes exactly through every point and ends on its last point (closed strokes end on
    their first point again). ``tolerance`` is in the drawing's own units.
    """
    samples, offsets = smooth_segments(drawing, method=method, tolerance=tolerance)
    return np.split(samples, offsets[1:])


def smooth_each(
    drawings: Sequence[Drawing], *, methods: Sequence[Method], tolerance: float = 0.05
) -> list[list[FloatArray]]:
    """:func:`smooth` of every drawing with its method, the small ones (up to
    :data:`JOIN_POINTS` points) of one method in one go: each generator draws each stroke
    from that stroke's points alone (SPEC section 3), so the strokes of many drawings are
    smoothed as the strokes of one. A small drawing's smoothing is mostly numpy's cost per
    call (16 frames of the output benchmarks' 140 points: about 2.6 ms at once against
    0.7-1.2 ms each alone). Equal to the drawings smoothed one by one but for rounding: a
    sample's parameter is reckoned from its place among all the samples (:mod:`.sampling`),
    about 1e-11 of a pixel on those frames. A big drawing, or straight lines
    (``"polyline"``), is smoothed alone: it gains nothing, and joining would copy it."""
    out: list[list[FloatArray] | None] = [None] * len(drawings)
    for method in dict.fromkeys(methods):
        if curve_generator(method).rows is None:
            continue
        joining = [
            i
            for i, (d, m) in enumerate(zip(drawings, methods, strict=True))
            if m == method and len(d) <= JOIN_POINTS
        ]
        if len(joining) < 2:
            continue
        lines = smooth(
            join_drawings([drawings[i] for i in joining]), method=method, tolerance=tolerance
        )
        k = 0
        for i in joining:
            n = len(drawings[i].closed)  # one flag a stroke
            out[i] = lines[k : k + n]
            k += n
    return [
        smooth(d, method=m, tolerance=tolerance) if lines is None else lines
        for d, m, lines in zip(drawings, methods, out, strict=True)
    ]


def join_drawings(drawings: Sequence[Drawing]) -> Drawing:
    """One drawing of the strokes of ``drawings``, in order (their widths dropped: the
    curves do not depend on them)."""
    return Drawing(
        np.concatenate([d.points for d in drawings]),
        np.concatenate([d.codes for d in drawings]),
        tuple(c for d in drawings for c in d.closed),
    )
