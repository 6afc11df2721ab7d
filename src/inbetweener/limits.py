"""The project's bounds on what one input may ask for, shared by every floor.

Each is checked where the input enters, before any work, and a refusal says what the input
would cost. Plain numbers: importing this module costs nothing.
"""

from __future__ import annotations

__all__ = [
    "H264_MAX_MACROBLOCKS",
    "MAX_ALIGN_AUTO_STROKES",
    "MAX_ANIMATION_BYTES",
    "MAX_FRAME_PIXELS",
    "MAX_INBETWEEN_BYTES",
    "MAX_SCENE_FRAMES",
    "MAX_SIDE",
    "MAX_SVG_LAYERS",
    "MAX_SVG_PATH_TOKENS",
    "MAX_SVG_SHAPES",
    "VP9_MAX_PIXELS",
    "describe_bytes",
]

# Frames of a scene at any rate, and the last frame --frames may name: one bound for both,
# so every frame of an allowed scene can be rendered (about 9.6 days at 12 fps).
MAX_SCENE_FRAMES = 10_000_000
# A raster frame: the renderer keeps a few RGBA copies of it (4 bytes a pixel).
MAX_SIDE = 8192
MAX_FRAME_PIXELS = MAX_SIDE * MAX_SIDE  # 256 MiB of RGBA
# H.264's largest level (6.2) allows 139,264 macroblocks of 16x16 a frame (8192x4352).
H264_MAX_MACROBLOCKS = 139_264
# libvpx's VP9 encoder needs about 100 bytes a pixel: 4096x4096 is about 1.8 GB.
VP9_MAX_PIXELS = 4096 * 4096
# The points one call of the Python API's inbetween() returns at once (complex, 16 bytes a
# point a frame): more is asked for a few positions at a time, with ``at``.
MAX_INBETWEEN_BYTES = 2 << 30
# GIF, APNG and WebP keep every frame until the file is written (Pillow).
MAX_ANIMATION_BYTES = 2 << 30
# align(auto=True) measures every stroke of one key against every stroke of the other, in
# every order (a loop: 96 orders of its 48 points), for each of some 100 turns tried: the
# work grows with the product of the stroke counts (50 loops against 50: about 8 s on a
# quiet machine, 100 against 100 four times that). Keys whose strokes correspond by index
# align without auto, in time linear in their points.
MAX_ALIGN_AUTO_STROKES = 50

# SVG files, counted on the raw XML before svgelements parses them (it reads some 20,000
# path tokens, or 1,000 shapes, a second on a busy machine; Openclipart's files have
# 35,000 tokens and 730 elements at the 99th percentile), <use> copies included.
MAX_SVG_PATH_TOKENS = 250_000  # commands and numbers in path data and points
MAX_SVG_SHAPES = 20_000
MAX_SVG_LAYERS = 500  # Inkscape layers: each becomes a drawing, a key or a scene layer


def describe_bytes(n: float) -> str:
    """``n`` bytes for people: 1.0 GiB, 300 MiB, 12 kB."""
    for unit, size in (("TiB", 1 << 40), ("GiB", 1 << 30), ("MiB", 1 << 20), ("kB", 1 << 10)):
        if n >= size:
            return f"{n / size:.1f} {unit}"
    return f"{int(n)} bytes"
