"""A known motion for measuring automatic correspondence (tests and benchmarks share it).

A face (head, two eyes, nose, mouth, a hair line) is carried by a similarity (turned,
scaled, moved) while its mouth and hair bend a little. Key 1 is the face; key 2 is the
face at the end of the motion with its strokes shuffled, open strokes reversed, loops
restarted and run the other way, and every stroke redrawn with other point counts: as if
drawn separately. The true shape of frame j is the face under the motion at λ = j/m.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from inbetweener import Drawing, smooth

FloatArray = NDArray[np.float64]


def circle(cx: float, cy: float, r: float, n: int, phase: float = 0.0) -> FloatArray:
    t = phase + np.linspace(0, 2 * np.pi, n, endpoint=False)
    out: FloatArray = np.c_[cx + r * np.cos(t), cy + r * np.sin(t)]
    return out


def face(counts: tuple[int, ...] = (12, 6, 6, 4, 5, 6), phase: float = 0.0) -> list[FloatArray]:
    head, eye, nose, mouth, hair = counts[0], counts[1], counts[3], counts[4], counts[5]
    return [
        circle(0, 0, 100, head, phase),
        circle(-35, -25, 12, eye, phase),
        circle(35, -25, 12, counts[2], phase),
        np.c_[np.linspace(0, 8, nose), np.linspace(-10, 20, nose)],
        np.c_[np.linspace(-40, 40, mouth), 45 + 12 * np.sin(np.linspace(0, np.pi, mouth))],
        np.c_[np.linspace(-60, 60, hair), -80 - 25 * np.sin(np.linspace(0, np.pi, hair))],
    ]


CLOSED = (0, 1, 2)


@dataclass(frozen=True)
class Motion:
    """z ↦ w(λ)·deform_λ(z) + t(λ): rotation ``angle`` (degrees), scale, translation, and a
    bend of amplitude ``bend`` (figure units) growing with λ."""

    angle: float = 40.0
    scale: float = 1.25
    shift: complex = 180 + 60j
    bend: float = 4.0

    def __call__(self, pts: FloatArray, lam: float) -> FloatArray:
        z = pts[:, 0] + 1j * pts[:, 1]
        z = z + lam * self.bend * 1j * np.sin(z.real / 30.0) * (z.imag > 30)  # mouth, chin
        w = self.scale**lam * np.exp(1j * np.radians(self.angle) * lam)
        z = w * z + lam * self.shift
        out: FloatArray = np.c_[z.real, z.imag]
        return out


def as_drawing(parts: list[FloatArray], closed: tuple[int, ...]) -> Drawing:
    return Drawing.from_polylines(parts, closed=list(closed))


def keys(
    motion: Motion, rng: np.random.Generator
) -> tuple[Drawing, Drawing, Callable[[FloatArray, float], FloatArray]]:
    """Key 1, key 2 (shuffled, reversed, restarted, recounted) and the motion."""
    a = as_drawing(face(), CLOSED)
    parts_b = face((15, 7, 8, 5, 7, 8), phase=0.3)
    moved = [motion(p, 1.0) for p in parts_b]
    order = rng.permutation(len(moved))
    out: list[FloatArray] = []
    closed: list[int] = []
    for new, old in enumerate(order.tolist()):
        p = moved[old]
        if old in CLOSED:
            p = np.roll(p[::-1], int(rng.integers(1, len(p))), axis=0)
            closed.append(new)
        elif rng.random() < 0.7:
            p = p[::-1]
        out.append(p)
    return a, as_drawing(out, tuple(closed)), motion


def dense(d: Drawing, tol: float = 0.05) -> FloatArray:
    return np.concatenate(smooth(d, tolerance=tol))


def chamfer(p: FloatArray, q: FloatArray) -> tuple[float, float]:
    """Symmetric mean and max (Hausdorff) nearest-point distances between two point sets."""
    from scipy.spatial import cKDTree

    d1, _ = cKDTree(q).query(p)
    d2, _ = cKDTree(p).query(q)
    return float((d1.mean() + d2.mean()) / 2), float(max(d1.max(), d2.max()))
