"""Features drawn frontally, lifted onto the clay model, turned and projected (SPEC section 6,
the paper's Figure 14); what the head hides is cut (beyond the paper), a closed feature partly
hidden is filled over its visible part only."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from .._types import FloatArray
from ..core.drawing import Drawing
from ..core.smooth import DEFAULT_METHOD, Method, smooth
from .contours import contour_path, densify, visible_runs
from .model import Surface
from .outline import Silhouette, silhouette
from .view import View

Arr = FloatArray

__all__ = ["Projected", "as_drawing", "project_features"]


@dataclass(frozen=True)
class Projected:
    """One frame of a turning head: visible runs of the features, the outline, the grid.

    A run is a polyline of canvas pixels; ``run_feature`` is its stroke in the features,
    ``run_closed`` whether it is a closed loop (a closed stroke seen whole, or the visible
    part of a closed stroke partly hidden, which comes before that stroke's own runs), and
    ``run_ink`` whether it is inked: the visible part of a partly hidden closed stroke is a
    fill only (its edge is inked by the stroke's visible runs, the outline and whatever
    hides the rest).
    """

    runs: list[Arr] = field(default_factory=list)
    run_feature: list[int] = field(default_factory=list)
    run_closed: list[bool] = field(default_factory=list)
    outline: Arr | None = None
    grid: list[Arr] = field(default_factory=list)
    run_ink: list[bool] = field(default_factory=list)


def _seen(surface: Surface, view: View, xy: Arr, *, what: str) -> list[Arr]:
    """The visible runs of a frontal curve (model units) lifted onto the surface."""
    p = surface.lift(xy, what=what)
    facing = view.facing(p, surface.normals(xy))
    towards, reach = view.towards_eye(p)
    hidden = surface.occluded(p, towards, reach)
    return visible_runs(view.project(p), facing, hidden)


def _fill(runs: list[Arr], line: Arr, contour: list[tuple[Arr, bool]], gap: float) -> Arr | None:
    """The visible part of a closed stroke partly hidden, as a closed ring: its visible runs
    (in order along the stroke, the last joined to the first where they meet at its start),
    each closed to the next along the visible contour between the cuts (the terminator seen
    edge-on is the outline; a nose's edge bounds what the nose hides), or straight across
    where no contour passes within ``gap`` of both cuts."""
    if (
        len(runs) > 1
        and np.array_equal(runs[-1][-1], line[-1])
        and np.array_equal(runs[0][0], line[0])
    ):
        runs = [np.vstack([runs[-1], runs[0][1:]]), *runs[1:-1]]
    parts: list[Arr] = []
    for k, run in enumerate(runs):
        parts.append(run)
        path = contour_path(run[-1], runs[(k + 1) % len(runs)][0], contour, max_gap=gap)
        if path is not None and len(path):
            parts.append(path)
    ring = np.concatenate(parts)
    if len(ring) < 3:
        return None
    return np.asarray(np.vstack([ring, ring[:1]]), dtype=np.float64)


def _grid_lines(surface: Surface, count: int = 9, samples: int = 80) -> list[Arr]:
    ax, ay = surface.extent
    lines = []
    for k in np.linspace(-1, 1, count + 2)[1:-1]:
        xs = np.linspace(-ax, ax, samples)
        lines.append(np.c_[xs, np.full(samples, k * ay)])
        ys = np.linspace(-ay, ay, samples)
        lines.append(np.c_[np.full(samples, k * ax), ys])
    out = []
    for line in lines:
        z = surface.height(line[:, 0], line[:, 1])
        keep = np.isfinite(z)
        if keep.sum() >= 2:
            out.append(line[keep])
    return out


def project_features(
    features: Drawing,
    surface: Surface,
    view: View,
    *,
    frontal: View,
    method: Method = DEFAULT_METHOD,
    tolerance: float = 0.25,
    outline: bool = True,
    wireframe: bool = False,
    step: float = 1.5,
) -> Projected:
    """Smooth the frontal ``features`` (canvas pixels, seen by ``frontal``), lift them onto
    ``surface``, turn and project them by ``view``; cut what the head hides.

    A closed stroke seen whole is one closed run. A closed stroke partly hidden gets, before
    its visible runs (inked, open), its visible part as a closed run without ink, for the
    fill: bounded by the runs and the visible contour between the cuts (see :func:`_fill`).
    """
    # Straight in the frontal drawing is curved on the head: sample finely before lifting.
    lines = [densify(line, step) for line in smooth(features, method=method, tolerance=tolerance)]
    sil: Silhouette | None = None
    runs: list[Arr] = []
    owner: list[int] = []
    whole: list[bool] = []
    ink: list[bool] = []
    for s, line in enumerate(lines):
        seen = _seen(surface, view, frontal.to_model(line), what=f"features, stroke {s}")
        closed = features.closed[s]
        if closed and seen and not (len(seen) == 1 and len(seen[0]) == len(line)):
            sil = sil or silhouette(surface, view)
            ring = _fill(seen, line, sil.contour, gap=3.0 * step)
            if ring is not None:
                runs.append(ring)
                owner.append(s)
                whole.append(True)
                ink.append(False)
        for run in seen:
            runs.append(run)
            owner.append(s)
            whole.append(bool(closed and len(seen) == 1 and len(run) == len(line)))
            ink.append(True)
    grid: list[Arr] = []
    if wireframe:
        for line in _grid_lines(surface):
            grid += _seen(surface, view, line, what="grid")
    ring = None
    if outline:
        ring = (sil or silhouette(surface, view)).outline
    return Projected(runs, owner, whole, ring, grid, ink)


def as_drawing(parts: Sequence[Arr], *, closed: Sequence[int] = ()) -> Drawing:
    """Polylines (each ≥ 2 points) as strokes of one Drawing; pen up between them. The
    ``closed`` ones are loops whose last point repeats the first (it is dropped)."""
    loops = set(closed)
    parts = [p[:-1] if k in loops else p for k, p in enumerate(parts)]
    return Drawing.from_polylines(parts, closed=sorted(loops))
