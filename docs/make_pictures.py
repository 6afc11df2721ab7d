"""Makes the README's pictures from real output (run: python docs/make_pictures.py)."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image

from inbetweener import Drawing, type1
from inbetweener.backends.raster import RasterCanvas
from inbetweener.frame import Frame, Layer
from inbetweener.style import Style

ROOT = Path(__file__).parent.parent
OUT = ROOT / "docs" / "images"


def cli(*args: str) -> None:
    subprocess.run([sys.executable, "-m", "inbetweener", *args, "-q"], check=True, cwd=ROOT)


def rotation_strip() -> None:
    """A key and its copy turned 180°: Type I with no drawn paths (top: the keys' own
    similarity, turned evenly) against the plain linear blend (bottom), which collapses."""
    rows = []
    for i in range(12):
        a = 2 * math.pi * i / 12
        r = 40 * (1 + 0.35 * math.cos(2 * a))
        rows.append(
            (
                r * math.cos(a) + 55,
                r * math.sin(a) * 0.6,
                "start" if i == 0 else "end" if i == 11 else "smooth",
            )
        )
    key = Drawing.from_rows(rows, closed=[0])
    turned = key.with_points(-key.points)
    style = Style(width=3, color=(0.11, 0.2, 0.34, 1), fill=(0.66, 0.85, 0.86, 1))
    strips = []
    for frames in (
        type1(key, turned, tip=0, base=6, frames=6, turn=180.0),
        type1(key, turned, tip=0, base=6, frames=6, method="linear", turn=180.0),
    ):
        canvas = RasterCanvas((220, 220), (200, 200), background=(1, 1, 1, 1))
        tiles = []
        for f in frames:
            moved = f.with_points(f.points + 110)
            tiles.append(canvas.render(Frame(0, (Layer(moved, (style,)),)))[:, :, :3].copy())
        strips.append(np.concatenate(tiles, axis=1))
    Image.fromarray(np.concatenate(strips, axis=0)).save(OUT / "rotation.png", optimize=True)


def kinks_picture() -> None:
    """Pip's waving arm through the paper's generator (red), ``analog_smooth`` (blue) and
    the default ``analog_landed`` (black), overlaid and enlarged: ``analog`` turns at the
    elbow, a point marked smooth; ``analog_smooth`` shares the tangent but folds into the
    point within 2 px; ``analog_landed`` rounds it."""
    import dataclasses

    from inbetweener.scene import load_scene

    scene = load_scene(ROOT / "examples" / "wave.json")
    key = scene.drawings["up_left"]
    styles = scene.drawing_styles["up_left"]
    shifted = key.with_points(key.points - (359, 250))  # the elbow is point 53, at (374, 268)
    layers = tuple(
        Layer(
            shifted,
            tuple(
                dataclasses.replace(s, curve=curve, fill=None, width=0.25, color=colour)
                for s in styles
            ),
        )
        for curve, colour in (
            ("analog", (0.84, 0.16, 0.16, 1)),
            ("analog_smooth", (0.1, 0.3, 0.8, 1)),
            ("analog_landed", (0.0, 0.0, 0.0, 1)),
        )
    )
    canvas = RasterCanvas((24, 24), (420, 420), background=(1, 1, 1, 1))
    pixels = canvas.render(Frame(0, layers))[:, :, :3].copy()
    Image.fromarray(pixels).save(OUT / "kinks.png", optimize=True)


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    cli("render", "examples/walk.json", "-o", str(OUT / "walk.gif"), "--size", "480x270")
    cli("render", "examples/walk.json", "-o", str(OUT / "walk-frame.png"), "--frames", "20")
    cli("render", "examples/wave.json", "-o", str(OUT / "wave.gif"), "--size", "320x240")
    cli("render", "examples/glide.json", "-o", str(OUT / "glide.gif"), "--size", "320x240")
    cli("render", "examples/wave.json", "-o", str(OUT / "wave-contact.png"), "--sheet", "contact")
    cli("render", "examples/wave.json", "-o", str(OUT / "wave-onion.png"), "--sheet", "onion")
    cli("render", "examples/figure10.json", "-o", str(OUT / "figure10.png"), "--sheet", "contact")
    cli("render", "examples/generators.json", "-o", str(OUT / "generators.png"), "--frames", "1")
    cli("render", "examples/figure3.json", "-o", str(OUT / "figure3.gif"), "--size", "460x310")
    cli("render", "examples/figure3.json", "-o", str(OUT / "figure3.png"), "--frames", "13")
    cli("render", "examples/spirals.json", "-o", str(OUT / "spirals.png"), "--frames", "25")
    cli("render", "examples/obaq.json", "-o", str(OUT / "obaq.gif"), "--size", "320x240")
    cli(
        "render", "examples/rabbit_car.json", "-o", str(OUT / "rabbit_car.gif"), "--size", "320x240"
    )
    cli(
        "render",
        "examples/obaq.json",
        "-o",
        str(OUT / "obaq-crt.png"),
        "--frames",
        "26",
        "--crt",
        "--size",
        "320x240",
    )
    cli(
        "render",
        "examples/rabbit_car.json",
        "-o",
        str(OUT / "rabbit-crt.gif"),
        "--crt",
        "--size",
        "320x240",
    )
    cli("render", "examples/head_turn.json", "-o", str(OUT / "head_turn.gif"), "--size", "320x240")
    cli(
        "render",
        "examples/head_turn.json",
        "-o",
        str(OUT / "head_turn-wire.png"),
        "--frames",
        "41",
        "--size",
        "320x240",
    )
    rotation_strip()
    kinks_picture()
    for p in sorted(OUT.iterdir()):
        print(p.relative_to(ROOT), p.stat().st_size // 1024, "KB")


if __name__ == "__main__":
    main()
