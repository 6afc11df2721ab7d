"""An imported drawing renders like its source: skia's SVG renderer against our raster."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray

from inbetweener import import_svg
from inbetweener.backends.raster import RasterCanvas
from inbetweener.frame import Frame, Layer

SVG_DIR = Path(__file__).parent / "svg"


def reference_raster(path: Path, size: tuple[int, int]) -> NDArray[np.uint8]:
    """The file drawn by a real SVG renderer (skia's SVG module), on white."""
    import skia

    dom = skia.SVGDOM.MakeFromStream(skia.Stream.MakeFromFile(str(path)))
    dom.setContainerSize(skia.Size(*size))
    pixels = np.zeros((size[1], size[0], 4), dtype=np.uint8)
    surface = skia.Surface(pixels)
    canvas = surface.getCanvas()
    canvas.clear(skia.ColorWHITE)
    dom.render(canvas)
    surface.flushAndSubmit()
    return pixels.copy()


@pytest.mark.parametrize(
    "name",
    ["lines", "beziers", "arcs", "rects", "use", "fills", "keys"],
)
def test_import_renders_like_the_svg(name: str, tmp_path: Path) -> None:
    path = SVG_DIR / f"{name}.svg"
    imp = import_svg(path, tolerance=0.25)
    size = (round(imp.canvas[0]), round(imp.canvas[1]))
    theirs = reference_raster(path, size)
    # a first rectangle filling the canvas is the paper, not a shape (issue 19)
    canvas = RasterCanvas(imp.canvas, size, background=imp.background or (1.0, 1.0, 1.0, 1.0))
    layers = tuple(Layer(d, imp.styles[n]) for n, d in imp.drawings.items())
    ours = canvas.render(Frame(0, layers)).copy()
    diff = np.abs(theirs[..., :3].astype(np.int64) - ours[..., :3].astype(np.int64))
    rms = float(np.sqrt((diff.astype(np.float64) ** 2).mean()))
    differing = float((diff.max(axis=2) > 64).mean())
    if rms > 8.0 or differing > 0.005:
        from PIL import Image

        Image.fromarray(np.concatenate([theirs, ours], axis=1)).save(tmp_path / f"{name}.png")
    assert rms <= 8.0, f"RMS {rms:.2f} (pictures in {tmp_path})"
    assert differing <= 0.005, f"{differing:.2%} of pixels differ (pictures in {tmp_path})"
