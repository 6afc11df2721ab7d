"""Films through PyAV (it bundles FFmpeg): MP4 (H.264, yuv420p) and WebM (VP9).

Frames are streamed one at a time: nothing but the encoder's own buffers is held.
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path
from types import TracebackType
from typing import Any

import av
import numpy as np
from numpy.typing import NDArray

__all__ = ["VideoWriter", "even_size"]

CODECS = {".mp4": ("libx264", "yuv420p"), ".webm": ("libvpx-vp9", "yuv420p")}


def even_size(size: tuple[int, int]) -> tuple[int, int]:
    """yuv420p needs even width and height."""
    return size[0] + size[0] % 2, size[1] + size[1] % 2


class VideoWriter:
    """Write RGB(A) frames of a fixed size to ``path`` (MP4 or WebM, by its suffix)."""

    def __init__(
        self,
        path: Path,
        *,
        size: tuple[int, int],
        fps: float,
        suffix: str | None = None,
        crf: int | None = None,
    ) -> None:
        suffix = (suffix or path.suffix).lower()
        codec, pix_fmt = CODECS[suffix]
        self.size = even_size(size)
        fmt = "mp4" if suffix == ".mp4" else "webm"
        self.container: Any = av.open(str(path), mode="w", format=fmt)
        rate = Fraction(fps).limit_denominator(1001)
        stream: Any = self.container.add_stream(codec, rate=rate)
        stream.width, stream.height = self.size
        stream.pix_fmt = pix_fmt
        self.stream = stream
        if codec == "libx264":
            self.stream.options = {
                "crf": str(20 if crf is None else crf),
                "preset": "veryfast",
                "tune": "animation",
                "movflags": "+faststart",
            }
        else:
            self.stream.options = {
                "crf": str(32 if crf is None else crf),
                "b": "0",
                "deadline": "realtime",
                "cpu-used": "8",
                "row-mt": "1",
            }
        self.frames = 0

    def write(self, pixels: NDArray[np.uint8]) -> None:
        """Encode one (h, w, 3 or 4) uint8 frame."""
        h, w, channels = pixels.shape
        if (w, h) != self.size:
            padded = np.zeros((self.size[1], self.size[0], channels), dtype=np.uint8)
            padded[:h, :w] = pixels
            padded[h:, :w] = pixels[-1:]
            padded[:, w:] = padded[:, w - 1 : w]
            pixels = padded
        # RGBA goes in as it is: FFmpeg's converter drops alpha faster than a numpy copy.
        fmt = "rgba" if channels == 4 else "rgb24"
        frame = av.VideoFrame.from_ndarray(np.ascontiguousarray(pixels), format=fmt)
        for packet in self.stream.encode(frame):
            self.container.mux(packet)
        self.frames += 1

    def close(self) -> None:
        for packet in self.stream.encode():
            self.container.mux(packet)
        self.container.close()

    def __enter__(self) -> VideoWriter:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if kind is None:
            self.close()
        else:
            self.container.close()
