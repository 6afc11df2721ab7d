"""The potentiometers of a figure and the keyframed tracks that turn them (SPEC section 5)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from .._types import FloatArray
from ..core.timing import Linear, Timing, TimingError
from ..expr import ExprError

Arr = FloatArray

__all__ = ["FigureError", "Pot", "Track"]


class FigureError(ExprError):
    """A figure, a pot value or a track that cannot be used; the message says where."""


@dataclass(frozen=True)
class Pot:
    """A potentiometer: a named parameter with a range and a default."""

    name: str
    low: float
    high: float
    default: float

    @property
    def range(self) -> tuple[float, float]:
        return (self.low, self.high)

    def check(self, values: Arr, *, clamp: bool, figure: str) -> Arr:
        if clamp:
            return np.clip(values, self.low, self.high)
        bad = (values < self.low) | (values > self.high)
        if np.any(bad):
            v = float(np.asarray(values)[bad].flat[0])
            raise FigureError(
                f"figure {figure!r}: pot {self.name!r} set to {v:g}, outside its "
                f"range {self.low:g} … {self.high:g}"
            )
        return values


@dataclass(frozen=True)
class Track:
    """Keyframed values of one pot: (frame, value) keys, eased by ``timing`` between keys.

    The track passes exactly through every key; before the first key it holds the first
    value, after the last key the last.
    """

    pot: str
    keys: tuple[tuple[int, float], ...]
    timing: Timing = field(default_factory=Linear)

    def __post_init__(self) -> None:
        frames = [k for k, _ in self.keys]
        if not self.keys:
            raise TimingError(f"track {self.pot!r}: needs at least one (frame, value) key")
        if frames != sorted(frames) or len(set(frames)) != len(frames):
            raise TimingError(f"track {self.pot!r}: key frames must increase, got {frames}")

    def values(self, frames: int) -> Arr:
        """The track at every whole frame 0 … frames − 1."""
        return self.at(np.arange(frames, dtype=np.float64))

    def at(self, frame: ArrayLike) -> Arr:
        """The track at frame positions ``frame`` (reals: time is continuous)."""
        f = np.atleast_1d(np.asarray(frame, dtype=np.float64))
        kf = np.array([k for k, _ in self.keys], dtype=np.float64)
        kv = np.array([v for _, v in self.keys], dtype=np.float64)
        if len(kf) == 1:
            return np.full(len(f), kv[0])
        seg = np.clip(np.searchsorted(kf, f, side="right") - 1, 0, len(kf) - 2)
        u = np.clip((f - kf[seg]) / (kf[seg + 1] - kf[seg]), 0.0, 1.0)
        eased = self.timing.at(u)
        out = np.asarray(kv[seg] + (kv[seg + 1] - kv[seg]) * eased, dtype=np.float64)
        exact = np.isin(f, kf)
        out[exact] = kv[np.searchsorted(kf, f[exact])]
        return out
