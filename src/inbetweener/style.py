"""How strokes are inked: shared by scenes, analog figures and every backend."""

from __future__ import annotations

from dataclasses import dataclass

from .core.smooth import Method

__all__ = ["RGBA", "Style", "parse_colour"]

RGBA = tuple[float, float, float, float]


def parse_colour(text: str) -> RGBA:
    """'#rgb', '#rrggbb' or '#rrggbbaa' as (r, g, b, a) in 0..1."""
    h = text.lstrip("#")
    if len(h) == 3:
        h = "".join(c * 2 for c in h)
    if len(h) == 6:
        h += "ff"
    r, g, b, a = (int(h[i : i + 2], 16) / 255.0 for i in range(0, 8, 2))
    return (r, g, b, a)


@dataclass(frozen=True)
class Style:
    """Ink for one stroke: width in pixels, colour, and a fill for closed strokes."""

    width: float = 2.0
    color: RGBA = (0.1, 0.1, 0.1, 1.0)
    fill: RGBA | None = None
    curve: Method = "analog"
    marks: bool = False
