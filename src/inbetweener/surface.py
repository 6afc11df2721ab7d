"""3D from a clay model (SPEC section 6, the paper's Figure 14): features on z = f(x, y).

A head is a surface z = f(x, y) — an expression, a built-in shape, or fitted to heights
measured on a clay model. Eyes and mouth are drawn frontally; every smoothed sample of
them is lifted to (x, y, f(x, y)), turned by a view (yaw, pitch, roll) and projected,
orthographically or in perspective. Beyond the paper, what the head itself hides is not
drawn: strokes are cut where they turn away from the viewer (the pen lifts there), and the
head's outline for the current view is drawn too. The head is taken as the closed body
between the measured front z = f(x, y) and its mirror z = −f(x, y) behind. A point is hidden
where it faces away (cut exactly at the terminator; the test checks a sphere's) or where the
ray from it to the viewer passes through the body (a nose in front of a cheek). The outline
is the convex hull of the projected body: exact for convex heads.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .core.drawing import Drawing
from .core.smooth import Method, smooth
from .errors import InbetweenerError
from .expr import ExprError, compile_expr

__all__ = ["Surface", "SurfaceError", "View", "project_features", "rotation"]

Arr = NDArray[np.float64]
HeightFn = Callable[[Arr, Arr], Arr]


class SurfaceError(InbetweenerError):
    """A surface that cannot be built or used; the message says what and where."""


@dataclass(frozen=True)
class Surface:
    """A height field z = f(x, y) ≥ 0 over the region where it is defined (model units)."""

    height: HeightFn
    extent: tuple[float, float]  # half-width and half-height of the region holding it
    name: str = "surface"

    @classmethod
    def expression(
        cls, text: str, *, extent: tuple[float, float] = (1.0, 1.0), where: str = "surface"
    ) -> Surface:
        """z = f(x, y) written as a safe expression of x and y (negative or NaN: outside)."""
        try:
            expr = compile_expr(text, names={"x", "y"}, where=where)
        except ExprError as exc:
            raise SurfaceError(str(exc)) from None

        def height(x: Arr, y: Arr) -> Arr:
            with np.errstate(all="ignore"):
                value = expr._fn({"x": x, "y": y})
            return np.broadcast_to(np.asarray(value, dtype=np.float64), np.shape(x))

        return cls(height, extent, name=text)

    @classmethod
    def ellipsoid(cls, a: float = 1.0, b: float = 1.0, c: float = 1.0) -> Surface:
        """The front half of an ellipsoid with semi-axes a (x), b (y), c (z)."""
        if min(a, b, c) <= 0:
            raise SurfaceError(f"ellipsoid: semi-axes must be positive, got {a}, {b}, {c}")

        def height(x: Arr, y: Arr) -> Arr:
            inside = 1.0 - (x / a) ** 2 - (y / b) ** 2
            with np.errstate(invalid="ignore"):
                return np.where(inside >= 0, c * np.sqrt(np.maximum(inside, 0.0)), np.nan)

        return cls(height, (a, b), name=f"ellipsoid({a:g}, {b:g}, {c:g})")

    @classmethod
    def head(cls) -> Surface:
        """A rounded head: an egg, fuller at the cheeks and narrower at the crown."""
        a, b, c = 1.0, 1.2, 0.95

        def height(x: Arr, y: Arr) -> Arr:
            width = a * (1.0 - 0.08 * y / b)
            inside = 1.0 - (x / width) ** 2 - (y / b) ** 2
            with np.errstate(invalid="ignore"):
                return np.where(inside >= 0, c * np.sqrt(np.maximum(inside, 0.0)), np.nan)

        return cls(height, (a * 1.1, b), name="head")

    @classmethod
    def fit(cls, samples: ArrayLike, *, smoothing: float = 0.0) -> Surface:
        """Fit the heights measured on a clay model: (x, y, z) rows, thin-plate spline."""
        pts = np.asarray(samples, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != 3:
            raise SurfaceError(f"clay samples: expected (x, y, z) rows, got shape {pts.shape}")
        if not np.isfinite(pts).all():
            raise SurfaceError("clay samples: coordinates must be finite")
        if len(pts) < 6:
            raise SurfaceError(
                f"clay samples: {len(pts)} given; a thin-plate fit needs at "
                "least 6 points spread over the face"
            )
        if np.linalg.matrix_rank(np.c_[pts[:, :2], np.ones(len(pts))]) < 3:
            raise SurfaceError("clay samples: the (x, y) positions lie on one line")
        try:
            from scipy.interpolate import RBFInterpolator
        except ImportError:
            raise SurfaceError("fitting a clay model needs scipy: pip install scipy") from None
        rbf = RBFInterpolator(
            pts[:, :2], pts[:, 2], kernel="thin_plate_spline", smoothing=smoothing
        )
        hx = float(np.abs(pts[:, 0]).max())
        hy = float(np.abs(pts[:, 1]).max())

        def height(x: Arr, y: Arr) -> Arr:
            xy = np.stack([np.ravel(x), np.ravel(y)], axis=1)
            z = rbf(xy).reshape(np.shape(x))
            return np.where(z >= 0, z, np.nan)

        return cls(height, (hx, hy), name="fitted clay model")

    def lift(self, xy: Arr, *, what: str = "feature") -> Arr:
        """(n, 2) frontal points to (n, 3) points on the surface; outside is an error."""
        z = self.height(xy[:, 0], xy[:, 1])
        bad = ~np.isfinite(z)
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise SurfaceError(
                f"{what}: point ({xy[k, 0]:.3g}, {xy[k, 1]:.3g}) is off the surface {self.name!r}"
            )
        return np.asarray(np.c_[xy, z], dtype=np.float64)

    def normals(self, xy: Arr, *, step: float = 1e-4) -> Arr:
        """Outward unit normals (−f_x, −f_y, 1) of the front at (n, 2) points."""
        x, y = xy[:, 0], xy[:, 1]
        h = step * max(self.extent)

        def f(px: Arr, py: Arr) -> Arr:
            return self.height(px, py)

        fx = (f(x + h, y) - f(x - h, y)) / (2 * h)
        fy = (f(x, y + h) - f(x, y - h)) / (2 * h)
        # At the rim one side of the difference falls off the surface: use the other.
        fx = np.where(np.isfinite(fx), fx, (f(x, y) - f(x - h, y)) / h)
        fx = np.where(np.isfinite(fx), fx, (f(x + h, y) - f(x, y)) / h)
        fy = np.where(np.isfinite(fy), fy, (f(x, y) - f(x, y - h)) / h)
        fy = np.where(np.isfinite(fy), fy, (f(x, y + h) - f(x, y)) / h)
        n = np.stack([-fx, -fy, np.ones_like(fx)], axis=1)
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        return np.nan_to_num(n, nan=0.0)

    def occluded(self, p: Arr, towards: Arr, reach: Arr, *, steps: int = 96) -> NDArray[np.bool_]:
        """Whether the ray from each surface point towards the viewer passes through the
        body (between z = −f and z = f) on its way: hidden behind another part of the head
        (a nose, say), which a back-face test alone cannot see."""
        ax, ay = self.extent
        top = self.height(np.zeros(1), np.zeros(1))
        zmax = float(top[0]) if np.isfinite(top[0]) else 0.0
        span = 2.5 * max(ax, ay, zmax)
        t = span * (np.arange(1, steps + 1) / steps)
        q = p[:, None, :] + t[None, :, None] * towards[:, None, :]
        z = self.height(q[..., 0], q[..., 1])
        tol = 1e-6 * span
        with np.errstate(invalid="ignore"):
            inside = np.isfinite(z) & (np.abs(q[..., 2]) < z - tol)
        inside &= t[None, :] < reach[:, None]
        return np.asarray(inside.any(axis=1))

    @cached_property
    def body_points(self) -> Arr:
        """Points of the closed body, front and mirrored back, on a 120 × 120 grid: the same
        for every view, so computed once per surface."""
        ax, ay = self.extent
        gx, gy = np.meshgrid(np.linspace(-ax, ax, 120), np.linspace(-ay, ay, 120))
        xy = np.stack([gx.ravel(), gy.ravel()], axis=1)
        z = self.height(xy[:, 0], xy[:, 1])
        keep = np.isfinite(z)
        xy, z = xy[keep], z[keep]
        return np.concatenate([np.c_[xy, z], np.c_[xy, -z]])


def rotation(yaw: float, pitch: float, roll: float) -> Arr:
    """The view's rotation: yaw about y (turning the head left/right), then pitch about x
    (nodding), then roll about the view axis; angles in degrees."""
    cy, sy = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
    cp, sp = math.cos(math.radians(pitch)), math.sin(math.radians(pitch))
    cr, sr = math.cos(math.radians(roll)), math.sin(math.radians(roll))
    r_yaw = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    r_pitch = np.array([[1, 0, 0], [0, cp, -sp], [0, sp, cp]])
    r_roll = np.array([[cr, -sr, 0], [sr, cr, 0], [0, 0, 1]])
    return np.asarray(r_roll @ r_pitch @ r_yaw, dtype=np.float64)


@dataclass(frozen=True)
class View:
    """Where the head is seen from: a centre (canvas pixels), a scale (pixels per model
    unit), a direction (yaw, pitch, roll in degrees) and a projection."""

    centre: tuple[float, float] = (320.0, 240.0)
    scale: float = 150.0
    yaw: float = 0.0
    pitch: float = 0.0
    roll: float = 0.0
    projection: Literal["orthographic", "perspective"] = "orthographic"
    distance: float = 6.0  # camera distance in model units, for perspective

    def to_model(self, xy_px: Arr) -> Arr:
        """Frontal canvas pixels to model units (y up)."""
        cx, cy = self.centre
        return np.asarray(
            np.c_[(xy_px[:, 0] - cx) / self.scale, (cy - xy_px[:, 1]) / self.scale],
            dtype=np.float64,
        )

    def project(self, p: Arr) -> Arr:
        """(n, 3) model points to (n, 2) canvas pixels after the turn."""
        q = p @ rotation(self.yaw, self.pitch, self.roll).T
        x, y = q[:, 0], q[:, 1]
        if self.projection == "perspective":
            k = self.distance / (self.distance - q[:, 2])
            x, y = x * k, y * k
        cx, cy = self.centre
        return np.asarray(np.c_[cx + self.scale * x, cy - self.scale * y], dtype=np.float64)

    def towards_eye(self, p: Arr) -> tuple[Arr, Arr]:
        """Unit directions from model points towards the viewer, and how far the viewer is
        (infinitely far, for the orthographic view: then the length is a large number)."""
        r = rotation(self.yaw, self.pitch, self.roll)
        if self.projection == "perspective":
            eye = r.T @ np.array([0.0, 0.0, self.distance])
            to_eye = eye - p
            length = np.linalg.norm(to_eye, axis=1)
            return to_eye / length[:, None], length
        d = r.T @ np.array([0.0, 0.0, 1.0])
        return np.broadcast_to(d, p.shape), np.full(len(p), np.inf)

    def facing(self, p: Arr, n: Arr) -> Arr:
        """How much each surface point faces the viewer (> 0: visible on a convex head)."""
        r = rotation(self.yaw, self.pitch, self.roll)
        rn = n @ r.T
        if self.projection == "perspective":
            eye = np.array([0.0, 0.0, self.distance])
            to_eye = eye - p @ r.T
            return np.asarray(
                np.einsum("ij,ij->i", rn, to_eye / np.linalg.norm(to_eye, axis=1, keepdims=True)),
                dtype=np.float64,
            )
        return rn[:, 2]


@dataclass(frozen=True)
class Projected:
    """One frame of a turning head: visible runs of the features, the outline, the grid."""

    runs: list[Arr] = field(default_factory=list)
    run_feature: list[int] = field(default_factory=list)
    run_closed: list[bool] = field(default_factory=list)  # a closed stroke seen whole
    outline: Arr | None = None
    grid: list[Arr] = field(default_factory=list)


def _densify(line: Arr, step: float) -> Arr:
    """Subdivide a polyline so that no piece is longer than ``step`` (its points are kept)."""
    seg = np.hypot(*np.diff(line, axis=0).T)
    pieces = np.maximum(np.ceil(seg / step).astype(np.int64), 1)
    if np.all(pieces == 1):
        return line
    starts = np.repeat(line[:-1], pieces, axis=0)
    deltas = np.repeat(np.diff(line, axis=0) / pieces[:, None], pieces, axis=0)
    offset = np.arange(int(pieces.sum())) - np.repeat(np.cumsum(pieces) - pieces, pieces)
    return np.asarray(np.vstack([starts + offset[:, None] * deltas, line[-1:]]), dtype=np.float64)


def _visible_runs(pts2: Arr, facing: Arr, hidden: NDArray[np.bool_] | None = None) -> list[Arr]:
    """Split a projected polyline where it turns away or goes behind another part of the
    head. Where the facing value crosses zero (the terminator) the cut is interpolated
    there; where it goes behind, half-way between the samples (at most half a step off)."""
    vis = facing > 0
    if hidden is not None:
        vis &= ~hidden
    runs: list[Arr] = []
    current: list[Arr] = []
    for k in range(len(pts2)):
        if vis[k]:
            if not current and k > 0 and not vis[k - 1]:
                current.append(_cross(pts2, facing, k - 1, k))
            current.append(pts2[k])
        elif current:
            current.append(_cross(pts2, facing, k - 1, k))
            runs.append(np.array(current))
            current = []
    if current:
        runs.append(np.array(current))
    return [r for r in runs if len(r) >= 2]


def _cross(pts2: Arr, facing: Arr, i: int, j: int) -> Arr:
    a, b = facing[i], facing[j]
    u = a / (a - b) if (a > 0) != (b > 0) else 0.5
    return np.asarray(pts2[i] + u * (pts2[j] - pts2[i]), dtype=np.float64)


def _seen(surface: Surface, view: View, xy: Arr, *, what: str) -> list[Arr]:
    """The visible runs of a frontal curve (model units) lifted onto the surface."""
    p = surface.lift(xy, what=what)
    facing = view.facing(p, surface.normals(xy))
    towards, reach = view.towards_eye(p)
    hidden = surface.occluded(p, towards, reach)
    return _visible_runs(view.project(p), facing, hidden)


def _outline(surface: Surface, view: View) -> Arr:
    from scipy.spatial import ConvexHull

    proj = view.project(surface.body_points)
    hull = ConvexHull(proj)
    ring = proj[hull.vertices]
    return np.vstack([ring, ring[:1]])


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
    method: Method = "analog",
    tolerance: float = 0.25,
    outline: bool = True,
    wireframe: bool = False,
    step: float = 1.5,
) -> Projected:
    """Smooth the frontal ``features`` (canvas pixels, seen by ``frontal``), lift them onto
    ``surface``, turn and project them by ``view``; cut what the head hides."""
    # Straight in the frontal drawing is curved on the head: sample finely before lifting.
    lines = [_densify(line, step) for line in smooth(features, method=method, tolerance=tolerance)]
    runs: list[Arr] = []
    owner: list[int] = []
    whole: list[bool] = []
    for s, line in enumerate(lines):
        seen = _seen(surface, view, frontal.to_model(line), what=f"features, stroke {s}")
        for run in seen:
            runs.append(run)
            owner.append(s)
            whole.append(bool(features.closed[s] and len(seen) == 1 and len(run) == len(line)))
    grid: list[Arr] = []
    if wireframe:
        for line in _grid_lines(surface):
            grid += _seen(surface, view, line, what="grid")
    return Projected(runs, owner, whole, _outline(surface, view) if outline else None, grid)


def as_drawing(parts: Sequence[Arr], *, closed: Sequence[int] = ()) -> Drawing:
    """Polylines (each ≥ 2 points) as strokes of one Drawing; pen up between them. The
    ``closed`` ones are loops whose last point repeats the first (it is dropped)."""
    loops = set(closed)
    parts = [p[:-1] if k in loops else p for k, p in enumerate(parts)]
    return Drawing.from_polylines(parts, closed=sorted(loops))
