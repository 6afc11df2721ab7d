"""Frames as pixels and as SVG text: one renderer per process, reusing its buffer."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..records import TOLERANCE_PX
from ..scene import Scene
from .png import PngRows, encode_png, png_from_rows, png_rows

__all__ = ["FRAME_BATCH", "FrameRenderer", "RasterOptions", "encode_png"]

FRAME_BATCH = 16
# The most points whose frames are smoothed together (a batch of small frames shares
# numpy's cost per call; a big drawing is smoothed a frame at a time, as memory wants).
SMOOTH_BATCH_POINTS = 20_000


@dataclass(frozen=True)
class RasterOptions:
    """Pictures in pixels: the size (default the scene's canvas), the curve tolerance in
    pixels, the CRT look, and the deflate level of PNG files (0-9; ISA-L has 0-3 and
    takes the nearest)."""

    size: tuple[int, int] | None = None
    tolerance_px: float = TOLERANCE_PX
    crt: bool = False
    png_level: int = 1


class FrameRenderer:
    """Draws frames of one scene at one size and frame rate."""

    def __init__(self, scene: Scene, options: RasterOptions, *, fps: float | None = None) -> None:
        from ..backends.raster import RasterCanvas

        self.scene = scene
        self.options = options
        self.fps = fps
        self.size = options.size or (scene.width, scene.height)
        background = scene.background
        self.crt: Any = None
        if options.crt:
            from ..backends.crt import CRT_BACKGROUND, CrtLook

            background = CRT_BACKGROUND
            self.crt = CrtLook(self._crt_pixels)
        self._spare_rows: list[NDArray[np.uint8]] = []
        self._plan: list[int] = []
        self._place: dict[int, int] = {}
        self._made: dict[int, Any] = {}
        self._lines: dict[int, list[list[Any]]] = {}
        self.canvas = RasterCanvas(
            (scene.width, scene.height),
            self.size,
            background=background,
            tolerance_px=options.tolerance_px,
        )

    def _crt_pixels(self, index: int) -> NDArray[np.uint8]:
        from ..backends.crt import crt_frame

        self.canvas.invalidate()  # the look draws its glow over the whole buffer
        return self.canvas.render(crt_frame(self.frame(index)))

    def expect(self, indices: Sequence[int]) -> None:
        """The frames about to be asked for, in this order: :meth:`frame` makes them a
        batch at a time (a scene makes 16 frames in about the time of two)."""
        self._plan = list(indices)
        self._place = {j: k for k, j in enumerate(self._plan)}

    def frame(self, index: int) -> Any:
        made = self._made.get(index)
        if made is None:
            k = self._place.get(index)
            batch = [index] if k is None else self._plan[k : k + FRAME_BATCH]
            self._made = dict(zip(batch, self.scene.frames(batch, fps=self.fps), strict=True))
            made = self._made[index]
        return made

    def pixels(self, index: int) -> NDArray[np.uint8]:
        if self.crt is not None:
            px: NDArray[np.uint8] = self.crt.pixels(index)
            return px
        return self.canvas.render(self.frame(index), lines=self.polylines(index))

    def polylines(self, index: int) -> list[list[Any]]:
        """Frame ``index``'s layers' polylines, smoothed with the frames after it in its
        batch (up to :data:`SMOOTH_BATCH_POINTS` points) in one go
        (:func:`~inbetweener.backends.pen.layers_polylines`)."""
        from ..backends.pen import layers_polylines

        lines = self._lines.pop(index, None)
        if lines is not None:
            return lines
        self.frame(index)  # its batch made
        order = list(self._made)
        group: list[int] = []
        points = 0
        for j in order[order.index(index) :]:
            size = sum(len(layer.drawing) for layer in self._made[j].layers)
            if group and points + size > SMOOTH_BATCH_POINTS:
                break
            group.append(j)
            points += size
        layers = [layer for j in group for layer in self._made[j].layers]
        smoothed = layers_polylines(layers, tolerance=self.canvas.tolerance)
        self._lines, k = {}, 0
        for j in group:
            n = len(self._made[j].layers)
            self._lines[j] = smoothed[k : k + n]
            k += n
        return self._lines.pop(index)

    @property
    def drawn_rows(self) -> tuple[int, int] | None:
        """The rows the last frame drew on (the others are the background), or None when
        any row may differ (the CRT look glows and fades over the whole picture)."""
        return None if self.crt is not None else self.canvas.rows

    def png(self, index: int) -> bytes:
        return self.png_of_rows(self.png_rows(index))

    def png_rows(self, index: int) -> PngRows:
        """Frame ``index`` as filtered PNG rows (:func:`.png.png_rows`; only the rows it
        drew on are stored) in a buffer of their own, so that the next frame can be drawn
        while these are encoded by :meth:`png_of_rows`, which gives the buffer back for
        reuse (fresh buffers cost page faults)."""
        pixels = self.pixels(index)
        rows = self.drawn_rows
        spare = self._spare_rows.pop() if self._spare_rows else None
        return png_rows(pixels, rows=rows, out=spare)

    def png_of_rows(self, rows: PngRows) -> bytes:
        """The PNG file of rows from :meth:`png_rows` (any thread may call this)."""
        data = png_from_rows(rows, level=self.options.png_level)
        self._spare_rows.append(rows.storage)
        return data

    def svg(self, index: int) -> str:
        from ..backends.pen import fit_transform
        from ..backends.svg import frame_svg

        tr = fit_transform((self.scene.width, self.scene.height), self.size)
        return frame_svg(
            self.frame(index),
            size=self.size,
            transform=tr,
            background=self.scene.background,
            tolerance=self.options.tolerance_px,
        )
