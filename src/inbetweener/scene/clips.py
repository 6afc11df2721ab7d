"""Clips: what one shot shows at any instant of its own time (frames at the scene's fps).

A clip is evaluated at local frame positions w in [0, duration − 1], real numbers: time is
continuous, so a scene rendered at another frame rate samples the same motion. Nothing is
computed before it is asked for: a render of one frame of a long shot costs one frame.
Every clip gives whole layers (a drawing and a style per stroke), says which of its whole
frames are keys, and where two of its points are (for layers carried by it).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from .._types import ComplexArray, FloatArray
from ..core.drawing import Drawing
from ..core.inbetween import BlendMethod, Part, inbetween
from ..errors import InbetweenerError
from ..formats.jsonio import FormatError
from ..frame import Layer
from ..style import Style

__all__ = ["Clip", "FigureClip", "MotionClip", "StillClip", "Transition", "TurnClip"]

_POINTS_PER_PRODUCT = 2_000_000


class Clip(Protocol):
    """What a shot compiles to."""

    @property
    def duration(self) -> int: ...
    @property
    def keys(self) -> frozenset[int]: ...
    @property
    def paths(self) -> tuple[FloatArray, ...]: ...
    def layers(self, w: FloatArray) -> list[Layer]: ...
    def points(self, w: FloatArray, indices: Sequence[int]) -> ComplexArray: ...


def _unique(w: FloatArray) -> tuple[FloatArray, NDArray[np.int64]]:
    """Distinct positions and, for each position asked, which distinct one it is.

    (What ``np.unique(w, return_inverse=True)`` gives; its first call imports ``numpy.ma``,
    15-20 ms of every command's start-up.)"""
    w = np.asarray(w, dtype=np.float64).ravel()
    order = np.argsort(w, kind="stable")
    ranked = w[order]
    new = np.ones(len(w), dtype=bool)
    new[1:] = ranked[1:] != ranked[:-1]
    inverse = np.empty(len(w), dtype=np.int64)
    inverse[order] = np.cumsum(new) - 1
    return ranked[new], inverse


@dataclass(frozen=True)
class StillClip:
    """A drawing held still (a ``hold`` shot)."""

    drawing: Drawing
    styles: tuple[Style, ...]
    duration: int
    keys: frozenset[int] = frozenset({0})
    paths: tuple[FloatArray, ...] = ()
    compound: tuple[int, ...] = ()  # frame.Layer.compound: the drawing's holes

    def layers(self, w: FloatArray) -> list[Layer]:
        layer = Layer(self.drawing, self.styles, compound=self.compound)
        return [layer] * len(w)

    def points(self, w: FloatArray, indices: Sequence[int]) -> ComplexArray:
        z = self.drawing.points[list(indices)]
        return np.broadcast_to(z[:, 0] + 1j * z[:, 1], (len(w), len(indices))).copy()


@dataclass(frozen=True)
class Transition:
    """One Type I transition (two keys) or a Type II motion (``end`` None), with the map
    from the shot's own point numbering to this transition's (after an alignment)."""

    start: Drawing
    end: Drawing | None
    parts: tuple[Part, ...]
    frames: int
    method: BlendMethod = "similarity"
    index_map: NDArray[np.int64] | None = None
    where: str = "shot"  # the file and JSON path, for errors found while rendering
    keep_size: bool = False

    def z(self, j: FloatArray) -> ComplexArray:
        """Frames at positions ``j``, a few at a time (a few million points per product)."""
        return self.frames_at(j)[0]

    def frames_at(self, j: FloatArray) -> tuple[ComplexArray, FloatArray | None]:
        """The points of the frames at positions ``j`` and their width factors (None:
        the first key's, in every frame), a few frames at a time."""
        rows = max(1, _POINTS_PER_PRODUCT // max(1, len(self.start)))
        out = np.empty((len(j), len(self.start)), dtype=np.complex128)
        weights: FloatArray | None = None
        try:
            for lo in range(0, len(j), rows):
                got = inbetween(
                    self.start, self.end, parts=self.parts, frames=self.frames,
                    method=self.method, keep_size=self.keep_size, at=j[lo : lo + rows],
                )  # fmt: skip
                out[lo : lo + rows] = got.complex
                if got.widths is not None:
                    if weights is None:
                        weights = np.empty((len(j), len(self.start)), dtype=np.float64)
                    weights[lo : lo + rows] = got.widths
        except InbetweenerError as exc:
            raise FormatError(f"{self.where}: {exc}") from None
        return out, weights


@dataclass(frozen=True)
class MotionClip:
    """Type I (chained keys: one transition per pair) or Type II (one transition).

    Transition t covers local positions [O_t, O_t + m_t] with O_t = Σ_{u<t} m_u: the key
    shared by two transitions is shown once, and time runs on through it without a seam.
    """

    transitions: tuple[Transition, ...]
    styles: tuple[tuple[Style, ...], ...]  # per transition
    keys: frozenset[int]
    paths: tuple[FloatArray, ...] = ()
    compounds: tuple[tuple[int, ...], ...] = ()  # per transition (or none): Layer.compound
    _offsets: tuple[int, ...] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        offsets = np.concatenate([[0], np.cumsum([t.frames - 1 for t in self.transitions])])
        object.__setattr__(self, "_offsets", tuple(int(o) for o in offsets))

    @property
    def duration(self) -> int:
        return self._offsets[-1] + 1

    def _split(self, w: FloatArray) -> list[tuple[int, NDArray[np.int64], FloatArray]]:
        """(transition, rows, positions within it) for the asked positions."""
        bounds = np.asarray(self._offsets[1:-1], dtype=np.float64)
        which = np.searchsorted(bounds, w, side="left")
        out = []
        for t in sorted(set(which.tolist())):
            rows = np.flatnonzero(which == t)
            j = np.clip(w[rows] - self._offsets[t], 0, self.transitions[t].frames - 1)
            out.append((t, rows, j))
        return out

    def layers(self, w: FloatArray) -> list[Layer]:
        values, inverse = _unique(w)
        done: list[Layer | None] = [None] * len(values)
        for t, rows, j in self._split(values):
            tr = self.transitions[t]
            z, weights = tr.frames_at(j)
            styles = self.styles[t]
            holes = self.compounds[t] if self.compounds else ()
            for k, (r, zr) in enumerate(zip(rows.tolist(), z, strict=True)):
                drawing = tr.start.with_points(np.stack([zr.real, zr.imag], axis=1))
                if weights is not None:
                    drawing = drawing.with_widths(weights[k])
                done[r] = Layer(drawing, styles, compound=holes)
        return [done[k] for k in inverse.tolist()]

    def points(self, w: FloatArray, indices: Sequence[int]) -> ComplexArray:
        out = np.empty((len(w), len(indices)), dtype=np.complex128)
        for t, rows, j in self._split(np.asarray(w, dtype=np.float64)):
            tr = self.transitions[t]
            idx = list(indices) if tr.index_map is None else tr.index_map[list(indices)]
            out[rows] = tr.z(j)[:, idx]
        return out


@dataclass(frozen=True)
class FigureClip:
    """An analog figure whose pots follow tracks (SPEC section 5): time t in seconds."""

    template: Drawing
    styles: tuple[Style, ...]
    duration: int
    evaluate: Callable[[FloatArray], list[ComplexArray]]  # local positions -> curves
    keys: frozenset[int] = frozenset({0})
    paths: tuple[FloatArray, ...] = ()

    def _z(self, w: FloatArray) -> ComplexArray:
        return np.concatenate(self.evaluate(np.asarray(w, dtype=np.float64)), axis=1)

    def layers(self, w: FloatArray) -> list[Layer]:
        values, inverse = _unique(w)
        z = self._z(values)
        unique = [
            Layer(self.template.with_points(np.stack([zr.real, zr.imag], axis=1)), self.styles)
            for zr in z
        ]
        return [unique[k] for k in inverse.tolist()]

    def points(self, w: FloatArray, indices: Sequence[int]) -> ComplexArray:
        return self._z(w)[:, list(indices)]


@dataclass(frozen=True)
class TurnClip:
    """A head turning in 3D (SPEC section 6): every frame's strokes are computed when asked."""

    duration: int
    project: Callable[[float], Layer]  # local position -> the turned head's layer
    keys: frozenset[int] = frozenset({0})
    paths: tuple[FloatArray, ...] = ()

    def layers(self, w: FloatArray) -> list[Layer]:
        values, inverse = _unique(w)
        unique = [self.project(float(v)) for v in values]
        return [unique[k] for k in inverse.tolist()]

    def points(self, w: FloatArray, indices: Sequence[int]) -> ComplexArray:
        raise ValueError("a turning head's strokes change from frame to frame: it cannot carry")
