"""Similarity transforms in the plane (SPEC section 4): complex and matrix forms.

The similarity that carries vector a -> b onto vector c -> d is z ↦ m·(z − a) + c with
m = (d − c)/(b − a). The paper writes m as the matrix k·W.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from .._types import ComplexArray, FloatArray

PathsAbout = Literal["centre", "fixed_point"]

__all__ = [
    "PathsAbout",
    "carry",
    "paper_matrix",
    "spiral",
    "spiral_paths",
    "to_complex",
    "to_xy",
    "turn_angle",
]


def to_complex(xy: ArrayLike) -> ComplexArray:
    """(..., 2) coordinates as complex numbers x + iy.

    >>> to_complex([[1, 2], [3, -4]]).tolist()
    [(1+2j), (3-4j)]
    """
    arr = np.asarray(xy, dtype=np.float64)
    return arr[..., 0] + 1j * arr[..., 1]


def to_xy(z: ArrayLike) -> FloatArray:
    """Complex numbers as (..., 2) coordinates.

    >>> to_xy([1 + 2j, 3 - 4j]).tolist()
    [[1.0, 2.0], [3.0, -4.0]]
    """
    zz = np.asarray(z, dtype=np.complex128)
    return np.stack([zz.real, zz.imag], axis=-1)


def carry(a: ArrayLike, b: ArrayLike, c: ArrayLike, d: ArrayLike) -> ComplexArray:
    """The multiplier m = (d − c)/(b − a) of the similarity carrying a -> b onto c -> d.

    All arguments are complex (broadcast together). The caller checks b ≠ a.

    >>> complex(carry(0, 1, 0, 2j))  # a quarter turn, twice as long
    2j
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


def turn_angle(ref_a: complex, ref_b: complex, *, turn: float | None = None) -> float:
    """The angle (radians) by which the vector ``ref_a`` turns onto ``ref_b`` (SPEC section 4).

    Two keys fix the turn only up to whole revolutions. Without ``turn`` it is the shorter
    way, in (−π, π] (exactly half a revolution counts as +π, from x towards y); ``turn``
    (degrees, the animator's choice, e.g. +270 for the long way round) picks the angle
    θ + 2πk nearest to it.

    >>> round(math.degrees(turn_angle(1, 1j)), 6)
    90.0
    >>> round(math.degrees(turn_angle(1, 1j, turn=-270)), 6)  # the long way round
    -270.0
    """
    theta = float(np.angle(complex(ref_b) / complex(ref_a)))
    if turn is None:
        return theta
    wanted = math.radians(float(turn))
    return theta + 2 * math.pi * round((wanted - theta) / (2 * math.pi))


def spiral(
    ref_a: complex, ref_b: complex, fractions: ArrayLike, *, turn: float | None = None
) -> ComplexArray:
    """``ref_a`` turned and scaled evenly towards ``ref_b``: ref_a·exp(λ·(ln(|b|/|a|) + iθ)).

    Angle and log-length go linearly with the fractions λ (a logarithmic spiral), θ by
    :func:`turn_angle`; λ = 0 gives ``ref_a`` and λ = 1 exactly ``ref_b``. Both vectors must
    be non-zero (the caller checks).

    >>> spiral(1, 4j, [0, 0.5, 1]).round(6).tolist()  # halfway: turned 45°, twice as long
    [(1+0j), (1.414214+1.414214j), 4j]
    """
    lam = np.asarray(fractions, dtype=np.float64)
    a, b = complex(ref_a), complex(ref_b)
    log_m = complex(math.log(abs(b) / abs(a)), turn_angle(a, b, turn=turn))
    v = np.asarray(a * np.exp(lam * log_m), dtype=np.complex128)
    return np.where(lam == 1.0, b, v)


def spiral_paths(
    tip_a: complex,
    base_a: complex,
    tip_b: complex,
    base_b: complex,
    fractions: ArrayLike,
    *,
    turn: float | None = None,
    about: PathsAbout = "centre",
) -> tuple[ComplexArray, ComplexArray]:
    """Where a tip and a base go when nobody drew their paths (SPEC section 4, our default).

    The keys say how the figure turns: by the similarity carrying the first key's
    base -> tip onto the second's. The reference vector follows :func:`spiral` (it turns and
    scales evenly) either way; ``about`` says where it goes meanwhile:

    - ``"centre"``: its centre moves on a straight line (for a figure travelling while it
      turns, as a drawn rig would move);
    - ``"fixed_point"``: tip and base, and so every point of the figure, move as that one
      similarity carried evenly, z ↦ c + m^λ·(z − c) about its fixed point c (the arcs the
      keys' similarity implies, for keys with nothing else to say how they move, such as
      keys drawn separately and imported).

    A vector that neither turns nor scales gives exactly the straight paths either way.
    Returns the (tip, base) positions at each fraction, complex; the keys' own points
    exactly at λ = 0 and 1.

    >>> tip, base = spiral_paths(1, -1, 1j, -1j, [0.5], about="fixed_point")  # about 0
    >>> complex(tip[0].round(6)), complex(base[0].round(6))
    ((0.707107+0.707107j), (-0.707107-0.707107j))
    """
    lam = np.asarray(fractions, dtype=np.float64)
    ta, ba, tb, bb = (complex(v) for v in (tip_a, base_a, tip_b, base_b))
    if about == "fixed_point":
        return _fixed_point_paths(ta, ba, tb, bb, lam, turn=turn)
    tip_line = (1.0 - lam) * ta + lam * tb
    base_line = (1.0 - lam) * ba + lam * bb
    if ta - ba == tb - bb:
        return np.asarray(tip_line, np.complex128), np.asarray(base_line, np.complex128)
    # The straight lines plus half the spiral's departure from the straight blend of the
    # vectors, on each side: the centre stays on its line, the keys' points are exact.
    half = 0.5 * (spiral(ta - ba, tb - bb, lam, turn=turn) - (tip_line - base_line))
    half = np.where((lam == 0.0) | (lam == 1.0), 0.0, half)
    return np.asarray(tip_line + half, np.complex128), np.asarray(base_line - half, np.complex128)


def _fixed_point_paths(
    ta: complex, ba: complex, tb: complex, bb: complex, lam: FloatArray, *, turn: float | None
) -> tuple[ComplexArray, ComplexArray]:
    """Tip and base under the keys' similarity z ↦ m·z + t carried evenly about its fixed
    point c = t/(1 − m): z(λ) = c + m^λ·(z − c) = z_a + g(λ)·(z_b − z_a) with
    g(λ) = (m^λ − 1)/(m − 1), written so for a turn near zero, where c goes far away and
    g tends to λ (the straight paths). A whole number of revolutions with no scale (m = 1
    but the animator asked for the spin) has no fixed point: the centre then moves straight.
    """
    ref_a, ref_b = ta - ba, tb - bb
    log_m = complex(math.log(abs(ref_b) / abs(ref_a)), turn_angle(ref_a, ref_b, turn=turn))
    m_less_1 = complex(np.exp(log_m)) - 1.0
    if abs(log_m) < 1e-6:
        # (e^{λL} − 1)/(e^L − 1) = λ·(1 + (λ − 1)·L/2 + O(L²))
        g = lam * (1.0 + 0.5 * (lam - 1.0) * log_m)
    elif abs(m_less_1) < 1e-9 * abs(log_m):
        return spiral_paths(ta, ba, tb, bb, lam, turn=turn, about="centre")
    else:
        g = (np.exp(lam * log_m) - 1.0) / m_less_1
    g = np.where(lam == 0.0, 0.0, np.where(lam == 1.0, 1.0, g))
    tip = np.asarray(ta + g * (tb - ta), np.complex128)
    base = np.asarray(ba + g * (bb - ba), np.complex128)
    return tip, base
