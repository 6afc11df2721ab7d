"""Where a head is seen from (SPEC section 6): the turn (yaw, pitch, roll), the projection
(orthographic or perspective), and what faces the viewer."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np

from .._types import FloatArray

Arr = FloatArray

__all__ = ["View", "rotation"]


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

    @cached_property
    def matrix(self) -> Arr:
        """The view's rotation (:func:`rotation`), computed once."""
        return rotation(self.yaw, self.pitch, self.roll)

    def to_model(self, xy_px: Arr) -> Arr:
        """Frontal canvas pixels to model units (y up)."""
        cx, cy = self.centre
        return np.asarray(
            np.stack([(xy_px[:, 0] - cx) / self.scale, (cy - xy_px[:, 1]) / self.scale], axis=1),
            dtype=np.float64,
        )

    def project(self, p: Arr) -> Arr:
        """(n, 3) model points to (n, 2) canvas pixels after the turn."""
        q = p @ self.matrix.T
        x, y = q[:, 0], q[:, 1]
        if self.projection == "perspective":
            k = self.distance / (self.distance - q[:, 2])
            x, y = x * k, y * k
        cx, cy = self.centre
        out = np.stack([cx + self.scale * x, cy - self.scale * y], axis=1)
        return np.asarray(out, dtype=np.float64)

    def towards_eye(self, p: Arr) -> tuple[Arr, Arr]:
        """Unit directions from model points towards the viewer, and how far the viewer is
        (infinitely far, for the orthographic view: then the length is a large number)."""
        r = self.matrix
        if self.projection == "perspective":
            eye = r.T @ np.array([0.0, 0.0, self.distance])
            to_eye = eye - p
            length = np.linalg.norm(to_eye, axis=1)
            return to_eye / length[:, None], length
        d = r.T @ np.array([0.0, 0.0, 1.0])
        return np.broadcast_to(d, p.shape), np.full(len(p), np.inf)

    def facing(self, p: Arr, n: Arr) -> Arr:
        """How much each surface point faces the viewer (> 0: visible on a convex head)."""
        r = self.matrix
        rn = n @ r.T
        if self.projection == "perspective":
            eye = np.array([0.0, 0.0, self.distance])
            to_eye = eye - p @ r.T
            return np.asarray(
                np.einsum("ij,ij->i", rn, to_eye / np.linalg.norm(to_eye, axis=1, keepdims=True)),
                dtype=np.float64,
            )
        return rn[:, 2]

    def lines_through(self, px: Arr) -> tuple[Arr, Arr]:
        """The view lines through (n, 2) canvas points, in model coordinates: a point on
        each (where the line meets the picture plane through the centre) and the unit
        direction towards the viewer."""
        cx, cy = self.centre
        x, y = (px[:, 0] - cx) / self.scale, (cy - px[:, 1]) / self.scale
        r = self.matrix
        origin = np.stack([x, y, np.zeros(len(px))], axis=1)
        if self.projection == "perspective":
            towards = np.stack([-x, -y, np.full(len(px), self.distance)], axis=1)
            towards /= np.linalg.norm(towards, axis=1, keepdims=True)
        else:
            towards = np.tile([0.0, 0.0, 1.0], (len(px), 1))
        return np.asarray(origin @ r, dtype=np.float64), np.asarray(towards @ r, dtype=np.float64)

    def eye(self) -> tuple[Arr, bool]:
        """In model coordinates: the eye (perspective, True) or the unit direction towards
        the viewer (orthographic, False)."""
        r = self.matrix
        if self.projection == "perspective":
            return np.asarray(r.T @ np.array([0.0, 0.0, self.distance])), True
        return np.asarray(r.T @ np.array([0.0, 0.0, 1.0])), False

    def turning(self, x: Arr, y: Arr, f: Arr, ffx: Arr, ffy: Arr, side: float | Arr) -> Arr:
        """How the front (``side`` +1: the point (x, y, f), normal (−f_x, −f_y, 1)) or the
        mirrored back (−1: (x, y, −f), normal (−f_x, −f_y, −1)) faces the viewer: the view
        ray's component along the normal, times f (given f·f_x and f·f_y, see
        :meth:`Surface.half_slopes`, so that it stays finite up to the rim). Its zero set is
        the contour generator; it has the sign of :meth:`facing` where f > 0."""
        e, perspective = self.eye()
        if perspective:
            return np.asarray(
                -(e[0] - x) * ffx - (e[1] - y) * ffy + side * (e[2] - side * f) * f,
                dtype=np.float64,
            )
        return np.asarray(-e[0] * ffx - e[1] * ffy + side * e[2] * f, dtype=np.float64)
