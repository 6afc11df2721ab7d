"""A compiled scene: layers on a timeline, time in seconds, frames made when asked for.

The scene's frame rate fixes the length of every shot (frames at that rate). A frame of an
output at any frame rate F is the instant t = k / F; each layer shows what its shot shows at
its own local position there (a real number: motion is continuous in time), so rendering at
twice the rate gives twice the frames, and every other one is a frame of the scene's own
rate. A frame composites every layer visible at that instant, bottom to top. A carried layer
moves, every frame, by the similarity carrying its carrier's two points from where they are
in the carrier's first frame to where they are now (an animator's peg).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import NDArray

from .._types import ComplexArray, FloatArray
from ..core.drawing import Drawing
from ..errors import OptionError
from ..frame import Frame, Layer
from ..limits import MAX_SCENE_FRAMES
from ..style import RGBA, Style, parse_colour
from .clips import Clip

if TYPE_CHECKING:
    from .model import SceneModel

__all__ = ["Carry", "Scene", "SceneLayer"]

Similarity = tuple[ComplexArray, ComplexArray]  # z ↦ a·z + b, a and b per position

_BATCH = 32  # frames made together: one matrix product per shot, memory kept flat


@dataclass(frozen=True)
class Carry:
    """Layer ``layer`` (an index into the scene's layers) carries by its points ``tip`` and
    ``base``, which sat at ``ref_tip`` and ``ref_base`` in its first frame."""

    layer: int
    tip: int
    base: int
    ref_tip: complex = 0j
    ref_base: complex = 0j


@dataclass(frozen=True)
class SceneLayer:
    """One layer of the timeline: its clips in order and how it sits in the scene."""

    name: str
    clips: tuple[Clip, ...]
    start: float = 0.0  # in frames of the scene's rate (a time in seconds may fall between)
    after: Literal["hold", "hide"] = "hold"
    opacity: float = 1.0
    visible: bool = True
    carry: Carry | None = None
    offsets: tuple[int, ...] = field(init=False)

    def __post_init__(self) -> None:
        offsets = np.concatenate([[0], np.cumsum([c.duration for c in self.clips])])
        object.__setattr__(self, "offsets", tuple(int(o) for o in offsets))

    @property
    def duration(self) -> int:
        return self.offsets[-1]

    @property
    def end(self) -> float:
        return self.start + self.duration

    def local(self, s: FloatArray) -> tuple[FloatArray, NDArray[np.bool_]]:
        """The layer's own position at scene positions ``s`` (clamped to its frames), and
        whether it is shown there."""
        u = s - self.start
        shown = u >= 0
        if self.after == "hide":
            shown &= u < self.duration
        if not self.visible:
            shown[:] = False
        return np.clip(u, 0.0, self.duration - 1.0), shown

    def _split(self, u: FloatArray) -> Iterator[tuple[int, NDArray[np.int64], FloatArray]]:
        """(clip, rows, position within the clip) for layer positions ``u``."""
        which = np.searchsorted(np.asarray(self.offsets[1:-1]), u, side="right")
        for k in sorted(set(which.tolist())):
            rows = np.flatnonzero(which == k)
            clip = self.clips[k]
            yield k, rows, np.minimum(u[rows] - self.offsets[k], clip.duration - 1.0)

    def layers(self, u: FloatArray) -> list[Layer]:
        out: list[Layer | None] = [None] * len(u)
        for k, rows, w in self._split(u):
            for r, layer in zip(rows.tolist(), self.clips[k].layers(w), strict=True):
                out[r] = layer
        return out  # type: ignore[return-value]

    def points(self, u: FloatArray, indices: Sequence[int]) -> ComplexArray:
        out = np.empty((len(u), len(indices)), dtype=np.complex128)
        for k, rows, w in self._split(u):
            out[rows] = self.clips[k].points(w, indices)
        return out

    def keys(self, u: FloatArray) -> NDArray[np.bool_]:
        out = np.zeros(len(u), dtype=bool)
        for k, rows, w in self._split(u):
            whole = w == np.round(w)
            keys = self.clips[k].keys
            out[rows] = whole & np.isin(np.round(w).astype(np.int64), list(keys))
        return out

    @property
    def paths(self) -> list[FloatArray]:
        return [line for clip in self.clips for line in clip.paths]


@dataclass(frozen=True)
class Scene:
    """A validated scene, ready to give frames at its own frame rate or any other."""

    model: SceneModel
    source: str
    layers: tuple[SceneLayer, ...]
    order: tuple[int, ...]  # carriers before the layers they carry
    drawings: dict[str, Drawing]
    styles: dict[str, Style]
    document: dict[str, Any]  # the version 2 document (what worker processes load)
    uses: dict[str, tuple[str, ...]] = field(default_factory=dict)  # figures, surfaces
    drawing_styles: dict[str, tuple[Style, ...]] = field(default_factory=dict)  # per stroke

    def __repr__(self) -> str:
        name = f"{self.source!r}, " if self.source else ""
        return (
            f"Scene({name}{self.width}×{self.height} at {self.fps:g} fps, "
            f"{self.frame_count} frames, {len(self.layers)} layer{'s' * (len(self.layers) != 1)})"
        )

    @property
    def width(self) -> int:
        return self.model.canvas.width

    @property
    def height(self) -> int:
        return self.model.canvas.height

    @property
    def fps(self) -> float:
        return self.model.canvas.fps

    @property
    def background(self) -> RGBA:
        return parse_colour(self.model.canvas.background)

    @cached_property
    def frame_count(self) -> int:
        """Frames at the scene's own rate: as long as its longest layer."""
        return max(1, math.ceil(max(layer.end for layer in self.layers) - 1e-9))

    @property
    def duration(self) -> float:
        """Seconds."""
        return self.frame_count / self.fps

    def rate(self, fps: float | None = None) -> float:
        """The rate of frames asked for at ``fps``: None means the scene's own (here only)."""
        return self.fps if fps is None else float(fps)

    def frame_count_at(self, fps: float | None = None) -> int:
        """Frames at ``fps`` (default: the scene's): the same duration in seconds."""
        if fps is None or fps == self.fps:
            return self.frame_count
        count = max(1, round(self.frame_count * fps / self.fps))
        if count > MAX_SCENE_FRAMES:
            raise OptionError(
                f"fps: the scene's {self.duration:,.6g} s at {fps:g} fps are {count:,} frames; "
                f"a scene has at most {MAX_SCENE_FRAMES:,}: choose a lower rate"
            )
        return count

    def frame(self, index: int, *, fps: float | None = None) -> Frame:
        count = self.frame_count_at(fps)
        if not 0 <= index < count:
            raise IndexError(f"frame {index} does not exist; the scene has {count}")
        return next(self.frames([index], fps=fps))

    def frames(
        self, indices: Iterable[int] | None = None, *, fps: float | None = None
    ) -> Iterator[Frame]:
        """Frames at ``fps`` (default: the scene's), made a few at a time."""
        rate = self.rate(fps)
        items: Sequence[int] = (
            range(self.frame_count_at(fps)) if indices is None else _sequence(indices)
        )
        for lo in range(0, len(items), _BATCH):
            yield from self._batch(items[lo : lo + _BATCH], rate)

    def _batch(self, indices: Sequence[int], rate: float) -> list[Frame]:
        idx = np.asarray(indices, dtype=np.float64)
        s = idx if rate == self.fps else idx * self.fps / rate
        drawn: dict[int, list[Layer]] = {}
        shown: dict[int, NDArray[np.bool_]] = {}
        key = np.zeros(len(s), dtype=bool)
        moves: dict[int, Similarity | None] = {}  # each layer's similarity at these s
        for k in self.order:
            layer = self.layers[k]
            u, visible = layer.local(s)
            shown[k] = visible
            rows = np.flatnonzero(visible)
            if not len(rows):
                continue
            made = layer.layers(u[rows])
            sim = self._similarity(k, s, moves)
            if sim is not None:
                made = [
                    _moved(m, complex(ar), complex(br))
                    for m, ar, br in zip(made, sim[0][rows], sim[1][rows], strict=True)
                ]
            full: list[Layer] = [made[0]] * len(s)
            for r, m in zip(rows.tolist(), made, strict=True):
                full[r] = m
            drawn[k] = full
            key[rows] |= layer.keys(u[rows])
        frames = []
        for r, j in enumerate(indices):
            layers = tuple(
                _finish(drawn[k][r], self.layers[k])
                for k in range(len(self.layers))
                if k in drawn and shown[k][r]
            )
            frames.append(Frame(int(j), layers, bool(key[r]), float(j) / rate))
        return frames

    def world_points(
        self,
        k: int,
        s: FloatArray,
        indices: Sequence[int],
        *,
        memo: dict[int, Similarity | None] | None = None,
    ) -> ComplexArray:
        """Where layer ``k``'s points ``indices`` are on the canvas at scene positions ``s``
        (its carrier's motion included). ``memo`` keeps the layers' similarities at these
        ``s`` between calls."""
        layer = self.layers[k]
        u, _ = layer.local(s)
        z = layer.points(u, indices)
        sim = self._similarity(k, s, {} if memo is None else memo)
        if sim is not None:
            z = sim[0][:, None] * z + sim[1][:, None]
        return z

    def _similarity(
        self, k: int, s: FloatArray, memo: dict[int, Similarity | None]
    ) -> Similarity | None:
        """The similarity z ↦ a·z + b that carries layer ``k`` at scene positions ``s``
        (None: not carried), its carriers' first: a chain of any length, without recursion,
        each layer's similarity made once per ``memo``."""
        chain: list[int] = []
        j = k
        while j not in memo:
            carry = self.layers[j].carry
            if carry is None:
                memo[j] = None
                break
            chain.append(j)
            j = carry.layer
        for j in reversed(chain):
            carry = self.layers[j].carry
            assert carry is not None
            carrier = self.layers[carry.layer]
            u, _ = carrier.local(s)
            now = carrier.points(u, [carry.tip, carry.base])
            up = memo[carry.layer]
            if up is not None:
                now = up[0][:, None] * now + up[1][:, None]
            ref = carry.ref_tip - carry.ref_base
            a = (now[:, 0] - now[:, 1]) / ref
            memo[j] = (a, now[:, 1] - a * carry.ref_base)
        return memo[k]

    def motion_paths(self) -> list[FloatArray]:
        """Every motion path's smoothed line (for onion-skin sheets)."""
        return [line for layer in self.layers for line in layer.paths]


def _sequence(indices: Iterable[int]) -> Sequence[int]:
    return indices if isinstance(indices, (range, list, tuple)) else list(indices)


def _moved(layer: Layer, a: complex, b: complex) -> Layer:
    if a == 1 and b == 0:
        return layer
    p = layer.drawing.points
    z = a * (p[:, 0] + 1j * p[:, 1]) + b
    moved = layer.drawing.with_points(np.stack([z.real, z.imag], axis=1))
    return dataclasses.replace(layer, drawing=moved)


def _finish(layer: Layer, owner: SceneLayer) -> Layer:
    if layer.opacity == owner.opacity and layer.name == owner.name:
        return layer
    return dataclasses.replace(layer, opacity=owner.opacity, name=owner.name)
