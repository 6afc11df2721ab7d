"""Timing: how far along a motion (or a potentiometer track) each frame is (SPEC section 4).

A timing turns a frame count into m+1 fractions, the first 0 and the last 1. The same
objects time motion paths, inbetween blends and potentiometer tracks. Time is continuous:
``fractions_at(j, m)`` gives the fraction at any frame position j in [0, m] (not only at
whole frames), so a scene rendered at another frame rate samples the same motion.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from .._types import FloatArray
from ..errors import InbetweenerError

__all__ = [
    "EASE_FAMILIES",
    "Ease",
    "Linear",
    "ReadPoints",
    "SpacingChart",
    "Timing",
    "TimingError",
    "ease_function",
]


class TimingError(InbetweenerError):
    """A timing that cannot be used: wrong ends, wrong length, unknown easing."""


def _in_sine(u: FloatArray) -> FloatArray:
    return 1.0 - np.cos(0.5 * math.pi * u)


def _power(k: int) -> Callable[[FloatArray], FloatArray]:
    def ease_in(u: FloatArray) -> FloatArray:
        return u**k

    return ease_in


def _in_expo(u: FloatArray) -> FloatArray:
    return np.where(u > 0, 2.0 ** (10.0 * u - 10.0), 0.0) - (1 - u) * 2.0**-10


def _in_circ(u: FloatArray) -> FloatArray:
    return 1.0 - np.sqrt(np.maximum(1.0 - u * u, 0.0))


def _in_back(u: FloatArray) -> FloatArray:
    c = 1.70158
    return (c + 1.0) * u**3 - c * u**2


EASE_FAMILIES: dict[str, Callable[[FloatArray], FloatArray]] = {
    "sine": _in_sine,
    "quad": _power(2),
    "cubic": _power(3),
    "quart": _power(4),
    "quint": _power(5),
    "expo": _in_expo,
    "circ": _in_circ,
    "back": _in_back,
}

EaseKind = Literal["in", "out", "in_out"]


def ease_function(kind: EaseKind, family: str) -> Callable[[FloatArray], FloatArray]:
    """The easing curve u ↦ f(u) with f(0) = 0 and f(1) = 1 (``back`` overshoots inside)."""
    try:
        f_in = EASE_FAMILIES[family]
    except KeyError:
        raise TimingError(
            f"unknown easing family {family!r}; expected one of {', '.join(EASE_FAMILIES)}"
        ) from None
    if kind == "in":
        return f_in
    if kind == "out":
        return lambda u: 1.0 - f_in(1.0 - u)
    if kind == "in_out":
        return lambda u: np.where(u < 0.5, 0.5 * f_in(2 * u), 1.0 - 0.5 * f_in(2 - 2 * u))
    raise TimingError(f"unknown easing {kind!r}; expected in, out or in_out")


def _check_m(m: int) -> None:
    if m < 1:
        raise TimingError(f"a motion needs at least 2 frames (m ≥ 1), got m = {m}")


class Timing:
    """Base of the timings: ``fractions(m)`` gives m+1 values from 0 to 1."""

    def fractions(self, m: int) -> FloatArray:
        """The fraction reached at each whole frame j = 0..m."""
        _check_m(m)
        return self.fractions_at(np.arange(m + 1, dtype=np.float64), m)

    def fractions_at(self, j: ArrayLike, m: int) -> FloatArray:
        """The fraction reached at frame positions ``j`` in [0, m] (any real j)."""
        _check_m(m)
        u = np.asarray(j, dtype=np.float64) / m
        f = np.array(self.at(u), dtype=np.float64)
        # The motion starts and ends exactly on its keys, whatever the rounding of the curve.
        f[u <= 0.0] = 0.0
        f[u >= 1.0] = 1.0
        return f

    def at(self, u: FloatArray) -> FloatArray:
        """The timing as a function of the linear fraction u in [0, 1]."""
        raise TimingError(f"{type(self).__name__} has no continuous form")


@dataclass(frozen=True)
class Linear(Timing):
    """Even spacing: frame j is at j/m.

    >>> Linear().fractions(4).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    """

    def at(self, u: FloatArray) -> FloatArray:
        return np.asarray(u, dtype=np.float64)


@dataclass(frozen=True)
class Ease(Timing):
    """Slow in, slow out or both, in one of the usual families (sine, cubic, back, …).

    >>> Ease("in_out", "sine").fractions(4).round(4).tolist()
    [0.0, 0.1464, 0.5, 0.8536, 1.0]
    """

    kind: EaseKind = "in_out"
    family: str = "sine"

    def __post_init__(self) -> None:
        ease_function(self.kind, self.family)  # validates

    def at(self, u: FloatArray) -> FloatArray:
        return np.asarray(ease_function(self.kind, self.family)(np.asarray(u, float)), float)


@dataclass(frozen=True)
class SpacingChart(Timing):
    """An animator's spacing chart: the fraction of the move reached at each frame."""

    values: tuple[float, ...] = field(default=(0.0, 1.0))

    def __post_init__(self) -> None:
        vals = np.asarray(self.values, dtype=np.float64)
        if vals.ndim != 1 or len(vals) < 2:
            raise TimingError("a spacing chart needs at least two fractions (0 … 1)")
        if not np.all(np.isfinite(vals)):
            raise TimingError("spacing chart: fractions must be finite numbers")
        if vals[0] != 0.0 or vals[-1] != 1.0:
            raise TimingError(
                f"spacing chart must start at 0 and end at 1; it runs {vals[0]:g} … {vals[-1]:g}"
            )

    @classmethod
    def of(cls, values: Sequence[float]) -> SpacingChart:
        return cls(tuple(float(v) for v in values))

    def fractions_at(self, j: ArrayLike, m: int) -> FloatArray:
        """The chart's own entries at whole frames, straight lines between them."""
        if m != len(self.values) - 1:
            raise TimingError(
                f"spacing chart has {len(self.values)} entries but the motion has {m + 1} frames"
            )
        jj = np.asarray(j, dtype=np.float64)
        grid = np.arange(m + 1, dtype=np.float64)
        return np.asarray(np.interp(jj, grid, np.asarray(self.values, float)), dtype=np.float64)

    def at(self, u: FloatArray) -> FloatArray:
        m = len(self.values) - 1
        return self.fractions_at(np.asarray(u, dtype=np.float64) * m, m)


@dataclass(frozen=True)
class ReadPoints(Timing):
    """Literally as in the paper: the motion path's own read points are the frames."""

    def fractions_at(self, j: ArrayLike, m: int) -> FloatArray:
        raise TimingError("ReadPoints takes the path's own points; it has no fractions")
