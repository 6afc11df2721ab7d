"""Similarity transforms in the plane (SPEC section 4): complex and matrix forms.

The similarity that carries vector a -> b onto vector c -> d is z ↦ m·(z − a) + c with
m = (d − c)/(b − a). The paper writes m as the matrix k·W.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .._types import ComplexArray, FloatArray

__all__ = ["carry", "paper_matrix", "to_complex", "to_xy"]


def to_complex(xy: ArrayLike) -> ComplexArray:
    """(..., 2) coordinates as complex numbers x + iy."""
    arr = np.asarray(xy, dtype=np.float64)
    return arr[..., 0] + 1j * arr[..., 1]


def to_xy(z: ArrayLike) -> FloatArray:
    """Complex numbers as (..., 2) coordinates."""
    zz = np.asarray(z, dtype=np.complex128)
    return np.stack([zz.real, zz.imag], axis=-1)


def carry(a: ArrayLike, b: ArrayLike, c: ArrayLike, d: ArrayLike) -> ComplexArray:
    """The multiplier m = (d − c)/(b − a) of the similarity carrying a -> b onto c -> d.

    All arguments are complex (broadcast together). The caller checks b ≠ a.
    """
    m = (np.asarray(d) - np.asarray(c)) / (np.asarray(b) - np.asarray(a))
    return np.asarray(m, dtype=np.complex128)


def paper_matrix(base: ArrayLike, tip: ArrayLike, q: ArrayLike, p: ArrayLike) -> FloatArray:
    """The paper's k·W for carrying the vector base -> tip onto q -> p (SPEC section 4).

    k·W = 1/|tip − base|² · [[w1, w2], [−w2, w1]] with w1 = (tip − base)·(p − q) and
    w2 = (tip − base)_y (p − q)_x − (tip − base)_x (p − q)_y. Points are (..., 2) arrays;
    the result is (..., 2, 2), to be applied to column vectors (z − base).
    """
    u = np.asarray(tip, dtype=np.float64) - np.asarray(base, dtype=np.float64)
    v = np.asarray(p, dtype=np.float64) - np.asarray(q, dtype=np.float64)
    w1 = u[..., 0] * v[..., 0] + u[..., 1] * v[..., 1]
    w2 = u[..., 1] * v[..., 0] - u[..., 0] * v[..., 1]
    k = 1.0 / (u[..., 0] ** 2 + u[..., 1] ** 2)
    row0 = np.stack([w1, w2], axis=-1)
    row1 = np.stack([-w2, w1], axis=-1)
    return k[..., None, None] * np.stack([row0, row1], axis=-2)
