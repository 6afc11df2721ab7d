"""Films through PyAV (it bundles FFmpeg): MP4 (H.264, yuv420p) and WebM (VP9).

Frames are streamed: nothing but the encoder's own buffers and a couple of frames in flight
is held, however long the film. The encoder runs on a thread of its own (FFmpeg lets go of
the interpreter while it encodes), so the next frame is drawn meanwhile.

A frame that says which rows it drew on (``rows``) is converted to YUV on those rows only:
the rest is the background, converted once. Its yuv420p frames go round: once x264 has
copied one in, it comes back to be drawn on again, only the rows of its last picture made
background again (the benchmark's 1080p frames: 2.9 to 1.6 ms of CPU each). Line art on a
flat ground is what x264's defaults do not expect, and its settings here are tuned for it
(see :data:`X264_LINE_ART`).
"""

from __future__ import annotations

import os
import queue
import threading
from fractions import Fraction
from pathlib import Path
from types import TracebackType
from typing import Any, NamedTuple

import av
import numpy as np
from av.video.reformatter import VideoReformatter
from numpy.typing import NDArray

from ..errors import OptionError

__all__ = [
    "CODECS",
    "X264_LINE_ART",
    "Codec",
    "VideoWriter",
    "check_crf",
    "even_size",
    "x264_crf",
]


class Codec(NamedTuple):
    """The FFmpeg encoder of a film's suffix, the pixel format it is given, and the largest
    constant rate factor it takes (x264 would clamp a larger one without a word)."""

    name: str
    pix_fmt: str
    crf_max: int


CODECS = {
    ".mp4": Codec("libx264", "yuv420p", 51),
    ".webm": Codec("libvpx-vp9", "yuv420p", 63),
}

# x264 for flat colours and line art, measured in benchmarks/bench_mp4.py (RESULTS.md):
# "ultrafast" analysis (one reference, no sub-pixel refinement, no intra partitions, no
# deblocking: a flat ground has nothing for them) with what makes such a film small put back
# on: B-frames, CABAC, the macroblock tree and a short lookahead; no adaptive quantisation
# and no psychovisual tuning (both spend bits on texture a cartoon does not have). At crf 34
# an SSIM of about 0.994 against the lossless frames and a film of the size "superfast" made
# at crf 32 (smaller than manim's), in about a fifth less of x264's CPU time (issue 22).
# Hairlines fade at crf 34 in a small film (a turning head's guide lines: SSIM 0.96 at
# 640x480), so the default steps down with the height (:func:`x264_crf`). Three B-frames
# always (b-adapt=0): on the benchmark's frames the same film as the fast adaptive choice,
# in 4-8% less of x264's CPU time (7 alternating rounds); on the bundled examples films
# within 6% of its size either way, the same SSIM. A lookahead of 8 frames rather than 10:
# x264 12-18% less CPU on the benchmark's shot at 120, 240 and 360 frames (films 0.95-0.97
# of the size, SSIM within 0.0002), the bundled examples' films within 2% of their size and
# 0.001 of their SSIM at their own sizes and at 1080 rows (6 alternating rounds, RESULTS.md).
X264_PRESET = "ultrafast"
X264_LINE_ART = "mbtree=1:rc-lookahead=8:aq-mode=0:psy=0:bframes=3:b-adapt=0:cabac=1"
X264_CRF = 34
# Lines keep their width in pixels, so a smaller film is more of its edges: the default
# steps down to X264_CRF_SMALL at 480 rows (see :func:`x264_crf`).
X264_CRF_SMALL = 28
VP9_CRF = 32
# Rows of background converted on each side of the drawn rows, twice over: wider than the
# reach of the chroma filter, so converting only those rows gives the very YUV of the whole
# frame (a test checks).
_MARGIN = 8
_BLOCK_STEP = 32


def x264_crf(height: int) -> int:
    """The default constant rate factor of an H.264 film ``height`` rows tall: X264_CRF at
    1080 rows and more, X264_CRF_SMALL at 480 and fewer, linear between. Measured on the
    bundled examples (SSIM min against the lossless frames, every 4th frame): at crf 34 the
    turning head's hairlines gave 0.986 at 1440x1080, 0.982 at 960x720 and 0.962 at 640x480;
    at this default 0.986, 0.987 (crf 30) and 0.987 (crf 28), walk 0.989-0.990, for films
    of 100-300 KiB."""
    share = min(max((height - 480) / 600, 0.0), 1.0)
    return round(X264_CRF_SMALL + share * (X264_CRF - X264_CRF_SMALL))


def check_crf(suffix: str, crf: int | None) -> None:
    """Refuse a constant rate factor the film's encoder does not take."""
    codec = CODECS[suffix.lower()]
    if crf is not None and not 0 <= crf <= codec.crf_max:
        raise OptionError(
            f"--crf: {suffix[1:].upper()} films ({codec.name}) take 0 to {codec.crf_max}, got {crf}"
        )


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
        codec = CODECS[suffix]
        check_crf(suffix, crf)
        self.size = even_size(size)
        fmt = "mp4" if suffix == ".mp4" else "webm"
        self.container: Any = av.open(str(path), mode="w", format=fmt)
        rate = Fraction(fps).limit_denominator(1001)
        stream: Any = self.container.add_stream(codec.name, rate=rate)
        stream.width, stream.height = self.size
        stream.pix_fmt = codec.pix_fmt
        # Frame threads, as the ffmpeg command has them (PyAV asks for slices by default),
        # as many as cores: x264's own choice (1.5 a core) competes with the drawing thread
        # (measured: 8% less time with 2 than with 3 on 2 cores).
        stream.codec_context.thread_type = "AUTO"
        stream.codec_context.thread_count = os.cpu_count() or 1
        self.stream = stream
        if codec.name == "libx264":
            self.stream.options = {
                "crf": str(x264_crf(self.size[1]) if crf is None else crf),
                "preset": X264_PRESET,
                "x264-params": X264_LINE_ART,
                "movflags": "+faststart",
            }
        else:
            self.stream.options = {
                "crf": str(VP9_CRF if crf is None else crf),
                "b": "0",
                "deadline": "realtime",
                "cpu-used": "8",
                "row-mt": "1",
            }
        self.frames = 0
        self._bands = VideoReformatter()
        self._background: tuple[bytes, list[NDArray[np.uint8]]] | None = None
        self._block_rows = 0
        self._source: Any = None
        # yuv420p frames the encoder is done with, for :meth:`yuv` to fill again (a fresh
        # 3 MB frame is a page fault a page), and by id each such frame with the background
        # and the rows it last drew on (held, so that an id is never another frame's).
        self._spare: queue.SimpleQueue[Any] = queue.SimpleQueue()
        # x264 copies a picture in before its encode call returns (libvpx is not relied on).
        self._reuse = codec.name == "libx264"
        self._marks: dict[int, tuple[Any, bytes, int, int]] = {}
        # Frames waiting for the encoder thread; bounded, so memory stays flat.
        self._queue: queue.Queue[Any] = queue.Queue(maxsize=2)
        self._failed: BaseException | None = None
        self._stop = False
        self._thread = threading.Thread(target=self._encode, name="inbetweener-encode")
        self._thread.daemon = True
        self._thread.start()

    def write(self, pixels: NDArray[np.uint8], *, rows: tuple[int, int] | None = None) -> None:
        """Encode one (h, w, 3 or 4) uint8 frame. ``rows`` (top, bottom): every row outside
        them is one and the same background row (default: any row may differ)."""
        h, w, channels = pixels.shape
        if (w, h) != self.size:
            padded = np.zeros((self.size[1], self.size[0], channels), dtype=np.uint8)
            padded[:h, :w] = pixels
            padded[h:, :w] = pixels[-1:]
            padded[:, w:] = padded[:, w - 1 : w]
            pixels, rows = padded, None
        if rows is None:
            # RGBA goes in as it is: FFmpeg's converter drops alpha faster than a numpy copy.
            fmt = "rgba" if channels == 4 else "rgb24"
            frame = av.VideoFrame.from_ndarray(np.ascontiguousarray(pixels), format=fmt)
            self._put((frame, False))
        else:
            frame = self.yuv(pixels, rows=rows)
            self._put((frame, id(frame) in self._marks))
        self.frames += 1

    def yuv(self, pixels: NDArray[np.uint8], *, rows: tuple[int, int]) -> Any:
        """The yuv420p frame of ``pixels`` (of the film's size), converting only the drawn
        rows (and a margin): the other rows are the background's, converted once. The very
        frame FFmpeg's converter makes of the whole picture."""
        fmt = "rgba" if pixels.shape[2] == 4 else "rgb24"
        h = pixels.shape[0]
        top, bottom = rows
        if top > 0:
            key, background = self._background_planes(pixels[0], fmt)
        elif bottom < h:
            key, background = self._background_planes(pixels[h - 1], fmt)
        else:  # every row was drawn on
            return av.VideoFrame.from_ndarray(np.ascontiguousarray(pixels), format=fmt)
        # Rows [lo, hi) are replaced; they are converted as inner rows of a taller block
        # (swscale rounds a block's edge rows of chroma differently).
        lo, hi = max(0, top - _MARGIN) & ~1, min(h, (bottom + _MARGIN + 1) & ~1)
        if bottom <= top:
            lo = hi = 0
        frame = self._frame_for(key, background, lo, hi)
        if hi > lo:
            clo, chi = self._block(lo, hi, h)
            source = self._source_block(chi - clo, fmt)
            _packed_array(source.planes[0], pixels.shape[2])[:] = pixels[clo:chi]
            band = self._bands.reformat(source, format="yuv420p", threads=1)
            for k, out in enumerate(_planes(frame)):
                sub = 1 if k == 0 else 2
                inner = _plane_array(band.planes[k])[(lo - clo) // sub : (hi - clo) // sub]
                out[lo // sub : hi // sub] = inner
        return frame

    def _block(self, lo: int, hi: int, h: int) -> tuple[int, int]:
        """The rows converted to give rows [lo, hi): a margin more on each side, in a block
        whose height changes seldom (swscale sets itself up again, about 1 ms, for every new
        size), inside the frame and starting on an even row."""
        need = hi - lo + 2 * _MARGIN
        if need > self._block_rows:
            self._block_rows = -(-need // _BLOCK_STEP) * _BLOCK_STEP
        rows = min(self._block_rows, h)
        start = min(max(0, lo - _MARGIN), h - rows) & ~1
        return start, start + rows

    def _source_block(self, rows: int, fmt: str) -> Any:
        """The frame the drawn rows are copied into for converting, kept while its size
        and format hold (a fresh one is a page fault a page)."""
        block = self._source
        if block is None or block.height != rows or block.format.name != fmt:
            block = self._source = av.VideoFrame(self.size[0], rows, fmt)
        return block

    def _frame_for(self, key: bytes, background: list[NDArray[np.uint8]], lo: int, hi: int) -> Any:
        """A yuv420p frame that is the background outside rows [lo, hi): one the encoder
        has given back (only the rows its last picture drew on made background again), or
        a new one."""
        try:
            frame = self._spare.get_nowait()
        except queue.Empty:
            frame, marks = av.VideoFrame(self.size[0], self.size[1], "yuv420p"), None
        else:
            frame.pts = None  # the encoder numbered it: numbered afresh
            marks = self._marks[id(frame)]
        planes = _planes(frame)
        if marks is None or marks[1] != key:
            for out, bg in zip(planes, background, strict=True):
                out[:] = bg
        else:
            for k, (out, bg) in enumerate(zip(planes, background, strict=True)):
                sub = 1 if k == 0 else 2
                dlo, dhi = marks[2] // sub, marks[3] // sub
                out[dlo:dhi] = bg[dlo:dhi]
        if self._reuse:  # (frames that are not given back are not kept track of)
            self._marks[id(frame)] = (frame, key, lo, hi)
        return frame

    def _background_planes(
        self, row: NDArray[np.uint8], fmt: str
    ) -> tuple[bytes, list[NDArray[np.uint8]]]:
        """The Y, U and V planes of a frame all of background ``row``, made once."""
        key = row.tobytes()
        if self._background is None or self._background[0] != key:
            h = self.size[1]
            whole = np.ascontiguousarray(np.broadcast_to(row, (h, *row.shape)))
            source = av.VideoFrame.from_ndarray(whole, format=fmt)
            yuv = VideoReformatter().reformat(source, format="yuv420p", threads=1)
            self._background = (key, [_plane_array(p).copy() for p in yuv.planes])
        return self._background

    def _put(self, frame: Any) -> None:
        while True:
            if self._failed is not None:
                raise self._failed
            try:
                self._queue.put(frame, timeout=0.1)
                return
            except queue.Full:
                continue

    def _encode(self) -> None:
        """The encoder thread: frames from the queue until None, then the encoder's tail."""
        try:
            while (item := self._queue.get()) is not None:
                frame, reusable = item
                if not self._stop:
                    for packet in self.stream.encode(frame):
                        self.container.mux(packet)
                if reusable:  # x264 has copied it in: it can be drawn on again
                    self._spare.put(frame)
            if not self._stop:
                for packet in self.stream.encode():
                    self.container.mux(packet)
        except BaseException as exc:  # handed to the writing thread
            self._failed = exc
            while self._queue.get() is not None:  # until the writer closes or abandons
                pass

    def close(self) -> None:
        """Encode what is left and finish the file."""
        self._put(None)
        self._thread.join()
        self.container.close()
        if self._failed is not None:
            raise self._failed

    def abandon(self) -> None:
        """Stop without finishing the film (after an error or an interruption)."""
        self._stop = True
        if self._thread.is_alive():
            self._queue.put(None)  # the thread is taking frames off: there will be room
            self._thread.join()
        self.container.close()

    def __enter__(self) -> VideoWriter:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if kind is None:
            self.close()
        else:
            self.abandon()


def _planes(frame: Any) -> list[NDArray[np.uint8]]:
    return [_plane_array(p) for p in frame.planes]


def _packed_array(plane: Any, channels: int) -> NDArray[np.uint8]:
    """A writable (height, width, channels) view of a packed RGB(A) frame's plane."""
    full = np.frombuffer(plane, dtype=np.uint8).reshape(plane.height, plane.line_size)
    return full[:, : plane.width * channels].reshape(plane.height, plane.width, channels)


def _plane_array(plane: Any) -> NDArray[np.uint8]:
    """A writable (height, width) view of a frame plane (without its line padding)."""
    full = np.frombuffer(plane, dtype=np.uint8).reshape(plane.height, plane.line_size)
    return full[:, : plane.width]
