"""The frame model: what a backend draws (below the backends; knows no scene file).

A :class:`Frame` is the picture at one instant of a scene: its layers bottom to top, whether
it is a key drawing, and its time. A :class:`Layer` is one drawing of typed points with a
style per stroke and an opacity. Backends draw frames through the pen protocol
(:mod:`inbetweener.backends.pen`); scenes compile to frames (:mod:`inbetweener.scene`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

from .core.drawing import Drawing
from .style import Style

__all__ = ["Frame", "Layer", "restyle"]


@dataclass(frozen=True)
class Layer:
    """One drawing of a frame: a style per stroke, and the layer's opacity (0..1).

    Opacity applies to the layer as a whole (strokes that overlap inside it do not show
    through each other), as an animator's cel would.

    ``compound`` makes holes: per stroke, the index of the first stroke of the compound
    fill it belongs to (its own index when it starts one or is filled alone); empty, every
    stroke is filled alone. The closed strokes of one compound are consecutive and filled
    as one path by the first one's fill and fill rule (an outline inside another cuts a
    hole as the rule says), then each is inked with its own style.
    """

    drawing: Drawing
    styles: tuple[Style, ...]
    opacity: float = 1.0
    name: str = ""
    compound: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        if len(self.styles) != len(self.drawing.strokes):
            raise ValueError(
                f"layer {self.name!r}: {len(self.styles)} styles for "
                f"{len(self.drawing.strokes)} strokes"
            )
        if self.compound:
            if len(self.compound) != len(self.styles):
                raise ValueError(
                    f"layer {self.name!r}: {len(self.compound)} compound entries for "
                    f"{len(self.styles)} strokes"
                )
            for i, first in enumerate(self.compound):
                if first != i and (i == 0 or first != self.compound[i - 1]):
                    raise ValueError(
                        f"layer {self.name!r}: stroke {i} joins the fill of stroke {first}; "
                        "expected its own index or the entry of the stroke before it"
                    )

    def fill_groups(self) -> list[range]:
        """The strokes in drawing order as runs: each a compound fill, or one stroke."""
        if not self.compound:
            return [range(i, i + 1) for i in range(len(self.styles))]
        out: list[range] = []
        for i, first in enumerate(self.compound):
            if first == i:
                out.append(range(i, i + 1))
            else:
                out[-1] = range(out[-1].start, i + 1)
        return out


@dataclass(frozen=True)
class Frame:
    """Frame ``index`` of a scene: its layers bottom to top, whether it is a key drawing,
    and its time in seconds."""

    index: int
    layers: tuple[Layer, ...]
    is_key: bool = False
    time: float = 0.0


def restyle(frame: Frame, change: Callable[[Style], Style]) -> Frame:
    """The same frame with ``change`` applied to every stroke's style (sheets, the CRT look)."""
    cache: dict[Style, Style] = {}

    def new(style: Style) -> Style:
        if style not in cache:
            cache[style] = change(style)
        return cache[style]

    layers = tuple(
        dataclasses.replace(layer, styles=tuple(new(s) for s in layer.styles))
        for layer in frame.layers
    )
    return dataclasses.replace(frame, layers=layers)
