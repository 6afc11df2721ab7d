"""Freehand strokes: the pen's samples become typed points, by the SVG import's fitting.

A stroke drawn with the pen (or the mouse) is a polyline of samples, with the hand's jitter
in it. It becomes an outline of cubic Béziers first: the samples are respaced along their
length, lightly averaged (three at a time), and joined by Catmull-Rom spans, whose
tangents are continuous everywhere except where the pen turned sharply (more than
:data:`CORNER_TURN` degrees over some :data:`CORNER_REACH` pixels): there the outline
keeps a corner. :func:`inbetweener.formats.svg_fit.fit_outlines` then finds the fewest
typed points that the curve generator redraws within the tolerance, and says the error it
reached. A stroke ending where it began (within :data:`CLOSE_REACH`) is closed.
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np

from .._types import ComplexArray, FloatArray
from ..core.smooth import METHODS, Method
from ..formats.svg_fit import fit_outlines

__all__ = ["CLOSE_REACH", "CORNER_REACH", "CORNER_TURN", "MAX_SAMPLES", "fit_pen", "pen_outline"]

CORNER_TURN = 55.0  # degrees: a sharper turn of the pen is a corner
CORNER_REACH = 10.0  # pixels each side of a sample over which its turn is measured
CLOSE_REACH = 8.0  # pixels: a stroke that ends this near its start, and is long, is closed
MAX_SAMPLES = 20_000


def _respaced(z: ComplexArray, spacing: float) -> ComplexArray:
    step = np.abs(np.diff(z))
    keep = np.concatenate([[True], step > 1e-9])
    z = z[keep]
    arc = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(z)))])
    n = max(2, int(np.ceil(arc[-1] / spacing)) + 1)
    at = np.linspace(0.0, arc[-1], n)
    return np.interp(at, arc, z.real) + 1j * np.interp(at, arc, z.imag)


def _corners(z: ComplexArray, reach: int, turn: float) -> list[int]:
    """Samples where the pen turned by more than ``turn`` degrees (the sharpest of each
    run), measured between the chords to the samples ``reach`` before and after."""
    n = len(z)
    if n < 2 * reach + 1:
        return []
    i = np.arange(reach, n - reach)
    a, b = z[i] - z[i - reach], z[i + reach] - z[i]
    angle = np.degrees(np.abs(np.angle(b / np.where(a == 0, 1, a))))
    out: list[int] = []
    for k in np.argsort(-angle):
        if angle[k] <= turn:
            break
        if all(abs(int(i[k]) - c) > reach for c in out):
            out.append(int(i[k]))
    return sorted(out)


def pen_outline(
    z: ComplexArray, *, spacing: float, closed: bool = False
) -> tuple[ComplexArray, list[int]]:
    """The pen's samples ``z`` as cubic controls (k, 4) (see the module docstring), and the
    indices of the nodes kept as corners."""
    z = _respaced(np.asarray(z, dtype=np.complex128), spacing)
    reach = max(1, round(CORNER_REACH / spacing))
    corners = _corners(z, reach, CORNER_TURN)
    fixed = sorted({0, len(z) - 1, *corners})
    smooth = z.copy()
    for a, b in itertools.pairwise(fixed):  # averaged between corners, not across
        if b - a > 2:
            smooth[a + 1 : b] = (z[a : b - 1] + z[a + 1 : b] + z[a + 2 : b + 1]) / 3
    z = smooth
    if closed:
        z[-1] = z[0]
    n = len(z)
    tangent = np.empty(n, dtype=np.complex128)
    tangent[1:-1] = (z[2:] - z[:-2]) / 2
    tangent[0], tangent[-1] = z[1] - z[0], z[-1] - z[-2]
    if closed and not corners:
        tangent[0] = tangent[-1] = (z[1] - z[-2]) / 2
    ctrl = np.empty((n - 1, 4), dtype=np.complex128)
    ctrl[:, 0], ctrl[:, 3] = z[:-1], z[1:]
    out_t, in_t = tangent[:-1].copy(), tangent[1:].copy()
    for c in corners:  # one-sided tangents: the outline turns here
        if c < n - 1:
            out_t[c] = z[c + 1] - z[c]
        if c > 0:
            in_t[c - 1] = z[c] - z[c - 1]
    ctrl[:, 1] = z[:-1] + out_t / 3
    ctrl[:, 2] = z[1:] - in_t / 3
    return ctrl, corners


def pressure_factors(
    ink: FloatArray, pressure: FloatArray, points: FloatArray, *, tolerance: float
) -> FloatArray:
    """The line weight the pen's pressure gives each typed point (``points``, fitted to the
    ``ink`` samples): twice the pressure where the ink passed the point (the nearest sample,
    found in order along the ink, a few samples averaged), so that a pressure of 0.5 (a
    mouse's, a light pen's) keeps the style's width."""
    # Averaged over up to five samples centred on each, fewer near the ends (which keep their
    # own pressure: a tapering pen's lift is not pulled towards the middle).
    n = len(pressure)
    half = np.minimum(2, np.minimum(np.arange(n), n - 1 - np.arange(n)))
    total = np.concatenate([[0.0], np.cumsum(pressure)])
    idx = np.arange(n)
    p = (total[idx + half + 1] - total[idx - half]) / (2 * half + 1)
    seg = np.abs(np.diff(ink[:, 0] + 1j * ink[:, 1]))
    s = np.concatenate([[0.0], np.cumsum(seg)])
    at, out = 0, np.empty(len(points))
    for k, q in enumerate(points):
        # The next point lies at most a few times its chord further along the ink.
        reach = s[at] + 3.0 * (float(np.hypot(*(q - points[k - 1]))) if k else 0.0) + 4 * tolerance
        hi = max(at + 1, int(np.searchsorted(s, reach, side="right")))
        d = np.hypot(*(ink[at:hi] - q).T)
        at += int(np.argmin(d))
        out[k] = 2.0 * p[at]
    return np.clip(np.round(out, 3), 0.05, 100.0)


def fit_pen(
    samples: Any,
    *,
    tolerance: float,
    method: Method,
    close_reach: float = CLOSE_REACH,
    pressures: Any = None,
) -> dict[str, Any]:
    """Typed points for a pen stroke ``samples`` ([[x, y], …] in scene pixels): {points
    (rows), closed (bool), error (reached, pixels), tolerance, corners (how many)}. With
    the pen's ``pressures`` (one a sample), each row ends with its point's width factor
    (:func:`pressure_factors`).
    Raises ValueError for samples that are not a stroke."""
    if method not in METHODS:
        raise ValueError(f"method: expected one of {', '.join(METHODS)}")
    xy = np.asarray(samples, dtype=np.float64)
    if xy.ndim != 2 or xy.shape[1] < 2 or not 2 <= len(xy) <= MAX_SAMPLES:
        raise ValueError(f"points: expected 2 to {MAX_SAMPLES} samples [x, y]")
    if not np.isfinite(xy[:, :2]).all() or np.abs(xy[:, :2]).max() > 1e6:
        raise ValueError("points: expected finite coordinates within a million pixels")
    z = xy[:, 0] + 1j * xy[:, 1]
    length = float(np.abs(np.diff(z)).sum())
    if length < tolerance:
        raise ValueError("the stroke is shorter than the tolerance: nothing to draw")
    closed = abs(z[-1] - z[0]) <= close_reach and length > 8 * close_reach
    spacing = max(1.0, min(2.0 * tolerance, length / 8))
    ctrl, corners = pen_outline(z, spacing=spacing, closed=closed)
    fit = fit_outlines([(ctrl, closed)], tolerance=tolerance, method=method)
    rows: list[list[Any]] = [[round(x, 2), round(y, 2), kind] for x, y, kind in fit.drawing.rows()]
    if pressures is not None:
        pressure = np.asarray(pressures, dtype=np.float64)
        if pressure.shape != (len(xy),) or not np.isfinite(pressure).all():
            raise ValueError("pressures: expected one number a sample")
        factors = pressure_factors(
            xy[:, :2], np.clip(pressure, 0, 1), fit.drawing.points, tolerance=tolerance
        )
        rows = [[*row, float(f)] for row, f in zip(rows, factors, strict=True)]
    return {
        "points": rows,
        "closed": bool(fit.drawing.closed[0]),
        "error": round(fit.error, 3),
        "tolerance": tolerance,
        "corners": len(corners),
    }
