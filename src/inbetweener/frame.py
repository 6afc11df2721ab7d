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
    """

    drawing: Drawing
    styles: tuple[Style, ...]
    opacity: float = 1.0
    name: str = ""

    def __post_init__(self) -> None:
        if len(self.styles) != len(self.drawing.strokes):
            raise ValueError(
                f"layer {self.name!r}: {len(self.styles)} styles for "
                f"{len(self.drawing.strokes)} strokes"
            )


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
