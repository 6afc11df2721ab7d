"""The drawing protocol every frame goes through (after fontTools' pens).

A frame's layers are smoothed (SPEC section 3) and drawn into a *pen*: ``begin`` a stroke
with its style, then ``move_to``/``line_to``/``curve_to``, ``close_path`` or ``end_path``.
``polyline`` is the bulk form most backends implement directly. Backends never know where
a drawing came from; measurements and tests use :class:`RecordingPen`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from ..core.drawing import Drawing
from ..core.smooth import smooth
from ..formats.scene import Frame, Layer
from ..style import Style

__all__ = ["Pen", "RecordingPen", "Transform", "draw_frame", "draw_layer", "fit_transform"]

FloatArray = NDArray[np.float64]


class Pen(Protocol):
    """What a backend implements."""

    def begin(self, style: Style) -> None: ...
    def move_to(self, x: float, y: float) -> None: ...
    def line_to(self, x: float, y: float) -> None: ...
    def curve_to(
        self, c1: tuple[float, float], c2: tuple[float, float], p: tuple[float, float]
    ) -> None: ...
    def close_path(self) -> None: ...
    def end_path(self) -> None: ...
    def polyline(self, points: FloatArray, closed: bool) -> None: ...
    def mark(self, x: float, y: float, kind: int, style: Style) -> None: ...
    def push_clip(self, x0: float, y0: float, x1: float, y1: float) -> None: ...
    def pop_clip(self) -> None: ...


class BasePen:
    """Default bulk methods in terms of the elementary ones."""

    def begin(self, style: Style) -> None:
        self.style = style

    def polyline(self, points: FloatArray, closed: bool) -> None:
        self.move_to(float(points[0, 0]), float(points[0, 1]))
        for x, y in points[1:].tolist():
            self.line_to(x, y)
        if closed:
            self.close_path()
        else:
            self.end_path()

    def mark(self, x: float, y: float, kind: int, style: Style) -> None:
        return None

    def push_clip(self, x0: float, y0: float, x1: float, y1: float) -> None:
        """Draw only inside this rectangle until ``pop_clip`` (backends that can, do)."""
        return None

    def pop_clip(self) -> None:
        return None

    def curve_to(
        self, c1: tuple[float, float], c2: tuple[float, float], p: tuple[float, float]
    ) -> None:
        self.line_to(*p)

    def move_to(self, x: float, y: float) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def line_to(self, x: float, y: float) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def close_path(self) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def end_path(self) -> None:  # pragma: no cover - abstract
        raise NotImplementedError


@dataclass
class RecordingPen(BasePen):
    """Stores every call; ``value`` is the list of (method, args)."""

    value: list[tuple[str, tuple[Any, ...]]] = field(default_factory=list)

    def begin(self, style: Style) -> None:
        self.value.append(("begin", (style,)))

    def move_to(self, x: float, y: float) -> None:
        self.value.append(("move_to", (x, y)))

    def line_to(self, x: float, y: float) -> None:
        self.value.append(("line_to", (x, y)))

    def close_path(self) -> None:
        self.value.append(("close_path", ()))

    def end_path(self) -> None:
        self.value.append(("end_path", ()))

    def mark(self, x: float, y: float, kind: int, style: Style) -> None:
        self.value.append(("mark", (x, y, kind)))


@dataclass(frozen=True)
class Transform:
    """Scene coordinates to output coordinates: x' = scale·x + dx, y' = scale·y + dy, or
    with ``flip_height`` set (devices whose y axis points up) y' = dy + scale·(h − y)."""

    scale: float = 1.0
    dx: float = 0.0
    dy: float = 0.0
    flip_height: float | None = None

    def apply(self, pts: FloatArray) -> FloatArray:
        out = pts * self.scale
        out[:, 0] += self.dx
        if self.flip_height is None:
            out[:, 1] += self.dy
        else:
            out[:, 1] = self.dy + self.flip_height * self.scale - out[:, 1]
        return out


def fit_transform(
    src: tuple[float, float], dst: tuple[float, float], *, margin: float = 0.0, flip_y: bool = False
) -> Transform:
    """Fit a src (w, h) box into dst (w, h) minus margins, centred, keeping the aspect."""
    sw, sh = src
    dw, dh = dst[0] - 2 * margin, dst[1] - 2 * margin
    scale = min(dw / sw, dh / sh)
    dx = margin + (dw - sw * scale) / 2
    dy = margin + (dh - sh * scale) / 2
    return Transform(scale, dx, dy, sh if flip_y else None)


def stroke_polylines(layer: Layer, *, tolerance: float) -> list[FloatArray]:
    """The smoothed polyline of every stroke, each with its own style's curve generator."""
    d = layer.drawing
    methods = {s.curve for s in layer.styles}
    by_method = {m: smooth(d, method=m, tolerance=tolerance) for m in methods}
    return [by_method[layer.styles[s].curve][s] for s in range(len(d.strokes))]


def draw_layer(
    layer: Layer, pen: Pen, *, tolerance: float, transform: Transform = Transform()
) -> None:
    """Smooth a layer and draw it into ``pen`` (fills and marks included)."""
    d: Drawing = layer.drawing
    lines = stroke_polylines(layer, tolerance=tolerance)
    for s, line in enumerate(lines):
        style = layer.styles[s]
        pen.begin(style)
        pen.polyline(transform.apply(line), d.closed[s])
    marked = [s for s in range(len(lines)) if layer.styles[s].marks]
    for s in marked:
        style = layer.styles[s]
        stroke = d.strokes[s]
        pts = transform.apply(d.points[stroke.start : stroke.stop])
        for (x, y), code in zip(pts.tolist(), d.codes[stroke.start : stroke.stop], strict=True):
            pen.mark(x, y, int(code), style)


def draw_frame(
    frame: Frame, pen: Pen, *, tolerance: float, transform: Transform = Transform()
) -> None:
    for layer in frame.layers:
        draw_layer(layer, pen, tolerance=tolerance, transform=transform)
