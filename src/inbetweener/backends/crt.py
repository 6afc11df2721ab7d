"""A CRT look for raster output: a glowing phosphor trace on a dark screen that fades.

The ALS-2000 drew its figures on a cathode-ray tube (SPEC section 5). Each frame is traced
in phosphor green with a soft glow; what came before fades over a few frames (persistence),
as if the tube were filmed. The persistence of frame j depends on frames j-1, j-2, …, so a
renderer that jumps to frame j first warms up on the few frames before it: the look stays a
pure function of the scene and the frame.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
import skia
from numpy.typing import NDArray

from ..frame import Frame, restyle

__all__ = ["CRT_BACKGROUND", "CrtLook"]

CRT_BACKGROUND = (0.015, 0.035, 0.025, 1.0)
PHOSPHOR = (0.45, 1.0, 0.55, 1.0)


def crt_frame(frame: Frame) -> Frame:
    """The same frame traced by the beam: phosphor lines, no fills."""
    return restyle(
        frame,
        lambda s: dataclasses.replace(s, color=PHOSPHOR, fill=None, width=max(s.width * 0.8, 1.2)),
    )


@dataclasses.dataclass
class CrtLook:
    """Adds glow and persistence to frames drawn by ``draw(frame_index) -> pixels``."""

    draw: Callable[[int], NDArray[np.uint8]]
    decay: float = 0.55
    warmup: int = 6
    glow_sigma: float = 3.0
    _prev: NDArray[np.uint8] | None = None
    _prev_index: int = -10

    def _glow(self, pixels: NDArray[np.uint8]) -> NDArray[np.uint8]:
        surface = skia.Surface(pixels)
        canvas = surface.getCanvas()
        image = skia.Image.fromarray(pixels.copy())
        paint = skia.Paint(
            ImageFilter=skia.ImageFilters.Blur(self.glow_sigma, self.glow_sigma),
            BlendMode=skia.BlendMode.kPlus,
        )
        canvas.drawImage(image, 0, 0, skia.SamplingOptions(), paint)
        surface.flushAndSubmit()
        return pixels

    def pixels(self, index: int) -> NDArray[np.uint8]:
        if index != self._prev_index + 1 or self._prev is None:
            self._prev = None
            for j in range(max(0, index - self.warmup), index):
                self._step(j)
        return self._step(index)

    def _step(self, index: int) -> NDArray[np.uint8]:
        current = self._glow(self.draw(index))
        if self._prev is not None:
            faded = (self._prev.astype(np.float32) * self.decay).astype(np.uint8)
            np.maximum(current, faded, out=current)
        self._prev = current.copy()
        self._prev_index = index
        return current
