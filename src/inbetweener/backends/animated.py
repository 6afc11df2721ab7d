"""Animated GIF, APNG and WebP through Pillow.

Frame delays are whole units (GIF: hundredths of a second; APNG and WebP as Pillow writes
them: milliseconds), so each frame's delay carries the rounding of the one before: frame k
ends at round(k / fps) units, and the film lasts what it should within one unit (24 fps in
a GIF: 40, 40, 50, 40, … ms, 2.00 s for 48 frames). Players show GIF delays under 2
hundredths as 0.1 s, so a GIF is refused above 50 frames a second.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from PIL import Image

from ..errors import OptionError

__all__ = ["GIF_MAX_FPS", "check_rate", "delays", "write_animation"]

GIF_MAX_FPS = 50.0  # a delay of 2 hundredths of a second, the least players honour
# The longest delay each format stores, in ms: GIF 16 bits of hundredths, APNG (as Pillow
# writes it) 16 bits of milliseconds, WebP 24 bits of milliseconds. One unit is kept for
# the carried remainder.
_LONGEST_MS = {"gif": 65534 * 10, "apng": 65534, "webp": (1 << 24) - 2}
# What each kind's file is saved with, beyond every animation's frames, delays and loop.
_SAVE: dict[str, dict[str, Any]] = {
    "gif": {"format": "GIF", "disposal": 1, "optimize": False},
    "apng": {"format": "PNG", "default_image": False},
    "webp": {"format": "WEBP", "lossless": False, "quality": 90, "method": 4},
}


def check_rate(path: Path, fps: float, *, kind: str) -> None:
    """Refuse a rate the animation's format cannot show (a GIF above 50 frames a second, or
    a frame longer than the format's longest delay)."""
    longest = _LONGEST_MS.get(kind)
    if longest is not None and 1000.0 / fps > longest:
        raise OptionError(
            f"{path}: at {fps:g} fps a frame lasts {1 / fps:,.6g} s; a frame of a .{kind} "
            f"lasts at most {longest / 1000:,.6g} s: choose --fps {1000 / longest:.3g} or more"
        )
    if kind == "gif" and fps > GIF_MAX_FPS:
        raise OptionError(
            f"{path}: a GIF shows at most {GIF_MAX_FPS:g} frames a second (players slow "
            f"shorter delays to 0.1 s), not {fps:g}: choose --fps {GIF_MAX_FPS:g} or less, "
            "or .apng, .webp or a film"
        )


def delays(count: int, fps: float, *, unit_ms: int) -> list[int]:
    """Each of ``count`` frames' delay in ms, whole ``unit_ms``, carrying the remainder:
    frame k ends at round(k / fps) units, so the total is exact to one unit."""
    per_unit = 1000.0 / (fps * unit_ms)
    ends = [round(k * per_unit) for k in range(count + 1)]
    return [max(1, b - a) * unit_ms for a, b in itertools.pairwise(ends)]


def write_animation(
    path: Path, frames: Iterable[NDArray[np.uint8]], *, fps: float, kind: str
) -> int:
    """Write all ``frames`` as one looping animation of ``kind`` (gif, apng, webp).

    Pillow needs every frame at once, so frames are kept as compact palette or RGB images.
    Returns the number of frames written.
    """
    images: list[Image.Image] = []
    for pixels in frames:
        rgb = Image.fromarray(np.ascontiguousarray(pixels[:, :, :3]))
        if kind == "gif":
            rgb = rgb.quantize(
                colors=255, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE
            )
        images.append(rgb)
    if not images:
        raise ValueError("no frames to write")
    check_rate(path, fps, kind=kind)
    duration = delays(len(images), fps, unit_ms=10 if kind == "gif" else 1)
    first, rest = images[0], images[1:]
    own = _SAVE.get(kind)
    if own is None:
        raise ValueError(f"unknown animation kind {kind!r}")
    first.save(path, save_all=True, append_images=rest, duration=duration, loop=0, **own)
    return len(images)
