"""Clean SVG frames: one <path> per stroke (cubic Bézier pieces within the tolerance, see
:mod:`inbetweener.backends.bezier`), styles as attributes, valid standalone files; a
compound fill is one more <path> with its ``fill-rule``."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from xml.sax.saxutils import quoteattr

from .._types import FloatArray
from ..frame import Frame
from ..style import RGBA, Style
from .pen import BasePen, Mark, Transform, draw_frame
from .weight import weight_outline

__all__ = ["SvgPen", "frame_svg", "svg_colour"]


def svg_colour(rgba: RGBA) -> tuple[str, float]:
    r, g, b, a = rgba
    return f"#{round(r * 255):02x}{round(g * 255):02x}{round(b * 255):02x}", a


def _num(v: float) -> str:
    text = f"{v:.3f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


class SvgPen(BasePen):
    """Collects SVG elements (in output units); ``elements`` is the list of their texts."""

    def __init__(self) -> None:
        self.elements: list[str] = []
        self.style = Style()
        self._d: list[str] = []

    def begin(self, style: Style) -> None:
        self.style = style

    def polyline(self, points: FloatArray, closed: bool) -> None:
        coords = " ".join(f"{_num(x)},{_num(y)}" for x, y in points.tolist())
        self._d = [f"M{coords.split(' ', 1)[0]}"]
        if len(points) > 1:
            self._d.append("L" + coords.split(" ", 1)[1])
        self._emit(closed)

    def weighted_polyline(self, points: FloatArray, widths: FloatArray, closed: bool) -> None:
        """A varying width as one filled outline path (:func:`.weight.weight_outline`: the
        hulls between the round pen's discs and the discs, all turning one way, filled by
        the nonzero rule), after the fill of a closed stroke."""
        s = self.style
        if closed and s.fill is not None:
            self.style = dataclasses.replace(s, width=0.0)
            self.polyline(points, True)
            self.style = s
        discs, hulls = weight_outline(points, widths)
        d = [
            "M" + " L".join(f"{_num(x)},{_num(y)}" for x, y in hull.tolist()) + " Z"
            for hull in hulls
        ]
        for x, y, r in discs.tolist():
            if r > 0:  # two half-circle arcs, sweep 0: the hulls' turning sense
                a, b, yy, rr = _num(x + r), _num(x - r), _num(y), _num(r)
                arc = f"A{rr},{rr} 0 1 0"
                d.append(f"M{a},{yy} {arc} {b},{yy} {arc} {a},{yy} Z")
        colour, alpha = svg_colour(s.color)
        attrs = [f'd="{" ".join(d)}"', f'fill="{colour}"', 'fill-rule="nonzero"']
        if alpha < 1:
            attrs.append(f'fill-opacity="{_num(alpha)}"')
        self.elements.append(f'<path class="weighted" {" ".join(attrs)}/>')

    def fill_compound(self, lines: Sequence[FloatArray]) -> None:
        if self.style.fill is None or not lines:
            return
        d = " ".join(
            "M" + " L".join(f"{_num(x)},{_num(y)}" for x, y in line.tolist()) + " Z"
            for line in lines
        )
        colour, alpha = svg_colour(self.style.fill)
        attrs = [f'd="{d}"', f'fill="{colour}"', f'fill-rule="{self.style.fill_rule}"']
        if alpha < 1:
            attrs.append(f'fill-opacity="{_num(alpha)}"')
        self.elements.append(f"<path {' '.join(attrs)}/>")

    def move_to(self, x: float, y: float) -> None:
        self._d = [f"M{_num(x)},{_num(y)}"]

    def line_to(self, x: float, y: float) -> None:
        self._d.append(f"L{_num(x)},{_num(y)}")

    def curve_to(
        self, c1: tuple[float, float], c2: tuple[float, float], p: tuple[float, float]
    ) -> None:
        self._d.append("C" + " ".join(f"{_num(a)},{_num(b)}" for a, b in (c1, c2, p)))

    def close_path(self) -> None:
        self._emit(True)

    def end_path(self) -> None:
        self._emit(False)

    def _emit(self, closed: bool) -> None:
        s = self.style
        if s.width <= 0 and not (closed and s.fill is not None):
            return  # neither inked nor filled (an outline of a compound fill, no ink)
        d = " ".join(self._d) + (" Z" if closed else "")
        attrs = [f'd="{d}"']
        if closed and s.fill is not None:
            colour, alpha = svg_colour(s.fill)
            attrs.append(f'fill="{colour}"')
            if alpha < 1:
                attrs.append(f'fill-opacity="{_num(alpha)}"')
        else:
            attrs.append('fill="none"')
        if s.width > 0:
            colour, alpha = svg_colour(s.color)
            attrs += [
                f'stroke="{colour}"',
                f'stroke-width="{_num(s.width)}"',
                f'stroke-linecap="{s.cap}"',
                f'stroke-linejoin="{s.join}"',
            ]
            if s.dash and sum(s.dash) > 0:
                attrs.append(f'stroke-dasharray="{" ".join(_num(v) for v in s.dash)}"')
                if s.dash_offset:
                    attrs.append(f'stroke-dashoffset="{_num(s.dash_offset)}"')
            if alpha < 1:
                attrs.append(f'stroke-opacity="{_num(alpha)}"')
        self.elements.append(f"<path {' '.join(attrs)}/>")

    def push_clip(self, x0: float, y0: float, x1: float, y1: float) -> None:
        n = sum(1 for e in self.elements if e.startswith("<clipPath"))
        self.elements.append(
            f'<clipPath id="clip{n}"><rect x="{_num(x0)}" y="{_num(y0)}" '
            f'width="{_num(x1 - x0)}" height="{_num(y1 - y0)}"/></clipPath>'
        )
        self.elements.append(f'<g clip-path="url(#clip{n})">')

    def pop_clip(self) -> None:
        self.elements.append("</g>")

    def mark(self, x: float, y: float, kind: int, mark: Mark) -> None:
        colour, _ = svg_colour(mark.color)
        r = mark.radius
        if kind == 2:
            self.elements.append(
                f'<rect x="{_num(x - r)}" y="{_num(y - r)}" width="{_num(2 * r)}" '
                f'height="{_num(2 * r)}" fill="{colour}"/>'
            )
        else:
            fill = "none" if kind == 1 else colour
            self.elements.append(
                f'<circle cx="{_num(x)}" cy="{_num(y)}" r="{_num(r)}" fill="{fill}" '
                f'stroke="{colour}" stroke-width="{_num(mark.line_width)}"/>'
            )

    def push_group(self, opacity: float) -> None:
        self.elements.append(f'<g opacity="{_num(opacity)}">')

    def pop_group(self) -> None:
        self.elements.append("</g>")


def svg_document(
    width: float,
    height: float,
    body: list[str],
    *,
    background: RGBA | None,
    title: str = "",
    units: str = "",
) -> str:
    head = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<svg xmlns="http://www.w3.org/2000/svg" version="1.1" '
        f'width="{_num(width)}{units}" height="{_num(height)}{units}" '
        f'viewBox="0 0 {_num(width)} {_num(height)}">\n'
    )
    parts = [head]
    if title:
        parts.append(f"<title>{quoteattr(title)[1:-1]}</title>\n")
    if background is not None:
        colour, _ = svg_colour(background)
        parts.append(f'<rect width="100%" height="100%" fill="{colour}"/>\n')
    parts.extend(line + "\n" for line in body)
    parts.append("</svg>\n")
    return "".join(parts)


def frame_svg(
    frame: Frame,
    *,
    size: tuple[float, float],
    transform: Transform,
    background: RGBA | None,
    tolerance: float,
    curves: bool = True,
) -> str:
    """One frame as a standalone SVG document (``tolerance`` in output units): each stroke
    a path of cubic Bézier pieces within it (a polyline without ``curves``)."""
    pen = SvgPen()
    draw_frame(frame, pen, tolerance=tolerance, transform=transform, curves=curves)
    return svg_document(
        size[0], size[1], pen.elements, background=background, title=f"frame {frame.index + 1}"
    )
