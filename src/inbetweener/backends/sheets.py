"""Animator's sheets: a contact sheet of all frames, and an onion-skin sheet.

The contact sheet lays the frames out in a grid with their numbers (drawn with a small
stroke font, so they need no system fonts and plot as well as they print). The onion skin
overlays every frame: keys dark, inbetweens light, motion paths in blue.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Sequence

import numpy as np

from .._types import FloatArray
from ..frame import Frame, restyle
from ..style import Style
from .pen import Pen, Transform, draw_frame

__all__ = ["contact_layout", "draw_contact_sheet", "draw_onion_skin", "label_strokes"]


# A seven-segment stroke font on a 4 × 6 grid (y down), one list of polylines per digit.
_SEGMENTS: dict[str, list[list[tuple[int, int]]]] = {
    "0": [[(0, 0), (4, 0), (4, 6), (0, 6), (0, 0)]],
    "1": [[(1, 1), (2, 0), (2, 6)]],
    "2": [[(0, 0), (4, 0), (4, 3), (0, 3), (0, 6), (4, 6)]],
    "3": [[(0, 0), (4, 0), (4, 6), (0, 6)], [(0, 3), (4, 3)]],
    "4": [[(0, 0), (0, 3), (4, 3)], [(4, 0), (4, 6)]],
    "5": [[(4, 0), (0, 0), (0, 3), (4, 3), (4, 6), (0, 6)]],
    "6": [[(4, 0), (0, 0), (0, 6), (4, 6), (4, 3), (0, 3)]],
    "7": [[(0, 0), (4, 0), (1, 6)]],
    "8": [[(0, 0), (4, 0), (4, 6), (0, 6), (0, 0)], [(0, 3), (4, 3)]],
    "9": [[(4, 3), (0, 3), (0, 0), (4, 0), (4, 6), (0, 6)]],
}
LABEL_STYLE = Style(width=1.5, color=(0.25, 0.25, 0.3, 1.0))
PATH_STYLE = Style(width=1.5, color=(0.11, 0.44, 0.72, 1.0))
INBETWEEN_OPACITY = 0.22


def label_strokes(text: str, *, x: float, y: float, height: float) -> list[FloatArray]:
    """Polylines spelling the digits of ``text`` with their top-left corner at (x, y)."""
    unit = height / 6.0
    out: list[FloatArray] = []
    for k, ch in enumerate(text):
        for seg in _SEGMENTS.get(ch, []):
            pts = np.array(seg, dtype=np.float64) * unit
            out.append(pts + np.array([x + k * 6 * unit, y]))
    return out


@dataclasses.dataclass(frozen=True)
class ContactLayout:
    columns: int
    rows: int
    cell: tuple[float, float]
    size: tuple[int, int]
    label_height: float

    def transform(self, k: int, scene_size: tuple[float, float]) -> Transform:
        col, row = k % self.columns, k // self.columns
        cw, ch = self.cell
        pad = 0.04 * cw
        scale = min(
            (cw - 2 * pad) / scene_size[0], (ch - 2 * pad - self.label_height * 1.6) / scene_size[1]
        )
        return Transform(scale, col * cw + pad, row * ch + pad)


def contact_layout(
    count: int, scene_size: tuple[float, float], *, cell_width: float = 240.0
) -> ContactLayout:
    columns = max(1, math.ceil(math.sqrt(count * scene_size[1] / scene_size[0])))
    columns = min(columns, count)
    rows = math.ceil(count / columns)
    label = 0.07 * cell_width
    cell = (cell_width, cell_width * scene_size[1] / scene_size[0] + label * 1.6)
    return ContactLayout(
        columns, rows, cell, (round(columns * cell[0]), round(rows * cell[1])), label
    )


def draw_contact_sheet(
    frames: Sequence[Frame],
    pen: Pen,
    layout: ContactLayout,
    *,
    scene_size: tuple[float, float],
    tolerance_px: float = 0.3,
    border: Style | None = None,
) -> None:
    """Every frame in its cell, with a thin border and its (1-based) number below."""
    for k, frame in enumerate(frames):
        tr = layout.transform(k, scene_size)
        x0, y0 = tr.dx, tr.dy
        x1, y1 = x0 + scene_size[0] * tr.scale, y0 + scene_size[1] * tr.scale
        if border is not None:
            pen.begin(border)
            pen.polyline(np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]), False)
        # What stands outside the canvas stays out of the neighbouring cells; line widths
        # shrink with the thumbnail, but not below a readable hairline.
        pen.push_clip(x0, y0, x1, y1)
        draw_frame(frame, pen, tolerance=tolerance_px, transform=tr, min_width=0.75)
        pen.pop_clip()
        text = str(frame.index + 1)
        y_label = tr.dy + scene_size[1] * tr.scale + 0.4 * layout.label_height
        pen.begin(
            dataclasses.replace(LABEL_STYLE, color=(0.8, 0.1, 0.1, 1.0))
            if frame.is_key
            else LABEL_STYLE
        )
        for line in label_strokes(text, x=tr.dx, y=y_label, height=layout.label_height):
            pen.polyline(line, False)


def _strokes_only(style: Style) -> Style:
    return dataclasses.replace(style, fill=None, marks=False)


def draw_onion_skin(
    frames: Iterable[Frame],
    paths: Sequence[FloatArray],
    pen: Pen,
    *,
    transform: Transform,
    tolerance: float,
) -> None:
    """The onion skin: the motion ``paths`` (scene units) in blue, then every frame as it
    comes, strokes only: inbetweens light, and the keys dark on top of them all
    (``tolerance`` in output units). Only the keys are held back, so a long shot streams."""
    for line in paths:
        pen.push_group(0.9)
        pen.begin(PATH_STYLE)
        pen.polyline(transform.apply(line), False)
        pen.pop_group()
    keys: list[Frame] = []
    for frame in frames:
        if frame.is_key:
            keys.append(frame)
            continue
        pen.push_group(INBETWEEN_OPACITY)
        draw_frame(restyle(frame, _strokes_only), pen, tolerance=tolerance, transform=transform)
        pen.pop_group()
    for frame in keys:
        draw_frame(restyle(frame, _strokes_only), pen, tolerance=tolerance, transform=transform)
