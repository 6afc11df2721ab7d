"""Frames as pixels and as SVG text: one renderer per process, reusing its buffer."""

from __future__ import annotations

import io
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..scene import Scene

__all__ = ["FrameRenderer", "RasterOptions", "encode_png"]


@dataclass(frozen=True)
class RasterOptions:
    """Pictures in pixels: the size (default the scene's canvas), the curve tolerance in
    pixels, the CRT look, and the zlib level of PNG files where fpng is absent."""

    size: tuple[int, int] | None = None
    tolerance_px: float = 0.2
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
            from ..backends.crt import CRT_BACKGROUND, CrtLook, crt_frame

            background = CRT_BACKGROUND
            self.crt = CrtLook(lambda j: self.canvas.render(crt_frame(self.frame(j))))
        self.canvas = RasterCanvas(
            (scene.width, scene.height),
            self.size,
            background=background,
            tolerance_px=options.tolerance_px,
        )

    def frame(self, index: int) -> Any:
        return self.scene.frame(index, fps=self.fps)

    def pixels(self, index: int) -> NDArray[np.uint8]:
        if self.crt is not None:
            px: NDArray[np.uint8] = self.crt.pixels(index)
            return px
        return self.canvas.render(self.frame(index))

    def png(self, index: int) -> bytes:
        return encode_png(self.pixels(index), level=self.options.png_level)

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


def encode_png(pixels: NDArray[np.uint8], *, level: int = 1) -> bytes:
    """Lossless PNG bytes of an RGBA buffer.

    fpng (where installed) writes a 1080p frame in about 8 ms, four times faster than zlib
    at its fastest level (see the README's benchmarks); Pillow is the fallback, with zlib's
    run-length strategy, which suits flat cartoon colours. The buffer is written as RGBA:
    dropping the alpha channel first would cost a strided copy as long as the encoding.
    """
    try:
        import fpng
    except ImportError:
        fpng = None
    if fpng is not None:
        data: bytes = fpng.from_ndarray(pixels)
        return data
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(pixels, mode="RGBA").save(
        buf, format="PNG", compress_level=level, compress_type=3
    )
    return buf.getvalue()
