"""How strokes are inked: shared by scenes, analog figures and every backend."""

from __future__ import annotations

from dataclasses import dataclass

from .core.smooth import DEFAULT_METHOD, Method

__all__ = [
    "DEFAULT_BACKGROUND",
    "DEFAULT_COLOUR",
    "DEFAULT_CURVE",
    "DEFAULT_WIDTH",
    "GRID_STYLE",
    "RGBA",
    "Style",
    "parse_colour",
]

RGBA = tuple[float, float, float, float]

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
    generator through its points, and whether its read points are marked."""

    width: float = DEFAULT_WIDTH
    color: RGBA = _DEFAULT_RGBA
    fill: RGBA | None = None
    curve: Method = DEFAULT_CURVE
    marks: bool = False


# The wireframe of a turning head (SPEC section 6), when the scene names no grid style.
GRID_STYLE = Style(width=1.0, color=(0.45, 0.5, 0.6, 1.0), curve="polyline")
