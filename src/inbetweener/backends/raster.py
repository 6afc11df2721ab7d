"""Antialiased raster frames through skia-python (the film's and PNGs' pixels)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import skia
from numpy.typing import NDArray

from .._types import FloatArray
from ..frame import Frame
from ..style import Style
from .pen import BasePen, Mark, Transform, draw_frame, drawing_tolerance, fit_transform
from .weight import weight_outline

__all__ = ["RasterCanvas", "SkiaPen"]


def _colour(rgba: tuple[float, float, float, float], alpha: float = 1.0) -> Any:
    r, g, b, a = rgba
    return skia.Color4f(r, g, b, a * alpha)


# Antialiasing touches at most one pixel beyond the geometry; two keep a margin.
_AA_MARGIN = 2.0
# The most paints a canvas keeps (a style animated frame by frame makes new ones).
_PAINTS_KEPT = 256
_CAPS = {
    "round": skia.Paint.kRound_Cap,
    "butt": skia.Paint.kButt_Cap,
    "square": skia.Paint.kSquare_Cap,
}
_JOINS = {
    "round": skia.Paint.kRound_Join,
    "miter": skia.Paint.kMiter_Join,
    "bevel": skia.Paint.kBevel_Join,
}


def _dash(style: Style) -> Any:
    """Skia's dash effect for the style's dashes (None: solid). An odd list repeats twice,
    as in SVG; a pattern of zero length is solid."""
    values = list(style.dash)
    if len(values) % 2:
        values += values
    if not values or sum(values) <= 0:
        return None
    return skia.DashPathEffect.Make(values, style.dash_offset)


# SkPath's serialised form (SkPath::writeToMemory, version 5): a header of four int32 (the
# version with the fill type above it, the counts of points, conic weights and verbs), the
# points as float32 pairs, then one byte a verb, padded to four bytes.
_PATH_VERSION = 5
_MOVE, _LINE, _CLOSE = 0, 1, 5


def _lines_loop(lines: Sequence[FloatArray], closed: bool) -> Any:
    path = skia.Path()
    for line in lines:
        xy = line.tolist()
        path.moveTo(*xy[0])
        for x, y in xy[1:]:
            path.lineTo(x, y)
        if closed:
            path.close()
    return path


def _lines_path(lines: Sequence[FloatArray], *, closed: bool) -> Any:
    """One skia path of the polylines ``lines`` (each a contour: a move, a line to every
    further point, a close if ``closed``), the path that moveTo/lineTo/close make.

    skia-python takes points only as Python objects, one call a point (a million points
    took seconds); the path is read from its serialised form in one call instead. Should
    skia refuse it (another format), the calls one by one make it.
    """
    counts = np.array([len(line) for line in lines], dtype=np.int64)
    # (skia folds a move followed by a move into one: a lone open point before another line)
    if len(lines) == 0 or counts.min() == 0 or (not closed and (counts[:-1] == 1).any()):
        return _lines_loop(lines, closed)
    with np.errstate(over="ignore"):  # beyond float32 is infinite, as skia's own cast
        xy = np.concatenate(lines).astype(np.float32)
    per = counts + int(closed)
    total = int(per.sum())
    verbs = np.full(total, _LINE, dtype=np.uint8)
    first = np.cumsum(per) - per
    verbs[first] = _MOVE
    if closed:
        verbs[first + per - 1] = _CLOSE
    header = np.array([_PATH_VERSION, len(xy), 0, total], dtype=np.int32)
    data = header.tobytes() + xy.tobytes() + verbs.tobytes() + bytes(-total % 4)
    path = skia.Path()
    if path.readFromMemory(data) != len(data):
        return _lines_loop(lines, closed)
    return path


class SkiaPen(BasePen):
    """Draws strokes (and fills of closed strokes) onto a skia canvas, in pixels.

    ``top`` and ``bottom`` bound the rows it may have touched (ink, its round joins and
    antialiasing included), so a canvas can clear and encode only those rows. ``paints``:
    skia paints made already, by what they paint (a canvas keeps them from frame to frame:
    making the two paints of a stroke cost as much as a tenth of drawing it).
    """

    def __init__(self, canvas: Any, *, paints: dict[Any, Any] | None = None) -> None:
        self.canvas = canvas
        self.style = Style()
        self._path = skia.Path()
        self.top = math.inf
        self.bottom = -math.inf
        self._paints = {} if paints is None else paints

    def _fill_paint(self, rgba: tuple[float, float, float, float]) -> Any:
        paint = self._paints.get(rgba)
        if paint is None:
            if len(self._paints) >= _PAINTS_KEPT:  # styles animated frame by frame
                self._paints.clear()
            paint = skia.Paint(AntiAlias=True, Style=skia.Paint.kFill_Style, Color4f=_colour(rgba))
            self._paints[rgba] = paint
        return paint

    def _ink_paint(self, style: Style) -> Any:
        paint = self._paints.get(style)
        if paint is None:
            if len(self._paints) >= _PAINTS_KEPT:
                self._paints.clear()
            paint = skia.Paint(
                AntiAlias=True,
                Style=skia.Paint.kStroke_Style,
                StrokeWidth=style.width,
                StrokeCap=_CAPS[style.cap],
                StrokeJoin=_JOINS[style.join],
                Color4f=_colour(style.color),
            )
            if style.join == "miter":
                paint.setStrokeMiter(4.0)  # SVG's default stroke-miterlimit
            dash = _dash(style)
            if dash is not None:
                paint.setPathEffect(dash)
            self._paints[style] = paint
        return paint

    def _touch(self, top: float, bottom: float, reach: float) -> None:
        self.top = min(self.top, top - reach - _AA_MARGIN)
        self.bottom = max(self.bottom, bottom + reach + _AA_MARGIN)

    def begin(self, style: Style) -> None:
        self.style = style

    def polyline(self, points: FloatArray, closed: bool) -> None:
        self._draw(_lines_path([points], closed=closed), closed)

    def weighted_polyline(self, points: FloatArray, widths: FloatArray, closed: bool) -> None:
        """The outline of a varying width (:func:`.weight.weight_outline`), filled by the
        nonzero rule in the ink's colour (dashes, caps and joins do not apply: its ends and
        joins are round); a closed stroke's fill first."""
        style = self.style
        if closed and style.fill is not None:
            self._draw(_lines_path([points], closed=True), True, ink=False)
        discs, hulls = weight_outline(points, widths)
        path = _lines_path(list(hulls), closed=True) if len(hulls) else skia.Path()
        for x, y, r in discs.tolist():
            if r > 0:
                path.addCircle(x, y, r, skia.PathDirection.kCCW)
        path.setFillType(skia.PathFillType.kWinding)
        bounds = path.getBounds()
        self._touch(bounds.fTop, bounds.fBottom, 0.0)
        self.canvas.drawPath(path, self._fill_paint(style.color))

    def fill_compound(self, lines: Sequence[FloatArray]) -> None:
        if self.style.fill is None or not lines:
            return
        path = _lines_path(lines, closed=True)
        even = self.style.fill_rule == "evenodd"
        path.setFillType(skia.PathFillType.kEvenOdd if even else skia.PathFillType.kWinding)
        bounds = path.getBounds()
        self._touch(bounds.fTop, bounds.fBottom, 0.0)
        self.canvas.drawPath(path, self._fill_paint(self.style.fill))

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

    def _draw(self, path: Any, closed: bool, *, ink: bool = True) -> None:
        style = self.style
        bounds = path.getBounds()
        # A miter reaches up to the miter limit (4) half-widths out; a square cap √2.
        reach = 4.0 if style.join == "miter" else 1.5 if style.cap == "square" else 1.0
        self._touch(bounds.fTop, bounds.fBottom, max(style.width, 0.0) / 2 * reach)
        if closed and style.fill is not None:
            self.canvas.drawPath(path, self._fill_paint(style.fill))
        if style.width > 0 and ink:
            self.canvas.drawPath(path, self._ink_paint(style))

    def push_clip(self, x0: float, y0: float, x1: float, y1: float) -> None:
        self.canvas.save()
        self.canvas.clipRect(skia.Rect.MakeLTRB(x0, y0, x1, y1), doAntiAlias=True)

    def pop_clip(self) -> None:
        self.canvas.restore()

    def mark(self, x: float, y: float, kind: int, mark: Mark) -> None:
        r = mark.radius
        self._touch(y - r, y + r, mark.line_width / 2)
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
    """A reusable RGBA pixel buffer of the output size that frames are drawn into.

    ``rows`` is the range of rows the last frame may have drawn on: every other row is the
    background. The next frame clears only those rows, unless the buffer was changed from
    outside (a look drawn over it): then call :meth:`invalidate` first.
    """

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
        self.rows = (0, self.height)
        self._clean = False  # whether the rows outside ``rows`` are the background
        self._paints: dict[Any, Any] = {}

    def invalidate(self) -> None:
        """The buffer was drawn on from outside: the next frame clears all of it."""
        self._clean = False

    def clear(self) -> Any:
        canvas = self.surface.getCanvas()
        top, bottom = self.rows if self._clean else (0, self.height)
        if bottom - top == self.height:
            canvas.clear(_colour(self.background))
        elif bottom > top:
            canvas.save()
            canvas.clipRect(skia.Rect.MakeLTRB(0, top, self.width, bottom))
            canvas.clear(_colour(self.background))
            canvas.restore()
        self._clean = False
        return canvas

    @property
    def tolerance(self) -> float:
        """The curves' tolerance in drawing units (what ``render``'s ``lines`` are made at)."""
        return drawing_tolerance(self.tolerance_px, self.transform)

    def render(
        self, frame: Frame, *, lines: Sequence[Sequence[FloatArray]] | None = None
    ) -> NDArray[np.uint8]:
        """Draw ``frame``; returns the (h, w, 4) RGBA buffer (reused by the next call).
        ``lines``: its layers' polylines made already at :attr:`tolerance`."""
        canvas = self.clear()
        pen = SkiaPen(canvas, paints=self._paints)
        draw_frame(frame, pen, tolerance=self.tolerance_px, transform=self.transform, lines=lines)
        self.surface.flushAndSubmit()
        top = min(max(math.floor(pen.top), 0), self.height)
        bottom = max(min(math.ceil(pen.bottom), self.height), top)
        self.rows = (top, bottom)
        self._clean = True
        return self.pixels
