"""Coordinate transformations of the paper's Figure 2, chained in order.

(a) movement, (b) rotation, (c) expansion and contraction per axis, and the distortions of
the axes of (d) and (e) (Figure 3: a grid bent and tapered): one coordinate shifted by a
function of the other (bend: x += k·y²) or scaled by one (taper: x *= 1 + k·y), for either
axis. Each works on complex points (frames, samples) with per-frame constants.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from .._types import ComplexArray, FloatArray

Arr = FloatArray
ComplexArr = ComplexArray

__all__ = [
    "AFFINE",
    "TRANSFORMS",
    "Transform",
    "affine_of",
    "apply_affine",
    "apply_transform",
    "compose",
]


def _move(z: ComplexArr, a: list[Arr]) -> ComplexArr:
    return z + (a[0] + 1j * a[1])[:, None]


def _rotate(z: ComplexArr, a: list[Arr]) -> ComplexArr:
    return z * np.exp(1j * np.radians(a[0]))[:, None]


def _scale(z: ComplexArr, a: list[Arr]) -> ComplexArr:
    return z.real * a[0][:, None] + 1j * (z.imag * a[1][:, None])


def _bend_x(z: ComplexArr, a: list[Arr]) -> ComplexArr:
    return z + a[0][:, None] * z.imag * z.imag


def _bend_y(z: ComplexArr, a: list[Arr]) -> ComplexArr:
    return z + 1j * (a[0][:, None] * z.real * z.real)


def _taper_x(z: ComplexArr, a: list[Arr]) -> ComplexArr:
    return z.real * (1.0 + a[0][:, None] * z.imag) + 1j * z.imag


def _taper_y(z: ComplexArr, a: list[Arr]) -> ComplexArr:
    return z.real + 1j * (z.imag * (1.0 + a[0][:, None] * z.real))


class Transform(NamedTuple):
    """A transformation of Figure 2: how it maps points, and how many constants it takes."""

    fn: Callable[[ComplexArr, list[Arr]], ComplexArr]
    constants: int


TRANSFORMS: dict[str, Transform] = {
    "move": Transform(_move, 2),
    "rotate": Transform(_rotate, 1),
    "scale": Transform(_scale, 2),
    "bend_x": Transform(_bend_x, 1),
    "bend_y": Transform(_bend_y, 1),
    "taper_x": Transform(_taper_x, 1),
    "taper_y": Transform(_taper_y, 1),
}


def apply_transform(name: str, z: ComplexArr, constants: list[Arr]) -> ComplexArr:
    return TRANSFORMS[name].fn(z, constants)


AFFINE = frozenset({"move", "rotate", "scale"})
Affine = tuple[ComplexArr, ComplexArr, ComplexArr]


def affine_of(name: str, constants: list[Arr]) -> Affine:
    """Movement, rotation and expansion as z ↦ a·z + b·z̄ + c (per-frame a, b, c)."""
    n = len(constants[0])
    one, zero = np.ones(n, dtype=np.complex128), np.zeros(n, dtype=np.complex128)
    if name == "move":
        return one, zero, constants[0] + 1j * constants[1]
    if name == "rotate":
        return np.exp(1j * np.radians(constants[0])), zero, zero
    if name == "scale":
        sx, sy = constants
        return (
            (0.5 * (sx + sy)).astype(np.complex128),
            (0.5 * (sx - sy)).astype(np.complex128),
            zero,
        )
    raise KeyError(name)


def compose(first: Affine, then: Affine) -> Affine:
    """The affine map ``then ∘ first``."""
    a1, b1, c1 = first
    a2, b2, c2 = then
    return (a2 * a1 + b2 * np.conj(b1), a2 * b1 + b2 * np.conj(a1), a2 * c1 + b2 * np.conj(c1) + c2)


def apply_affine(m: Affine, z: ComplexArr) -> ComplexArr:
    """a·z + b·z̄ + c for every frame; one (F, 3) @ (3, S) product when z is one shape."""
    a, b, c = m
    if z.shape[0] == 1 and len(a) > 1:
        basis = np.stack([z[0], np.conj(z[0]), np.ones(z.shape[1], dtype=np.complex128)])
        out: ComplexArr = np.stack([a, b, c], axis=1) @ basis
        return out
    return a[:, None] * z + b[:, None] * np.conj(z) + c[:, None]
