"""How strokes are inked: shared by scenes, analog figures and every backend."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from .core.smooth import DEFAULT_METHOD, Method

__all__ = [
    "DEFAULT_BACKGROUND",
    "DEFAULT_COLOUR",
    "DEFAULT_CURVE",
    "DEFAULT_WIDTH",
    "FILL_RULES",
    "GRID_STYLE",
    "LINE_CAPS",
    "LINE_JOINS",
    "RGBA",
    "FillRule",
    "LineCap",
    "LineJoin",
    "Style",
    "parse_colour",
]

RGBA = tuple[float, float, float, float]
FillRule = Literal["nonzero", "evenodd"]
# SVG's fill rules: which points a compound fill (several closed strokes filled as one
# path, see :attr:`inbetweener.frame.Layer.compound`) covers. "nonzero": where the outlines
# wind round a point a non-zero number of times (a loop drawn the other way cuts a hole);
# "evenodd": where a ray from it crosses the outlines an odd number of times.
FILL_RULES: tuple[FillRule, ...] = ("nonzero", "evenodd")
# SVG's ends and corners of an inked line (the paper's pen is round: the default).
LineCap = Literal["round", "butt", "square"]
LineJoin = Literal["round", "miter", "bevel"]
LINE_CAPS: tuple[LineCap, ...] = ("round", "butt", "square")
LINE_JOINS: tuple[LineJoin, ...] = ("round", "miter", "bevel")

# The defaults of every style, here and nowhere else (scene files, figures and the
# command line take them from these names).
DEFAULT_WIDTH = 2.0
DEFAULT_COLOUR = "#1a1a1a"
DEFAULT_BACKGROUND = "#ffffff"
DEFAULT_CURVE: Method = DEFAULT_METHOD


def parse_colour(text: str) -> RGBA:
    """'#rgb', '#rrggbb' or '#rrggbbaa' as (r, g, b, a) in 0..1."""
    h = text.lstrip("#")
    if len(h) == 3:
        h = "".join(c * 2 for c in h)
    if len(h) == 6:
        h += "ff"
    r, g, b, a = (int(h[i : i + 2], 16) / 255.0 for i in range(0, 8, 2))
    return (r, g, b, a)


_DEFAULT_RGBA = parse_colour(DEFAULT_COLOUR)


@dataclass(frozen=True)
class Style:
    """Ink for one stroke: width in pixels, colour, a fill for closed strokes, the curve
    generator through its points, whether its read points are marked, and the fill rule of
    a compound fill (a stroke filled alone is filled inside its outline either way); the
    ink's dashes (lengths of dash, gap, dash, … in the same units as the width, repeated;
    empty: solid; ``dash_offset`` into the pattern at the start), caps and joins, as SVG's.

    Line weight along the stroke (beyond SVG's strokes): ``taper_start`` and ``taper_end``
    are the fractions of the stroke's length over which its width grows from nothing at its
    start and falls to nothing at its end (0: none), as a brush's stroke; with the points'
    width factors (:attr:`inbetweener.core.drawing.Drawing.widths`) they make the stroke's
    width profile (:mod:`inbetweener.backends.weight`). A stroke with neither is drawn as
    a plain stroke of ``width``."""

    width: float = DEFAULT_WIDTH
    color: RGBA = _DEFAULT_RGBA
    fill: RGBA | None = None
    curve: Method = DEFAULT_CURVE
    marks: bool = False
    fill_rule: FillRule = "nonzero"
    dash: tuple[float, ...] = ()
    dash_offset: float = 0.0
    cap: LineCap = "round"
    join: LineJoin = "round"
    taper_start: float = 0.0
    taper_end: float = 0.0

    @property
    def tapered(self) -> bool:
        return self.taper_start > 0 or self.taper_end > 0


# The wireframe of a turning head (SPEC section 6), when the scene names no grid style.
GRID_STYLE = Style(width=1.0, color=(0.45, 0.5, 0.6, 1.0), curve="polyline")
