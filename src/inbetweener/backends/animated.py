"""Animated GIF, APNG and WebP through Pillow."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from PIL import Image

__all__ = ["write_animation"]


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
    duration = max(1, round(1000.0 / fps))
    first, rest = images[0], images[1:]
    if kind == "gif":
        first.save(
            path,
            format="GIF",
            save_all=True,
            append_images=rest,
            duration=duration,
            loop=0,
            disposal=1,
            optimize=False,
        )
    elif kind == "apng":
        first.save(
            path,
            format="PNG",
            save_all=True,
            append_images=rest,
            duration=duration,
            loop=0,
            default_image=False,
        )
    elif kind == "webp":
        first.save(
            path,
            format="WEBP",
            save_all=True,
            append_images=rest,
            duration=duration,
            loop=0,
            lossless=False,
            quality=90,
            method=4,
        )
    else:
        raise ValueError(f"unknown animation kind {kind!r}")
    return len(images)
