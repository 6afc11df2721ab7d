"""The clay model (SPEC section 6): a surface z = f(x, y) and the closed body between it and
its mirror z = −f(x, y); heights, slopes, where the body is, how deep a line goes into it,
what it hides; and the surface sampled once on a grid, with its rim."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._types import FloatArray
from ..errors import InbetweenerError
from ..expr import ExprError, compile_expr
from .contours import edge_start_values, level_chains, refine_crossings

Arr = FloatArray

__all__ = ["Surface", "SurfaceError", "SurfaceGrid"]

HeightFn = Callable[[Arr, Arr], Arr]

# Grid nodes per axis for the contour generator and the rim (cells of about 1/40 of the
# head's width; each curve's points are then refined onto the exact curve).
GRID_NODES = 81
# Refinement tolerance, as a fraction of the surface's extent.
TOLERANCE = 1e-6
# A body whose rim stands lower than this (a fraction of its span) has no side wall there;
# one thinner than this has no inside.
_WALL = 1e-2
_THIN = 1e-9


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
        return np.asarray(np.column_stack([xy, z]), dtype=np.float64)

    def gradient(self, x: Arr, y: Arr, *, step: float = 1e-4) -> tuple[Arr, Arr, Arr]:
        """f, ∂f/∂x and ∂f/∂y at points, by central differences (one-sided at the rim, where
        one side falls off the surface); NaN off the surface. One call of the height."""
        h = step * max(self.extent)
        x, y = np.broadcast_arrays(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
        shape = x.shape
        x, y = x.ravel(), y.ravel()
        stencil = self.height(
            np.concatenate([x, x + h, x - h, x, x]), np.concatenate([y, y, y, y + h, y - h])
        ).reshape(5, -1)
        f, east, west, north, south = stencil
        with np.errstate(invalid="ignore"):
            fx = (east - west) / (2 * h)
            fy = (north - south) / (2 * h)
            fx = np.where(np.isfinite(fx), fx, (f - west) / h)
            fx = np.where(np.isfinite(fx), fx, (east - f) / h)
            fy = np.where(np.isfinite(fy), fy, (f - south) / h)
            fy = np.where(np.isfinite(fy), fy, (north - f) / h)
        return f.reshape(shape), fx.reshape(shape), fy.reshape(shape)

    def half_slopes(self, x: Arr, y: Arr, *, step: float = 1e-4) -> tuple[Arr, Arr, Arr]:
        """f, f·∂f/∂x and f·∂f/∂y (half the slopes of f²), by central differences of f²:
        finite and smooth up to a rim where f falls to 0 like a square root (a sphere's),
        where f's own slopes run off to infinity. One call of the height."""
        h = step * max(self.extent)
        x, y = np.broadcast_arrays(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
        shape = x.shape
        x, y = x.ravel(), y.ravel()
        f, east, west, north, south = self.height(
            np.concatenate([x, x + h, x - h, x, x]), np.concatenate([y, y, y, y + h, y - h])
        ).reshape(5, -1)
        with np.errstate(invalid="ignore"):
            g, ge, gw, gn, gs = f * f, east * east, west * west, north * north, south * south
            gx = (ge - gw) / (4 * h)
            gy = (gn - gs) / (4 * h)
            gx = np.where(np.isfinite(gx), gx, (g - gw) / (2 * h))
            gx = np.where(np.isfinite(gx), gx, (ge - g) / (2 * h))
            gy = np.where(np.isfinite(gy), gy, (g - gs) / (2 * h))
            gy = np.where(np.isfinite(gy), gy, (gn - g) / (2 * h))
        return f.reshape(shape), gx.reshape(shape), gy.reshape(shape)

    def normals(self, xy: Arr, *, step: float = 1e-4) -> Arr:
        """Outward unit normals (−f_x, −f_y, 1) of the front at (n, 2) points."""
        _, fx, fy = self.gradient(xy[:, 0], xy[:, 1], step=step)
        n = np.stack([-fx, -fy, np.ones_like(fx)], axis=1)
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        return np.nan_to_num(n, nan=0.0)

    def inside(self, x: Arr, y: Arr) -> NDArray[np.bool_]:
        """Whether (x, y) is under the body: within the extent, where the height is more
        than a hair (``_THIN`` of the body's span; a surface that merely touches 0, like
        ``sqrt(max(1 - x*x - y*y, 0))`` outside its disk, has no thickness to see there)."""
        ax, ay = self.extent
        with np.errstate(invalid="ignore"):
            z = self.height(x, y)
            inside = (np.abs(x) <= ax) & (np.abs(y) <= ay) & np.isfinite(z)
            return np.asarray(inside & (z > _THIN * self.span))

    @cached_property
    def span(self) -> float:
        """A length beyond which nothing of the body lies, seen from any point of it."""
        ax, ay = self.extent
        top = self.height(np.zeros(1), np.zeros(1))
        zmax = float(top[0]) if np.isfinite(top[0]) else 0.0
        return 2.5 * max(ax, ay, zmax)

    def _inside_along(self, p: Arr, u: Arr, t: Arr) -> NDArray[np.bool_]:
        """(n, len(t)): whether p + t·u lies inside the body (strictly: |z| < f − tol)."""
        q = p[:, None, :] + t[None, :, None] * u[:, None, :]
        z = self.height(q[..., 0], q[..., 1])
        tol = 1e-6 * self.span
        with np.errstate(invalid="ignore"):
            return np.asarray(np.isfinite(z) & (np.abs(q[..., 2]) < z - tol))

    @cached_property
    def box(self) -> Arr:
        """(3, 2): a box holding the whole body (the extent, and the tallest height on the
        grid, with a margin)."""
        ax, ay = self.extent
        top = float(np.nanmax(self.grid.f, initial=0.0))
        return np.array([[-ax, ax], [-ay, ay], [-top, top]]) * 1.01 + np.array([[-1, 1]]) * 1e-9

    def depth(
        self,
        origin: Arr,
        direction: Arr,
        *,
        start: Arr | float = -np.inf,
        stop: Arr | float = np.inf,
        samples: int = 48,
    ) -> Arr:
        """How deep each line p + t·u (start < t < stop) goes into the body: the largest
        f² − z² along it (> 0 inside the body, 0 on it, < 0 outside), with f taken as 0 off
        the surface: continuous across a rim where f falls to 0 (smooth where it falls like
        a square root, as a sphere's does). Sampled ``samples`` times where the line is in
        the body's :attr:`box`, then 16 times more finely around the best sample on the
        surface and around the best at all. −inf for a line that misses the box."""
        n = len(origin)
        lo, hi = np.broadcast_to(start, n).astype(float), np.broadcast_to(stop, n).astype(float)
        with np.errstate(divide="ignore", invalid="ignore"):
            for axis in range(3):
                u, p = direction[:, axis], origin[:, axis]
                a = (self.box[axis, 0] - p) / u
                b = (self.box[axis, 1] - p) / u
                inside = (p >= self.box[axis, 0]) & (p <= self.box[axis, 1])
                enter = np.where(u != 0, np.minimum(a, b), np.where(inside, -np.inf, np.inf))
                leave = np.where(u != 0, np.maximum(a, b), np.where(inside, np.inf, -np.inf))
                lo, hi = np.maximum(lo, enter), np.minimum(hi, leave)
        hit = hi > lo
        lo, hi = np.where(hit, lo, 0.0), np.where(hit, hi, 0.0)
        grid = np.linspace(0.0, 1.0, samples)
        t = lo[:, None] + (hi - lo)[:, None] * grid[None, :]
        phi, on = self._phi(origin, direction, t)
        best = phi.max(axis=1)
        rows = np.arange(n)
        # Around the best sample on the surface and the best at all (with f = 0 off it, whose
        # maximum may be where the line crosses z = 0 off the body, by a rim it grazes).
        fine = np.linspace(0.0, 1.0, 17)[None, :]
        for k in (np.argmax(np.where(on, phi, -np.inf), axis=1), np.argmax(phi, axis=1)):
            t0 = t[rows, np.maximum(k - 1, 0)]
            t1 = t[rows, np.minimum(k + 1, samples - 1)]
            best = np.maximum(
                best,
                self._phi(origin, direction, t0[:, None] + (t1 - t0)[:, None] * fine)[0].max(
                    axis=1
                ),
            )
        return np.asarray(np.where(hit, best, -np.inf), dtype=np.float64)

    def _phi(self, origin: Arr, direction: Arr, t: Arr) -> tuple[Arr, NDArray[np.bool_]]:
        """f² − z² at p + t·u ((n, m) parameters t), with f = 0 off the surface; and
        whether each sample is on the surface."""
        q = origin[:, None, :] + t[..., None] * direction[:, None, :]
        with np.errstate(invalid="ignore"):
            f = self.height(q[..., 0], q[..., 1])
            on = np.isfinite(f) & (f >= 0)
            f = np.where(on, f, 0.0)
            phi = f * f - q[..., 2] ** 2
        return np.asarray(phi, dtype=np.float64), np.asarray(on, dtype=bool)

    def occluded(self, p: Arr, towards: Arr, reach: Arr, *, steps: int = 96) -> NDArray[np.bool_]:
        """Whether the ray from each surface point towards the viewer passes through the
        body (between z = −f and z = f) on its way: hidden behind another part of the head
        (a nose, say), which a back-face test alone cannot see."""
        t = self.span * (np.arange(1, steps + 1) / steps)
        inside = self._inside_along(p, towards, t) & (t[None, :] < reach[:, None])
        return np.asarray(inside.any(axis=1))

    @cached_property
    def grid(self) -> SurfaceGrid:
        """The surface sampled on a grid over its extent, and its rim: the same for every
        view, so computed once per surface."""
        return SurfaceGrid.of(self)


@dataclass(frozen=True)
class SurfaceGrid:
    """Heights and half slopes of f² on a grid of ``GRID_NODES`` × ``GRID_NODES`` nodes over
    the extent (padded by one ring of nodes off the surface), and the rim as polylines of
    (x, y, z) points.

    The rim is where the body ends: the boundary of the region under it
    (:meth:`Surface.inside`), found by marching squares on that region and bisection along
    the grid edges. Where f is 0 there (a head, a
    sphere) front and back meet in one curve; where it is not (a surface cut off by its
    extent) the body has a side wall, and the rim is two creases, at z = f and z = −f.
    """

    xs: Arr
    ys: Arr
    f: Arr
    ffx: Arr  # f·∂f/∂x
    ffy: Arr  # f·∂f/∂y
    rims: tuple[tuple[Arr, bool], ...]

    @classmethod
    def of(cls, surface: Surface) -> SurfaceGrid:
        ax, ay = surface.extent
        xs = _padded(np.linspace(-ax, ax, GRID_NODES))
        ys = _padded(np.linspace(-ay, ay, GRID_NODES))
        gx, gy = np.meshgrid(xs, ys)
        inside = surface.inside(gx, gy)
        f, ffx, ffy = (np.where(inside, v, np.nan) for v in surface.half_slopes(gx, gy))
        tol = TOLERANCE * max(ax, ay)
        rims: list[tuple[Arr, bool]] = []
        sign = np.where(inside, 1.0, -1.0)

        def on_surface(x: Arr, y: Arr) -> Arr:
            return np.where(surface.inside(x, y), 1.0, -1.0)

        for chain in level_chains(sign):
            # Points just inside the rim (within the tolerance), where f is defined.
            first = edge_start_values(chain.edges, sign)
            xy = refine_crossings(
                chain.edges, xs, ys, first, on_surface, tolerance=tol, positive_side=True
            )
            z = np.maximum(np.nan_to_num(surface.height(xy[:, 0], xy[:, 1]), nan=0.0), 0.0)
            # A height that falls to 0 at the rim (like a sphere's, as √δ within δ of it)
            # is still about √tol just inside: that is one rim at z = 0, not a wall.
            if z.max(initial=0.0) <= _WALL * surface.span:
                rims.append((np.c_[xy, np.zeros(len(xy))], chain.closed))
            else:
                rims += [(np.c_[xy, z], chain.closed), (np.c_[xy, -z], chain.closed)]
        return cls(xs, ys, f, ffx, ffy, tuple(rims))


def _padded(v: Arr) -> Arr:
    step = v[1] - v[0]
    return np.concatenate([[v[0] - step], v, [v[-1] + step]])
