"""The outline of a turned head (beyond the paper, SPEC section 6): the body's true silhouette.

The contour generator (where the surface turns away from the view ray) of the front and of
the mirrored back, and the rim, from marching squares over the surface's grid refined onto
the exact curves; the points whose view line goes into the body nowhere else are the
outline, joined into one closed ring whose gaps are closed on the body's true edge.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .._types import FloatArray
from .contours import (
    Chain,
    edge_start_values,
    level_chains,
    order_pieces,
    refine_crossings,
    runs_of,
    signed_area,
)
from .model import GRID_NODES, TOLERANCE, Surface
from .view import View

Arr = FloatArray

__all__ = ["Silhouette", "silhouette"]


# Samples each way along a view line: to tell whether a contour point is on the outline,
# and (finer: a line grazing the rim may go into the body for only a short way) to find the
# body's edge in the picture; and how closely that edge is found (a fraction of the extent).
_LINE_SAMPLES = 24
_EDGE_SAMPLES = 32
_EDGE_TOLERANCE = 2e-4


@dataclass(frozen=True)
class Silhouette:
    """The body's outline in one view, and the visible pieces of its contour generator (the
    outline's and those inside it, like a nose's edge), as canvas polylines."""

    outline: Arr | None
    contour: list[tuple[Arr, bool]]


def silhouette(surface: Surface, view: View, *, steps: int = _LINE_SAMPLES) -> Silhouette:
    """Where the body turns away from the view, refined to the tolerance, and what of it
    is the outline.

    The contour generator of the front and of the mirrored back (where :meth:`View.turning`
    is 0) comes from marching squares over the surface's grid, each point refined by
    bisection along its grid edge with the exact slopes; the rim is the surface's own
    (:class:`SurfaceGrid`). A point of these is on the outline where the whole view line
    through it (both ways) goes into the body nowhere (:meth:`Surface.depth`, sampled
    ``steps`` times each way from the point, and more finely where it comes nearest), and
    visible where the ray towards the viewer does not. The outline's pieces are joined, and
    the gaps between them closed on the body's true edge (:func:`_close_outline`).
    """
    grid = surface.grid
    gx, gy = np.meshgrid(grid.xs, grid.ys)
    found: list[tuple[Chain, Arr, float]] = []
    for side in (1.0, -1.0):
        values = view.turning(gx, gy, grid.f, grid.ffx, grid.ffy, side)
        found += [(c, values, side) for c in level_chains(values)]
    curves: list[tuple[Arr, bool, bool]] = []  # points (k, 3), closed, on the contour
    if found:
        # Both sides refined together: one evaluation of the surface per bisection step.
        edges = np.concatenate([c.edges for c, _, _ in found])
        sides = np.concatenate([np.full(len(c.edges), side) for c, _, side in found])
        first = np.concatenate([edge_start_values(c.edges, v) for c, v, _ in found])

        def exact(x: Arr, y: Arr) -> Arr:
            return view.turning(x, y, *surface.half_slopes(x, y), sides)

        tol = TOLERANCE * max(surface.extent)
        xy = refine_crossings(edges, grid.xs, grid.ys, first, exact, tolerance=tol)
        z = sides * np.nan_to_num(surface.height(xy[:, 0], xy[:, 1]), nan=0.0)
        at = 0
        for c, _, _ in found:
            k = len(c.edges)
            curves.append((np.column_stack([xy[at : at + k], z[at : at + k]]), c.closed, True))
            at += k
    curves += [(rim, closed, False) for rim, closed in grid.rims]
    if not curves:
        return Silhouette(None, [])
    points = np.concatenate([c[0] for c in curves])
    towards, reach = view.towards_eye(points)
    # The line is tangent at the point itself: on the outline it goes in nowhere else.
    shallow = 1e-6 * surface.span**2
    ahead = surface.depth(points, towards, start=0.0, stop=reach, samples=steps)
    visible = np.asarray(ahead <= shallow, dtype=bool)
    on_outline = visible.copy()
    seen = np.flatnonzero(visible)
    behind = surface.depth(points[seen], towards[seen], start=-np.inf, stop=0.0, samples=steps)
    on_outline[seen] = behind <= shallow
    pieces: list[Arr] = []
    contour: list[tuple[Arr, bool]] = []
    at = 0
    for pts, closed, is_contour in curves:
        k = len(pts)
        px = view.project(pts)
        pieces += [px[run] for run in runs_of(on_outline[at : at + k], closed=closed)]
        if is_contour:
            for run in runs_of(visible[at : at + k], closed=closed):
                whole = closed and len(run) == k
                contour.append((np.vstack([px[run], px[run[:1]]]) if whole else px[run], whole))
        at += k
    ring = _close_outline(order_pieces(pieces), surface, view)
    if ring is not None:
        contour.append((ring, True))
    return Silhouette(ring, contour)


def _close_outline(pieces: list[Arr], surface: Surface, view: View) -> Arr | None:
    """One closed outline from its pieces in order, with points added on the true edge of
    the body's picture (:func:`_to_edge`) wherever two neighbours are far apart.

    That is where a contour goes behind another part of the head (a gap between pieces, at
    a corner of the outline), and where the contour generator runs near the rim: there the
    surface stands nearly vertical, a grid cell spans a long way along it, and the contour
    runs along the rim closer than the grid resolves.
    """
    if not pieces:
        return None
    ring = np.concatenate(pieces)
    # Points on the true edge every two grid cells: the chords between them then stray from
    # it by (2 cells)²/(8 radii), a few parts in 10⁵ of the head's size.
    ax, ay = surface.extent
    spacing = 2.0 * view.scale * 2.0 * min(ax, ay) / (GRID_NODES - 1)
    outward = 1.0 if signed_area(ring) > 0 else -1.0
    a, b = ring, np.roll(ring, -1, axis=0)
    gap = np.hypot(*(b - a).T)
    counts = np.maximum(np.ceil(gap / spacing).astype(np.int64) - 1, 0)
    far = np.flatnonzero(counts)
    if len(far) == 0:
        return np.asarray(np.vstack([ring, ring[:1]]), dtype=np.float64)
    m = counts[far]
    which = np.repeat(far, m)
    step = np.concatenate([np.arange(1, k + 1) / (k + 1) for k in m])
    base = a[which] + step[:, None] * (b[which] - a[which])
    chord = (b[which] - a[which]) / gap[which][:, None]
    normal = outward * np.c_[chord[:, 1], -chord[:, 0]]
    edge = _to_edge(base, normal, gap[which], surface, view)
    # Each vertex, then the points added after it.
    order = np.argsort(np.concatenate([np.arange(len(ring)) * 1.0, which + step]), kind="stable")
    out = np.concatenate([ring, edge])[order]
    return np.asarray(np.vstack([out, out[:1]]), dtype=np.float64)


def _to_edge(base: Arr, normal: Arr, reach: Arr, surface: Surface, view: View) -> Arr:
    """Move each canvas point along its unit ``normal`` (by at most ``reach`` out, half that
    in) to the edge of the body's picture, where the view line through it starts to go into
    the body (:meth:`Surface.depth` > 0): the outermost change among probes spaced
    geometrically (the edge is usually near a chord between two of its points, sometimes a
    corner's depth away), then bisection, each point until its bracket is within the
    tolerance. Points with no such change stay where they are."""
    offsets = np.array([-0.5, -0.125, -1 / 32, 0.0, 1 / 32, 0.125, 0.5, 1.0])
    n, k = len(base), len(offsets)

    def deep(px: Arr) -> NDArray[np.bool_]:
        origin, towards = view.lines_through(px)
        return np.asarray(surface.depth(origin, towards, samples=_EDGE_SAMPLES) > 0, dtype=bool)

    probe = base[:, None, :] + (offsets[None, :, None] * reach[:, None, None]) * normal[:, None, :]
    hit = deep(probe.reshape(-1, 2)).reshape(n, k)
    # The outermost bracket: a line into the body followed (outwards) by one that misses.
    edge = hit[:, :-1] & ~hit[:, 1:]
    found = np.asarray(edge.any(axis=1), dtype=bool)
    j = k - 2 - np.argmax(edge[:, ::-1], axis=1)
    lo, hi = offsets[j] * reach, offsets[j + 1] * reach
    tol = _EDGE_TOLERANCE * view.scale * max(surface.extent)
    active = np.flatnonzero(found & (hi - lo > tol))
    while len(active):
        mid = 0.5 * (lo[active] + hi[active])
        inside = deep(base[active] + mid[:, None] * normal[active])
        lo[active] = np.where(inside, mid, lo[active])
        hi[active] = np.where(inside, hi[active], mid)
        active = active[hi[active] - lo[active] > tol]
    moved = base + (0.5 * (lo + hi))[:, None] * normal
    return np.where(found[:, None], moved, base)
