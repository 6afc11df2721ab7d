"""Frames as pixels and as SVG text: one renderer per process, reusing its buffer."""

from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..scene import Scene

__all__ = ["FrameRenderer", "RasterOptions", "encode_png", "png_from_rows", "png_rows"]


@dataclass(frozen=True)
class RasterOptions:
    """Pictures in pixels: the size (default the scene's canvas), the curve tolerance in
    pixels, the CRT look, and the deflate level of PNG files (0-9; ISA-L has 0-3 and
    takes the nearest)."""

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
        self._spare_rows: list[NDArray[np.uint8]] = []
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

    def png_rows(self, index: int) -> NDArray[np.uint8]:
        """Frame ``index`` as filtered PNG rows (:func:`png_rows`) in a buffer of its own,
        so the next frame can be drawn while these are encoded by :meth:`png_of_rows`,
        which gives the buffer back for reuse (fresh 8 MB buffers cost page faults)."""
        pixels = self.pixels(index)
        spare = self._spare_rows.pop() if self._spare_rows else None
        return png_rows(pixels, out=spare)

    def png_of_rows(self, rows: NDArray[np.uint8]) -> bytes:
        """The PNG file of rows from :meth:`png_rows` (any thread may call this)."""
        data = png_from_rows(rows, 4, level=self.options.png_level)
        self._spare_rows.append(rows)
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


def png_rows(
    pixels: NDArray[np.uint8], *, out: NDArray[np.uint8] | None = None
) -> NDArray[np.uint8]:
    """The rows of a PNG image of an (h, w, c) buffer, each row filtered by PNG's "Up"
    filter (filter type 2: each byte minus the byte above it).

    Flat cartoon colours make most of every row equal to the row above, so the filtered rows
    are almost all zeros, which deflate shrinks at gigabytes a second. The rows are a copy
    (in ``out`` when it has their shape): the buffer they came from may be drawn into again.
    """
    h, w, c = pixels.shape
    flat = pixels.reshape(h, w * c)
    shape = (h, w * c + 1)
    rows = out if out is not None and out.shape == shape else np.empty(shape, dtype=np.uint8)
    rows[:, 0] = 2
    rows[0, 1:] = flat[0]  # the row above the first is zeros
    np.subtract(flat[1:], flat[:-1], out=rows[1:, 1:])
    return rows


def png_from_rows(rows: NDArray[np.uint8], channels: int, *, level: int = 1) -> bytes:
    """A PNG file (8 bits per channel; 3: RGB, 4: RGBA) of rows from :func:`png_rows`."""
    h, n = rows.shape
    header = struct.pack(">IIBBBBB", (n - 1) // channels, h, 8, _COLOUR_TYPE[channels], 0, 0, 0)
    return b"".join(
        (
            b"\x89PNG\r\n\x1a\n",
            _chunk(b"IHDR", header),
            _chunk(b"IDAT", _deflate(rows, level)),
            _chunk(b"IEND", b""),
        )
    )


def encode_png(pixels: NDArray[np.uint8], *, level: int = 1) -> bytes:
    """Lossless PNG bytes of an (h, w, 3 or 4) uint8 buffer, written as it is (RGB or RGBA).

    Rows are filtered with "Up" and deflated in one call: with ISA-L (the ``isal`` package)
    a 1080p cartoon frame takes about 2 ms, four times less than fpng and ten times less
    than zlib (see benchmarks/RESULTS.md); zlib is the fallback where ISA-L is absent.
    """
    return png_from_rows(png_rows(pixels), pixels.shape[2], level=level)


_COLOUR_TYPE = {3: 2, 4: 6}


def _chunk(kind: bytes, data: bytes) -> bytes:
    crc = zlib.crc32(data, zlib.crc32(kind))
    return b"".join((struct.pack(">I", len(data)), kind, data, struct.pack(">I", crc)))


def _deflate(rows: NDArray[np.uint8], level: int) -> bytes:
    """A zlib stream of ``rows``: ISA-L (levels 0-3) where installed, else zlib (0-9)."""
    try:
        from isal import isal_zlib
    except ImportError:  # pragma: no cover - isal has wheels for the usual platforms
        return zlib.compress(rows.data, level)
    return isal_zlib.compress(rows.data, min(level, 3))
