"""Lossless PNG files of frames, fast: rows filtered by "Up", deflated by ISA-L.

A cartoon frame is mostly flat colour, so PNG's "Up" filter (each byte minus the byte
above it) turns nearly all of it into zeros, which ISA-L's deflate (the ``isal`` package)
shrinks at gigabytes a second: about 1 ms a 1080p frame, against 8-12 ms for fpng and 17 ms
for zlib at its fastest level (benchmarks/RESULTS.md). zlib is the fallback where ISA-L is
absent. Rows a frame did not draw on are the background: they are not even filtered, and
their compressed form is made once per width.
"""

from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["PngRows", "encode_png", "png_from_rows", "png_rows"]


@dataclass(frozen=True)
class PngRows:
    """A frame's PNG rows, each filtered by PNG's "Up" filter (filter type 2: every byte
    minus the byte above it), of which only those that can differ are stored.

    ``band`` holds rows ``first`` … ``first + len(band) - 1``. Every row before ``first``
    is the raw ``background`` row (filtered: the first as it is, then zeros) and every row
    after the band is the background again (filtered: zeros). ``storage`` is the buffer
    ``band`` lives in, for reuse.
    """

    band: NDArray[np.uint8]
    first: int
    height: int
    channels: int
    background: bytes
    storage: NDArray[np.uint8]


def png_rows(
    pixels: NDArray[np.uint8],
    *,
    rows: tuple[int, int] | None = None,
    out: NDArray[np.uint8] | None = None,
) -> PngRows:
    """The filtered rows of an (h, w, c) buffer whose rows outside ``rows`` (top, bottom)
    all hold the background (default: any row may differ).

    Flat cartoon colours make most of every row equal to the row above, so the filtered rows
    are almost all zeros, which deflate shrinks at gigabytes a second. The band is a copy (in
    ``out`` when it is an (h, w·c + 1) buffer): the pixels may be drawn over again at once.
    """
    h, w, c = pixels.shape
    flat = pixels.reshape(h, w * c)
    top, bottom = (0, h) if rows is None else rows
    if bottom <= top:  # nothing drawn: every row is the background
        lo = hi = h
    else:
        # The row below the band differs from the band's last row, so it is in the band.
        lo, hi = top, min(h, bottom + 1)
    shape = (h, w * c + 1)
    storage = out if out is not None and out.shape == shape else np.empty(shape, dtype=np.uint8)
    band = storage[: hi - lo]
    band[:, 0] = 2
    if lo == 0 and hi > 0:
        band[0, 1:] = flat[0]  # the row above the first is zeros
        np.subtract(flat[1:hi], flat[: hi - 1], out=band[1:, 1:])
    elif hi > lo:
        np.subtract(flat[lo:hi], flat[lo - 1 : hi - 1], out=band[:, 1:])
    background = flat[0].tobytes() if lo > 0 else b""
    return PngRows(band, lo, h, c, background, storage)


def png_from_rows(rows: PngRows, *, level: int = 1) -> bytes:
    """A PNG file (8 bits per channel; 3 channels: RGB, 4: RGBA) of :func:`png_rows`."""
    width = (rows.band.shape[1] - 1) // rows.channels
    header = struct.pack(">IIBBBBB", width, rows.height, 8, _COLOUR_TYPE[rows.channels], 0, 0, 0)
    return b"".join(
        (
            b"\x89PNG\r\n\x1a\n",
            _chunk(b"IHDR", header),
            _chunk(b"IDAT", _zlib_stream(rows, level)),
            _chunk(b"IEND", b""),
        )
    )


def encode_png(pixels: NDArray[np.uint8], *, level: int = 1) -> bytes:
    """Lossless PNG bytes of an (h, w, 3 or 4) uint8 buffer, written as it is (RGB or RGBA).

    Rows are filtered with "Up" and deflated by ISA-L (the ``isal`` package): a 1080p
    cartoon frame takes about 1 ms, a tenth of fpng's time and a twentieth of zlib's
    (see benchmarks/RESULTS.md); zlib is the fallback where ISA-L is absent.
    """
    return png_from_rows(png_rows(pixels), level=level)


_COLOUR_TYPE = {3: 2, 4: 6}
_ADLER_BASE = 65521
_SYNC_END = b"\x03\x00"  # a final, empty block with fixed codes: the stream's end


def _chunk(kind: bytes, data: bytes) -> bytes:
    crc = zlib.crc32(data, zlib.crc32(kind))
    return b"".join((struct.pack(">I", len(data)), kind, data, struct.pack(">I", crc)))


def _deflater() -> Any:
    """ISA-L's zlib module where installed (levels 0-3), else zlib's."""
    try:
        from isal import isal_zlib
    except ImportError:  # pragma: no cover - isal has wheels for the usual platforms
        return zlib
    return isal_zlib


def _zlib_stream(rows: PngRows, level: int) -> bytes:
    """The zlib stream of all the rows. The band is deflated; the background rows around it
    are raw deflate pieces made once per width (a deflate stream may be cut into pieces
    that each end on a byte, as a sync flush leaves them) and their Adler-32 sums are
    combined arithmetically, so background rows cost nothing per frame."""
    z = _deflater()
    level = min(level, 3) if z is not zlib else level
    band = rows.band
    after = rows.height - rows.first - len(band)
    if rows.first == 0 and after == 0:
        data: bytes = z.compress(band.data, level)
        return data
    width = band.shape[1]
    parts: list[bytes] = [b"\x78\x01"]
    adler = 1

    def add(piece: tuple[bytes, int, int]) -> None:
        nonlocal adler
        parts.append(piece[0])
        adler = _adler32_combine(adler, piece[1], piece[2])

    if rows.first > 0:
        add(_piece(z, level, b"\x02" + rows.background))
        for piece in _blank_rows(z, level, width, rows.first - 1):
            add(piece)
    if len(band):
        c = z.compressobj(level, zlib.DEFLATED, -15)
        add((c.compress(band.data) + c.flush(zlib.Z_SYNC_FLUSH), z.adler32(band.data), band.size))
    for piece in _blank_rows(z, level, width, after):
        add(piece)
    parts += [_SYNC_END, struct.pack(">I", adler)]
    return b"".join(parts)


_PIECES: dict[tuple[Any, int, bytes], tuple[bytes, int, int]] = {}
_BLANKS: dict[tuple[Any, int, int, int], tuple[bytes, int, int]] = {}


def _piece(z: Any, level: int, data: bytes) -> tuple[bytes, int, int]:
    """Raw deflate of ``data`` ending on a byte, its Adler-32 and its length (cached)."""
    key = (z, level, data)
    piece = _PIECES.get(key)
    if piece is None:
        if len(_PIECES) > 16:
            _PIECES.clear()
        c = z.compressobj(level, zlib.DEFLATED, -15)
        piece = (c.compress(data) + c.flush(zlib.Z_SYNC_FLUSH), z.adler32(data), len(data))
        _PIECES[key] = piece
    return piece


def _blank_rows(z: Any, level: int, width: int, count: int) -> list[tuple[bytes, int, int]]:
    """``count`` filtered background rows (filter byte 2, then zeros), as pieces of 2**k
    rows each made once."""
    out = []
    k = 0
    while count:
        if count & 1:
            key = (z, level, width, k)
            piece = _BLANKS.get(key)
            if piece is None:
                blank = np.zeros((1 << k, width), dtype=np.uint8)
                blank[:, 0] = 2
                c = z.compressobj(level, zlib.DEFLATED, -15)
                data = blank.data
                piece = (c.compress(data) + c.flush(zlib.Z_SYNC_FLUSH), z.adler32(data), blank.size)
                _BLANKS[key] = piece
            out.append(piece)
        count >>= 1
        k += 1
    return out


def _adler32_combine(first: int, second: int, length: int) -> int:
    """The Adler-32 of two pieces of data one after the other (zlib's adler32_combine)."""
    rem = length % _ADLER_BASE
    s1 = first & 0xFFFF
    s2 = rem * s1 % _ADLER_BASE
    s1 = (s1 + (second & 0xFFFF) + _ADLER_BASE - 1) % _ADLER_BASE
    s2 = (s2 + (first >> 16) + (second >> 16) + _ADLER_BASE - rem) % _ADLER_BASE
    return s1 | (s2 << 16)
