"""Antialiased raster frames through skia-python (the film's and PNGs' pixels)."""

from __future__ import annotations

from typing import Any

import numpy as np
import skia
from numpy.typing import NDArray

from ..frame import Frame
from ..style import Style
from .pen import BasePen, Mark, Transform, draw_frame, fit_transform

__all__ = ["RasterCanvas", "SkiaPen"]

FloatArray = NDArray[np.float64]


def _colour(rgba: tuple[float, float, float, float], alpha: float = 1.0) -> Any:
    r, g, b, a = rgba
    return skia.Color4f(r, g, b, a * alpha)


class SkiaPen(BasePen):
    """Draws strokes (and fills of closed strokes) onto a skia canvas, in pixels."""

    def __init__(self, canvas: Any) -> None:
        self.canvas = canvas
        self.style = Style()
        self._path = skia.Path()

    def begin(self, style: Style) -> None:
        self.style = style

    def polyline(self, points: FloatArray, closed: bool) -> None:
        path = skia.Path()
        path.addPoly([skia.Point(x, y) for x, y in points.tolist()], closed)
        self._draw(path, closed)

    def move_to(self, x: float, y: float) -> None:
        self._path = skia.Path()
        self._path.moveTo(x, y)

    def line_to(self, x: float, y: float) -> None:
        self._path.lineTo(x, y)

    def curve_to(
        self, c1: tuple[float, float], c2: tuple[float, float], p: tuple[float, float]
    ) -> None:
        self._path.cubicTo(*c1, *c2, *p)

    def close_path(self) -> None:
        self._path.close()
        self._draw(self._path, True)

    def end_path(self) -> None:
        self._draw(self._path, False)

    def _draw(self, path: Any, closed: bool) -> None:
        style = self.style
        if closed and style.fill is not None:
            fill = skia.Paint(
                AntiAlias=True,
                Style=skia.Paint.kFill_Style,
                Color4f=_colour(style.fill),
            )
            self.canvas.drawPath(path, fill)
        if style.width > 0:
            ink = skia.Paint(
                AntiAlias=True,
                Style=skia.Paint.kStroke_Style,
                StrokeWidth=style.width,
                StrokeCap=skia.Paint.kRound_Cap,
                StrokeJoin=skia.Paint.kRound_Join,
                Color4f=_colour(style.color),
            )
            self.canvas.drawPath(path, ink)

    def push_clip(self, x0: float, y0: float, x1: float, y1: float) -> None:
        self.canvas.save()
        self.canvas.clipRect(skia.Rect.MakeLTRB(x0, y0, x1, y1), doAntiAlias=True)

    def pop_clip(self) -> None:
        self.canvas.restore()

    def mark(self, x: float, y: float, kind: int, mark: Mark) -> None:
        r = mark.radius
        paint = skia.Paint(AntiAlias=True, Color4f=_colour(mark.color))
        if kind == 2:  # corners are squares, as break points
            self.canvas.drawRect(skia.Rect.MakeXYWH(x - r, y - r, 2 * r, 2 * r), paint)
        else:
            hollow = kind == 1
            paint.setStyle(skia.Paint.kStroke_Style if hollow else skia.Paint.kFill_Style)
            paint.setStrokeWidth(mark.line_width)
            self.canvas.drawCircle(x, y, r, paint)

    def push_group(self, opacity: float) -> None:
        self.canvas.saveLayerAlpha(None, max(0, min(255, round(opacity * 255))))

    def pop_group(self) -> None:
        self.canvas.restore()


class RasterCanvas:
    """A reusable RGBA pixel buffer of the output size that frames are drawn into."""

    def __init__(
        self,
        scene_size: tuple[float, float],
        size: tuple[int, int],
        *,
        background: tuple[float, float, float, float],
        tolerance_px: float = 0.2,
    ) -> None:
        self.width, self.height = size
        self.pixels = np.zeros((self.height, self.width, 4), dtype=np.uint8)
        self.surface = skia.Surface(self.pixels)
        self.transform: Transform = fit_transform(scene_size, (self.width, self.height))
        self.background = background
        self.tolerance_px = tolerance_px

    def clear(self) -> Any:
        canvas = self.surface.getCanvas()
        canvas.clear(_colour(self.background))
        return canvas

    def render(self, frame: Frame) -> NDArray[np.uint8]:
        """Draw ``frame``; returns the (h, w, 4) RGBA buffer (reused by the next call)."""
        canvas = self.clear()
        draw_frame(frame, SkiaPen(canvas), tolerance=self.tolerance_px, transform=self.transform)
        self.surface.flushAndSubmit()
        return self.pixels
