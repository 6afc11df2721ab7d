"""Line weight: a stroke's width along its curve, and the outline a backend fills for it.

A stroke's *width profile* (beyond the paper) is its style's width times a factor at every
sample of its smoothed curve: the factors its points carry (:attr:`Drawing.widths
<inbetweener.core.drawing.Drawing.widths>`, e.g. a pen's pressure), linear in arc length
between points, times the style's tapered ends (:attr:`Style.taper_start
<inbetweener.style.Style.taper_start>`, ``taper_end``: over that fraction of the length the
width grows from nothing, or falls to it, along the quadratic ``x·(2 − x)``, a brush's
rounded tip). A stroke with neither is not profiled: backends draw it as a plain stroke.

The outline of a varying width is drawn as what a round pen of that varying size covers:
a disc at every sample and, between two samples, the hull of their two discs (the quad
between their outer common tangents). All pieces turn the same way, so filled together by
the nonzero rule they make one shape with round ends and round joins, and no corner or tight
turn can fold it inside out (as offset curves do).
"""

from __future__ import annotations

import numpy as np

from .._types import FloatArray
from ..core.drawing import Drawing
from ..style import Style

__all__ = ["profiled", "stroke_weights", "taper", "weight_outline"]


def profiled(drawing: Drawing, style: Style) -> bool:
    """Whether a stroke of ``drawing`` in ``style`` has a width profile (not a plain stroke)."""
    return style.width > 0 and (drawing.widths is not None or style.tapered)


def taper(u: FloatArray, *, start: float, end: float) -> FloatArray:
    """The taper factor at arc-length fractions ``u`` (0 … 1) of a stroke: 1 but within
    ``start`` of its start and ``end`` of its end, where it goes to 0 as x·(2 − x)."""
    out = np.ones_like(u)
    for frac, x in ((start, u), (end, 1.0 - u)):
        if frac > 0:
            t = np.clip(x / frac, 0.0, 1.0)
            out *= t * (2.0 - t)
    return out


def _landings(line: FloatArray, anchors: FloatArray) -> FloatArray:
    """The index in ``line`` where the smoothed curve passes through each of ``anchors``
    (its stroke's points, in order), found in order: the nearest sample after the last."""
    out = np.empty(len(anchors), dtype=np.float64)
    lo = 0
    for k, p in enumerate(anchors):
        # The curve lands on its points exactly; look a little ahead first, then further.
        for hi in (lo + 64, len(line)):
            d = np.einsum("ij,ij->i", line[lo:hi] - p, line[lo:hi] - p)
            i = int(np.argmin(d))
            if d[i] <= 1e-18 + 1e-12 * float(p @ p) or hi >= len(line):
                break
        lo = lo + i
        out[k] = lo
    return out


def stroke_weights(line: FloatArray, drawing: Drawing, stroke: int, style: Style) -> FloatArray:
    """The line width at every sample of ``line`` (stroke ``stroke`` of ``drawing``,
    smoothed): the style's width times the points' factors (linear in arc length between
    points) times the tapered ends. The curve must pass through the stroke's points, as
    every curve generator does (:func:`inbetweener.core.smooth.smooth`)."""
    rng = drawing.strokes[stroke]
    seg = np.hypot(*np.diff(line, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    length = float(s[-1])
    if drawing.widths is not None:
        anchors = drawing.points[rng.start : rng.stop]
        factors = drawing.widths[rng.start : rng.stop]
        if drawing.closed[stroke]:
            anchors = np.concatenate([anchors, anchors[:1]])
            factors = np.concatenate([factors, factors[:1]])
        at = _landings(line, anchors)
        where = s[at.astype(np.int64)]
        f = np.interp(s, where, factors)
    else:
        f = np.ones(len(line), dtype=np.float64)
    if style.tapered and length > 0:
        f = f * taper(s / length, start=style.taper_start, end=style.taper_end)
    out: FloatArray = style.width * f
    return out


def weight_outline(line: FloatArray, widths: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The pieces of a varying-width round stroke along ``line`` (N, 2) with full widths
    ``widths`` (N): the discs (N, 3: x, y, radius) and the hulls between consecutive discs
    (M, 4, 2), each hull's corners in the same turning sense as every other's: their
    shoelace sum is negative (anticlockwise on a screen whose y axis points down), and the
    discs must be drawn turning that way too. A hull is left out where one disc holds the
    other."""
    r = np.maximum(np.asarray(widths, dtype=np.float64), 0.0) / 2.0
    discs = np.column_stack([line, r])
    p0, p1 = line[:-1], line[1:]
    r0, r1 = r[:-1], r[1:]
    d = p1 - p0
    dist = np.hypot(d[:, 0], d[:, 1])
    keep = dist > np.abs(r1 - r0) + 1e-12
    p0, p1, r0, r1, d, dist = p0[keep], p1[keep], r0[keep], r1[keep], d[keep], dist[keep]
    u = d / dist[:, None]
    n = np.column_stack([-u[:, 1], u[:, 0]])
    c = ((r0 - r1) / dist)[:, None]  # the tangents' normal m: m·u = (r0 − r1)/d
    sq = np.sqrt(np.maximum(1.0 - c * c, 0.0))
    left = c * u + sq * n
    right = c * u - sq * n
    hulls = np.stack(
        [p0 + r0[:, None] * left, p1 + r1[:, None] * left, p1 + r1[:, None] * right,
         p0 + r0[:, None] * right],
        axis=1,
    )  # fmt: skip
    return discs, hulls
