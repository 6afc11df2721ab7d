"""The drawing protocol every frame goes through (after fontTools' pens).

A frame's layers are smoothed (SPEC section 3) and drawn into a *pen*: ``begin`` a stroke
with its style, then ``move_to``/``line_to``/``curve_to``, ``close_path`` or ``end_path``.
``polyline`` is the bulk form most backends implement directly. Pens work in output units
(pixels, millimetres); :class:`TransformPen` is the filter that carries scene coordinates and
line widths there, and :func:`draw_frame` is the one place where the curve tolerance, given in
output units, becomes drawing units. Backends never know where a drawing came from;
measurements and tests use :class:`RecordingPen`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from .._types import FloatArray
from ..core.smooth import smooth_each
from ..frame import Frame, Layer
from ..style import Style
from .bezier import layer_pieces
from .weight import profiled, stroke_weights

__all__ = [
    "BasePen",
    "FilterPen",
    "Mark",
    "Pen",
    "RecordingPen",
    "Transform",
    "TransformPen",
    "draw_frame",
    "draw_layer",
    "drawing_tolerance",
    "fit_transform",
    "layers_polylines",
    "stroke_polylines",
]


@dataclass(frozen=True)
class Mark:
    """How a read point is marked, as in the paper's figures: a dot (start, end), a hollow
    circle (smooth) or a square (corner) of ``radius``, outlined ``line_width`` wide."""

    color: tuple[float, float, float, float]
    radius: float
    line_width: float

    @classmethod
    def of(cls, style: Style) -> Mark:
        return cls(style.color, max(2.5, style.width * 1.2), 1.5)


class Pen(Protocol):
    """What a backend implements (coordinates and widths in output units)."""

    def begin(self, style: Style) -> None: ...
    def move_to(self, x: float, y: float) -> None: ...
    def line_to(self, x: float, y: float) -> None: ...
    def curve_to(
        self, c1: tuple[float, float], c2: tuple[float, float], p: tuple[float, float]
    ) -> None: ...
    def close_path(self) -> None: ...
    def end_path(self) -> None: ...
    def polyline(self, points: FloatArray, closed: bool) -> None: ...
    def weighted_polyline(self, points: FloatArray, widths: FloatArray, closed: bool) -> None: ...
    def fill_compound(self, lines: Sequence[FloatArray]) -> None: ...
    def mark(self, x: float, y: float, kind: int, mark: Mark) -> None: ...
    def push_clip(self, x0: float, y0: float, x1: float, y1: float) -> None: ...
    def pop_clip(self) -> None: ...
    def push_group(self, opacity: float) -> None: ...
    def pop_group(self) -> None: ...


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

    def weighted_polyline(self, points: FloatArray, widths: FloatArray, closed: bool) -> None:
        """A stroke whose width varies along it: ``widths`` the full width at each of
        ``points`` (see :mod:`inbetweener.backends.weight`), filled as one outline with
        round ends by the backends that can. By default (pens that cannot vary a width)
        the centre line, drawn as the style says."""
        self.polyline(points, closed)

    def fill_compound(self, lines: Sequence[FloatArray]) -> None:
        """Fill closed ``lines`` as one path, by the style's ``fill`` and ``fill_rule`` (so
        that an outline inside another cuts a hole where the rule says); no ink. Pens that
        never fill (plotters) leave it out: the outlines come as strokes of their own."""
        return None

    def mark(self, x: float, y: float, kind: int, mark: Mark) -> None:
        return None

    def push_clip(self, x0: float, y0: float, x1: float, y1: float) -> None:
        """Draw only inside this rectangle until ``pop_clip`` (backends that can, do)."""
        return None

    def pop_clip(self) -> None:
        return None

    def push_group(self, opacity: float) -> None:
        """Draw what follows as one group at ``opacity`` until ``pop_group`` (a layer)."""
        return None

    def pop_group(self) -> None:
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

    def fill_compound(self, lines: Sequence[FloatArray]) -> None:
        self.value.append(("fill_compound", (len(lines),)))

    def mark(self, x: float, y: float, kind: int, mark: Mark) -> None:
        self.value.append(("mark", (x, y, kind)))

    def push_group(self, opacity: float) -> None:
        self.value.append(("push_group", (opacity,)))

    def pop_group(self) -> None:
        self.value.append(("pop_group", ()))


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

    def point(self, x: float, y: float) -> tuple[float, float]:
        out = self.apply(np.array([[x, y]], dtype=np.float64))
        return float(out[0, 0]), float(out[0, 1])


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


class FilterPen(BasePen):
    """Passes everything to the wrapped ``pen`` (fontTools' FilterPen): a filter overrides
    only what it changes."""

    def __init__(self, pen: Pen) -> None:
        self.pen = pen

    def begin(self, style: Style) -> None:
        self.pen.begin(style)

    def polyline(self, points: FloatArray, closed: bool) -> None:
        self.pen.polyline(points, closed)

    def weighted_polyline(self, points: FloatArray, widths: FloatArray, closed: bool) -> None:
        self.pen.weighted_polyline(points, widths, closed)

    def fill_compound(self, lines: Sequence[FloatArray]) -> None:
        self.pen.fill_compound(lines)

    def move_to(self, x: float, y: float) -> None:
        self.pen.move_to(x, y)

    def line_to(self, x: float, y: float) -> None:
        self.pen.line_to(x, y)

    def curve_to(
        self, c1: tuple[float, float], c2: tuple[float, float], p: tuple[float, float]
    ) -> None:
        self.pen.curve_to(c1, c2, p)

    def close_path(self) -> None:
        self.pen.close_path()

    def end_path(self) -> None:
        self.pen.end_path()

    def mark(self, x: float, y: float, kind: int, mark: Mark) -> None:
        self.pen.mark(x, y, kind, mark)

    def push_clip(self, x0: float, y0: float, x1: float, y1: float) -> None:
        self.pen.push_clip(x0, y0, x1, y1)

    def pop_clip(self) -> None:
        self.pen.pop_clip()

    def push_group(self, opacity: float) -> None:
        self.pen.push_group(opacity)

    def pop_group(self) -> None:
        self.pen.pop_group()


class TransformPen(FilterPen):
    """A filter pen (fontTools' TransformPen): scene coordinates and line widths in, output
    units out, to the wrapped ``pen``. Widths scale with the picture unless ``min_width``
    keeps them readable (thumbnails)."""

    def __init__(self, pen: Pen, transform: Transform, *, min_width: float = 0.0) -> None:
        super().__init__(pen)
        self.transform = transform
        self.min_width = min_width
        self._styles: dict[Style, Style] = {}

    def _style(self, style: Style) -> Style:
        out = self._styles.get(style)
        if out is None:
            width = style.width * self.transform.scale
            if style.width > 0:
                width = max(width, self.min_width)
            scale = self.transform.scale
            dash = tuple(v * scale for v in style.dash)
            out = self._styles[style] = dataclasses.replace(
                style, width=width, dash=dash, dash_offset=style.dash_offset * scale
            )
        return out

    def begin(self, style: Style) -> None:
        self.pen.begin(self._style(style))

    def polyline(self, points: FloatArray, closed: bool) -> None:
        self.pen.polyline(self.transform.apply(points), closed)

    def weighted_polyline(self, points: FloatArray, widths: FloatArray, closed: bool) -> None:
        out = widths * self.transform.scale
        if self.min_width > 0:
            out = np.maximum(out, self.min_width)
        self.pen.weighted_polyline(self.transform.apply(points), out, closed)

    def fill_compound(self, lines: Sequence[FloatArray]) -> None:
        self.pen.fill_compound([self.transform.apply(line) for line in lines])

    def move_to(self, x: float, y: float) -> None:
        self.pen.move_to(*self.transform.point(x, y))

    def line_to(self, x: float, y: float) -> None:
        self.pen.line_to(*self.transform.point(x, y))

    def curve_to(
        self, c1: tuple[float, float], c2: tuple[float, float], p: tuple[float, float]
    ) -> None:
        t = self.transform.point
        self.pen.curve_to(t(*c1), t(*c2), t(*p))

    def mark(self, x: float, y: float, kind: int, mark: Mark) -> None:
        s = self.transform.scale
        self.pen.mark(
            *self.transform.point(x, y),
            kind,
            Mark(mark.color, mark.radius * s, mark.line_width * s),
        )

    def push_clip(self, x0: float, y0: float, x1: float, y1: float) -> None:
        (ax, ay), (bx, by) = self.transform.point(x0, y0), self.transform.point(x1, y1)
        self.pen.push_clip(min(ax, bx), min(ay, by), max(ax, bx), max(ay, by))


def stroke_polylines(layer: Layer, *, tolerance: float) -> list[FloatArray]:
    """The smoothed polyline of every stroke (drawing units), each with its style's curve
    generator; ``tolerance`` is in drawing units."""
    return layers_polylines([layer], tolerance=tolerance)[0]


def layers_polylines(layers: Sequence[Layer], *, tolerance: float) -> list[list[FloatArray]]:
    """:func:`stroke_polylines` of every layer (of one frame or of several), made by one
    smoothing per curve generator for them all (:func:`~inbetweener.core.smooth.smooth_each`:
    the small drawings' strokes smoothed as the strokes of one drawing)."""
    uses = [
        (i, m)
        for i, layer in enumerate(layers)
        for m in dict.fromkeys(st.curve for st in layer.styles)
    ]
    lines = smooth_each(
        [layers[i].drawing for i, _ in uses], methods=[m for _, m in uses], tolerance=tolerance
    )
    smoothed = dict(zip(uses, lines, strict=True))
    return [[smoothed[i, st.curve][s] for s, st in enumerate(layer.styles)]
            for i, layer in enumerate(layers)]  # fmt: skip


def draw_layer(
    layer: Layer,
    pen: Pen,
    *,
    tolerance: float,
    curves: bool = False,
    lines: Sequence[FloatArray] | None = None,
) -> None:
    """Smooth a layer (``tolerance`` in drawing units) and draw it into ``pen`` (fills,
    compound fills with their holes, marks and the layer's opacity included), in drawing
    units. A compound fill is filled first, as one path, then each of its outlines inked.

    With ``curves``, every stroke is drawn as the cubic Bézier pieces that redraw its curve
    within the tolerance (:mod:`inbetweener.backends.bezier`: half of it for the smoothing,
    half for the fit) through ``move_to``/``curve_to``, instead of a polyline.

    A stroke with a width profile (width factors on its points, or tapered ends: see
    :mod:`inbetweener.backends.weight`) goes to ``weighted_polyline`` with its width at
    every sample, in either case.

    ``lines``: the layer's polylines already made at this tolerance (by
    :func:`layers_polylines`), without ``curves``."""
    d = layer.drawing
    grouped = layer.opacity < 1.0
    if grouped:
        pen.push_group(layer.opacity)
    if lines is None or curves:
        lines = stroke_polylines(layer, tolerance=tolerance / 2 if curves else tolerance)
    pieces = layer_pieces(layer, lines, tolerance=tolerance / 2) if curves else []

    def ink(s: int) -> None:
        style = layer.styles[s]
        if profiled(d, style):  # a line weight along the stroke: an outline, never curves
            widths = stroke_weights(lines[s], d, s, style)
            pen.weighted_polyline(lines[s], widths, d.closed[s])
            return
        if not curves:
            pen.polyline(lines[s], d.closed[s])
            return
        ctrls = pieces[s][0]
        pen.move_to(float(ctrls[0][0, 0]), float(ctrls[0][0, 1]))
        for c in ctrls:
            pen.curve_to((float(c[1, 0]), float(c[1, 1])), (float(c[2, 0]), float(c[2, 1])),
                         (float(c[3, 0]), float(c[3, 1])))  # fmt: skip
        if d.closed[s]:
            pen.close_path()
        else:
            pen.end_path()

    for run in layer.fill_groups():
        first = layer.styles[run.start]
        if len(run) > 1 and first.fill is not None:
            pen.begin(first)
            pen.fill_compound([lines[s] for s in run if d.closed[s]])
            for s in run:
                pen.begin(dataclasses.replace(layer.styles[s], fill=None))
                ink(s)
            continue
        for s in run:
            pen.begin(layer.styles[s])
            ink(s)
    for s in range(len(lines)):
        style = layer.styles[s]
        if not style.marks:
            continue
        stroke = d.strokes[s]
        mark = Mark.of(style)
        pts = d.points[stroke.start : stroke.stop]
        for (x, y), code in zip(pts.tolist(), d.codes[stroke.start : stroke.stop], strict=True):
            pen.mark(x, y, int(code), mark)
    if grouped:
        pen.pop_group()


def draw_frame(
    frame: Frame,
    pen: Pen,
    *,
    tolerance: float,
    transform: Transform = Transform(),
    min_width: float = 0.0,
    curves: bool = False,
    lines: Sequence[Sequence[FloatArray]] | None = None,
) -> None:
    """Draw every layer of ``frame`` into ``pen`` (in output units) through ``transform``
    (with ``curves``, as Bézier pieces: see :func:`draw_layer`).

    ``tolerance`` is the largest distance between a drawn curve and the exact one, in
    output units (pixels, millimetres): this is the one place it becomes drawing units
    (:func:`drawing_tolerance`). ``lines``: each layer's polylines already made at that
    tolerance (:func:`layers_polylines`).
    """
    out = TransformPen(pen, transform, min_width=min_width)
    tol = drawing_tolerance(tolerance, transform)
    for k, layer in enumerate(frame.layers):
        own = None if lines is None else lines[k]
        draw_layer(layer, out, tolerance=tol, curves=curves, lines=own)


def drawing_tolerance(tolerance: float, transform: Transform) -> float:
    """An output tolerance (pixels, millimetres) in the drawing units ``transform`` maps."""
    return tolerance / transform.scale
