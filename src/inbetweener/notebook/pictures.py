"""Drawings as SVG pictures in a notebook, made by the project's own SVG backend.

A picture is fitted to the drawings in it (not to a canvas): the box around their smoothed
strokes, scaled to fit ``size`` pixels. A drawing without styles is inked 2 px wide on the
screen whatever its units; styled drawings (figures, scene frames) keep their widths, scaled
with the picture. Read points are marked as in the paper's figures, at a fixed size on the
screen: a dot for ``start`` and ``end``, a hollow circle for ``smooth``, a square for
``corner``.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..backends.pen import FilterPen, Mark, Pen, Transform, draw_frame, stroke_polylines
from ..backends.svg import SvgPen, svg_document
from ..core.drawing import Drawing
from ..core.tangents import drawn_segments
from ..errors import OptionError
from ..frame import Frame, Layer
from ..style import DEFAULT_COLOUR, RGBA, Style, parse_colour

__all__ = [
    "MARK_LIMIT",
    "Box",
    "Picture",
    "drawing_svg",
    "figure_drawing_svg",
    "figure_svg",
    "fit_box",
    "frame_svg",
    "layers_box",
    "picture_svg",
    "show",
]

Box = tuple[float, float, float, float]  # x0, y0, x1, y1 in drawing units

SIZE = (480, 360)  # the largest picture, in pixels
MARGIN = 10.0  # pixels around the drawings
INK_PX = 2.0  # the width of an unstyled drawing's strokes, on the screen
MARK = Mark(parse_colour(DEFAULT_COLOUR), radius=3.5, line_width=1.5)  # on the screen
# A drawing of more points than this is dense samples (a figure, a turned head), not points
# an animator read: its points are not marked unless asked.
MARK_LIMIT = 400
CONTROL_STYLE = Style(
    width=1.0, color=(0.2, 0.45, 0.8, 0.7), fill=(0.2, 0.45, 0.8, 0.08), curve="polyline"
)
WHITE: RGBA = (1.0, 1.0, 1.0, 1.0)


class ScreenMarks(FilterPen):
    """A filter pen: passes everything to ``pen`` but draws the marks of read points at one
    size on the screen (``mark``), whatever the scale of the picture."""

    def __init__(self, pen: Pen, mark: Mark = MARK) -> None:
        super().__init__(pen)
        self.size = mark

    def mark(self, x: float, y: float, kind: int, mark: Mark) -> None:
        self.pen.mark(x, y, kind, Mark(mark.color, self.size.radius, self.size.line_width))


@dataclass(frozen=True)
class Picture:
    """An SVG picture that a notebook shows (``svg`` is the whole document)."""

    svg: str
    width: int
    height: int

    def _repr_svg_(self) -> str:
        return self.svg

    def __repr__(self) -> str:
        return f"Picture({self.width}×{self.height} SVG, {len(self.svg) / 1000:.1f} kB)"

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the picture as an .svg file."""
        Path(path).write_text(self.svg, encoding="utf-8")


def layers_box(layers: Sequence[Layer]) -> Box:
    """The box around the layers' points and smoothed strokes (drawing units)."""
    pts = np.concatenate([layer.drawing.points for layer in layers])
    x0, y0 = pts.min(axis=0)
    x1, y1 = pts.max(axis=0)
    coarse = max(float(x1 - x0), float(y1 - y0), 1e-9) / 400.0
    lines = [line for layer in layers for line in stroke_polylines(layer, tolerance=coarse)]
    allpts = np.concatenate([pts, *lines])
    (x0, y0), (x1, y1) = allpts.min(axis=0), allpts.max(axis=0)
    return float(x0), float(y0), float(x1), float(y1)


def fit_box(
    box: Box, size: tuple[float, float] = SIZE, *, margin: float = MARGIN
) -> tuple[Transform, tuple[int, int]]:
    """The transform that fits ``box`` into ``size`` pixels (margins included, aspect kept,
    small drawings enlarged), and the size of the picture it makes, in whole pixels."""
    x0, y0, x1, y1 = box
    w, h = x1 - x0, y1 - y0
    room_w, room_h = size[0] - 2 * margin, size[1] - 2 * margin
    if w <= 0 and h <= 0:
        scale = 1.0
    elif w <= 0:
        scale = room_h / h
    elif h <= 0:
        scale = room_w / w
    else:
        scale = min(room_w / w, room_h / h)
    out_w = max(1, round(w * scale + 2 * margin))
    out_h = max(1, round(h * scale + 2 * margin))
    dx = (out_w - w * scale) / 2 - x0 * scale
    dy = (out_h - h * scale) / 2 - y0 * scale
    return Transform(scale, dx, dy), (out_w, out_h)


def picture_svg(
    layers: Sequence[Layer],
    *,
    size: tuple[float, float] = SIZE,
    box: Box | None = None,
    background: RGBA | None = WHITE,
    title: str = "",
) -> Picture:
    """Layers (drawing units) fitted into ``size`` pixels as one SVG picture; ``box``
    (default: around the layers) is what is shown."""
    if box is None and not layers:
        raise OptionError("picture: nothing to draw and no box to show")
    tr, out = fit_box(box or layers_box(layers), size)
    pen = SvgPen()
    draw_frame(Frame(0, tuple(layers)), ScreenMarks(pen), tolerance=0.25, transform=tr, min_width=1)
    return Picture(
        svg_document(out[0], out[1], pen.elements, background=background, title=title),
        out[0],
        out[1],
    )


def _controls(drawing: Drawing, width: float) -> Layer | None:
    """The control triangles P₁ Q P₂ of every drawn segment (SPEC section 2), faint."""
    seg = drawn_segments(drawing)
    if not len(seg.q):
        return None
    tri = np.stack([seg.p1, seg.q, seg.p2], axis=1)
    parts = [np.stack([t.real, t.imag], axis=1) for t in tri]
    d = Drawing.from_polylines(parts, closed=list(range(len(parts))))
    style = dataclasses.replace(CONTROL_STYLE, width=width)
    return Layer(d, (style,) * len(parts), name="controls")


Item = Any  # a Drawing, (Drawing, Style), (Drawing, styles), a Layer or a Frame


def _parse(item: Item) -> list[tuple[Drawing, tuple[Style, ...] | None, float]]:
    """(drawing, styles or None for the default ink, opacity) of one item of ``show``."""
    if isinstance(item, Drawing):
        return [(item, None, 1.0)]
    if isinstance(item, Layer):
        return [(item.drawing, item.styles, item.opacity)]
    if isinstance(item, Frame):
        return [(layer.drawing, layer.styles, layer.opacity) for layer in item.layers]
    if isinstance(item, tuple) and len(item) == 2 and isinstance(item[0], Drawing):
        drawing, styles = item
        n = len(drawing.strokes)
        if isinstance(styles, Style):
            return [(drawing, (styles,) * n, 1.0)]
        styles = tuple(styles)
        if len(styles) != n or not all(isinstance(s, Style) for s in styles):
            raise OptionError(f"show: {len(styles)} styles given for a drawing of {n} strokes")
        return [(drawing, styles, 1.0)]
    if isinstance(item, Sequence) and all(isinstance(d, Drawing) for d in item):
        return [(d, None, 1.0) for d in item]
    raise TypeError(
        f"show: cannot draw a {type(item).__name__}; give drawings, (drawing, style) pairs, "
        "layers or frames"
    )


def show(
    *items: Item,
    size: tuple[float, float] = SIZE,
    marks: bool | None = None,
    controls: bool = False,
    color: str | None = None,
    background: str | None = "#ffffff",
    box: Box | None = None,
    title: str = "",
) -> Picture:
    """One picture of every item, drawn in order (the last on top).

    An item is a :class:`~inbetweener.Drawing` (inked ``color``, 2 px on the screen), a
    ``(drawing, style)`` or ``(drawing, styles per stroke)`` pair, a list of drawings (say
    the frames of an inbetween, for an onion skin), a layer or a frame. ``marks`` marks the
    read points of every drawing (True), of none (False) or, by default, of the unstyled
    drawings of at most :data:`MARK_LIMIT` points and of the styles that ask for it.
    ``controls`` draws each segment's control triangle P₁ Q P₂ (SPEC section 2) under the
    curves; ``box`` (x0, y0, x1, y1 in drawing units) fixes what is shown.
    """
    parsed = [p for item in items for p in _parse(item)]
    if not parsed:
        raise TypeError("show: give at least one drawing")
    ink = parse_colour(color or DEFAULT_COLOUR)
    plain = Style(color=ink)
    rough = [Layer(d, s or (plain,) * len(d.strokes), o) for d, s, o in parsed]
    if box is None:
        box = layers_box(rough)
        if controls:
            qs = np.concatenate([drawn_segments(d).q for d, _, _ in parsed])
            if len(qs):
                box = (
                    min(box[0], float(qs.real.min())),
                    min(box[1], float(qs.imag.min())),
                    max(box[2], float(qs.real.max())),
                    max(box[3], float(qs.imag.max())),
                )
    scale = fit_box(box, size)[0].scale
    layers: list[Layer] = []
    for d, styles, opacity in parsed:
        if styles is None:
            mark = marks if marks is not None else len(d) <= MARK_LIMIT
            styles = (dataclasses.replace(plain, width=INK_PX / scale, marks=mark),) * len(
                d.strokes
            )
        elif marks is not None:
            styles = tuple(dataclasses.replace(s, marks=marks) for s in styles)
        if controls:
            control = _controls(d, 1.0 / scale)
            if control is not None:
                layers.append(control)
        layers.append(Layer(d, styles, opacity))
    back = parse_colour(background) if background else None
    return picture_svg(layers, size=size, box=box, background=back, title=title)


# -- the formatters (IPython calls these; see inbetweener.notebook) -----------------------


def drawing_svg(drawing: Drawing) -> str:
    """A drawing as SVG: its smoothed strokes and, up to :data:`MARK_LIMIT` points, its
    read points marked."""
    return show(drawing).svg


def frame_svg(frame: Frame) -> str:
    """A frame as SVG, with its own styles."""
    return show(frame).svg


def figure_drawing_svg(drawn: Any) -> str:
    """What ``figure.draw`` returns (a drawing and its styles) as SVG."""
    return show((drawn.drawing, drawn.styles)).svg


def figure_svg(figure: Any) -> str:
    """An analog figure at the defaults of its pots, as SVG."""
    drawn = figure.draw()
    return show((drawn.drawing, drawn.styles), title=figure.name).svg
