"""Pen-plotter output: HPGL, G-code and plotter SVG in millimetres (SPEC section 7).

The pen follows the point kinds: it goes down at each stroke's ``start`` and up at its
``end`` (a closed stroke returns to its start first). Pictures are fitted to a paper size
with margins; devices and papers are data (``data/plotters.json``), not code.
"""

from __future__ import annotations

import json
import logging
import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import cache
from importlib import resources
from typing import Any

import numpy as np

from .._types import FloatArray
from ..errors import OptionError
from ..frame import Frame
from ..style import Style
from .pen import BasePen, Transform, draw_frame, fit_transform
from .svg import _num, svg_colour

__all__ = ["PlotterSetup", "devices", "gcode", "hpgl", "paper_size", "plotter_svg"]

logger = logging.getLogger(__name__)


@cache
def _data() -> dict[str, Any]:
    text = resources.files("inbetweener").joinpath("data/plotters.json").read_text("utf-8")
    data: dict[str, Any] = json.loads(text)
    return data


def devices() -> dict[str, dict[str, Any]]:
    return dict(_data()["devices"])


def paper_size(name: str, *, portrait: bool = False) -> tuple[float, float]:
    papers = _data()["papers"]
    if name.lower() not in papers:
        raise ValueError(f"unknown paper {name!r}; expected one of {', '.join(papers)}")
    w, h = papers[name.lower()]
    return (min(w, h), max(w, h)) if portrait else (max(w, h), min(w, h))


@dataclass(frozen=True)
class PlotterSetup:
    """Paper (mm), margin (mm), device profile name, and the curve tolerance (mm)."""

    paper: str = "a4"
    portrait: bool = False
    margin: float = 10.0
    device: str = "hpgl"
    tolerance: float = 0.05

    def check(self) -> None:
        """Refuse a paper, device or margin that cannot be plotted, naming the option."""
        try:
            w, h = paper_size(self.paper, portrait=self.portrait)
        except ValueError as exc:
            raise OptionError(f"paper: {exc}") from None
        if self.device not in devices():
            raise OptionError(
                f"plotter: unknown profile {self.device!r}; known: {', '.join(devices())}"
            )
        if not (math.isfinite(self.margin) and 0 <= self.margin < min(w, h) / 2):
            raise OptionError(
                f"margin: {self.margin:g} mm leaves nothing to draw on {self.paper} "
                f"({w:g} x {h:g} mm); use less than {min(w, h) / 2:g} mm"
            )

    def profile(self, language: str) -> dict[str, Any]:
        all_devices = devices()
        name = self.device if self.device in all_devices else language
        if language == "gcode" and all_devices.get(name, {}).get("language") != "gcode":
            name = "gcode-z"
        if name not in all_devices:
            raise ValueError(f"unknown plotter {self.device!r}; known: {', '.join(all_devices)}")
        return all_devices[name]

    def transform(self, canvas: tuple[float, float], *, flip_y: bool) -> Transform:
        return fit_transform(
            canvas,
            paper_size(self.paper, portrait=self.portrait),
            margin=self.margin,
            flip_y=flip_y,
        )


@dataclass
class StrokeCollector(BasePen):
    """Collects each stroke's polyline (in output units) with its style."""

    strokes: list[tuple[Style, FloatArray]] = field(default_factory=list)
    _pts: list[tuple[float, float]] = field(default_factory=list)

    def begin(self, style: Style) -> None:
        self.style = style

    def polyline(self, points: FloatArray, closed: bool) -> None:
        self.strokes.append((self.style, np.asarray(points, dtype=np.float64)))

    def weighted_polyline(self, points: FloatArray, widths: FloatArray, closed: bool) -> None:
        """A pen cannot vary its width: the centre line, and a warning, once."""
        _say_no_weight()
        self.polyline(points, closed)

    def move_to(self, x: float, y: float) -> None:
        self._pts = [(x, y)]

    def line_to(self, x: float, y: float) -> None:
        self._pts.append((x, y))

    def close_path(self) -> None:
        self._pts.append(self._pts[0])
        self.end_path()

    def end_path(self) -> None:
        self.strokes.append((self.style, np.array(self._pts)))


@cache
def _say_no_weight() -> None:
    logger.warning(
        "line weight: a plotter's pen cannot vary its width; strokes with a width profile "
        "(width factors, tapered ends) are plotted as their centre lines"
    )


def _collect(frame: Frame, transform: Transform, tolerance_mm: float) -> StrokeCollector:
    pen = StrokeCollector()
    draw_frame(frame, pen, tolerance=tolerance_mm, transform=transform)
    return pen


def hpgl(frames: Iterable[Frame], *, canvas: tuple[float, float], setup: PlotterSetup) -> str:
    """HPGL: IN, SP, then PU to each stroke's start, PD through it, PU at its end.

    Device units are 40 per mm, the origin at the paper's lower left (y up). Frames after
    the first begin with PG (advance the page).
    """
    profile = setup.profile("hpgl")
    units = float(profile.get("units_per_mm", 40))
    transform = setup.transform(canvas, flip_y=True)
    out = ["IN;", f"SP{int(profile.get('pen', 1))};"]
    for k, frame in enumerate(frames):
        if k:
            out.append("PG;")
        for _, line in _collect(frame, transform, setup.tolerance).strokes:
            far = float(np.abs(line).max()) * units
            if not far < 2**31:  # HPGL devices address 32-bit units at most
                raise OptionError(
                    f"frame {frame.index + 1}: a point lies {far / units:.3g} mm from the "
                    "paper's corner, beyond what HPGL can address"
                )
            dev = np.rint(line * units).astype(np.int64)
            # Drop repeated device points: the pen would only dwell.
            keep = np.concatenate([[True], np.any(dev[1:] != dev[:-1], axis=1)])
            dev = dev[keep]
            out.append(f"PU{dev[0, 0]},{dev[0, 1]};")
            if len(dev) > 1:
                out.append("PD" + ",".join(f"{x},{y}" for x, y in dev[1:].tolist()) + ";")
            else:
                out.append(f"PD{dev[0, 0]},{dev[0, 1]};")
            out.append("PU;")
    out.append("SP0;")
    return "\n".join(out) + "\n"


def gcode(frames: Iterable[Frame], *, canvas: tuple[float, float], setup: PlotterSetup) -> str:
    """G-code for pen plotters: millimetres, absolute; pen lift by Z or by servo commands."""
    p = setup.profile("gcode")
    transform = setup.transform(canvas, flip_y=True)
    if p.get("lift", "z") == "z":
        up = [f"G0 Z{_num(p.get('z_up', 5.0))}"]
        down = [f"G1 Z{_num(p.get('z_down', 0.0))} F{int(p.get('feed_z', 1200))}"]
    else:
        dwell = f"G4 P{_num(p.get('dwell', 0.15))}"
        up = [str(p.get("pen_up", "M3 S30")), dwell]
        down = [str(p.get("pen_down", "M3 S90")), dwell]
    draw, travel = int(p.get("feed_draw", 3000)), int(p.get("feed_travel", 6000))
    out = ["; inbetweener pen-plotter G-code", "G21 ; millimetres", "G90 ; absolute", *up]
    for k, frame in enumerate(frames):
        out.append(f"; frame {frame.index + 1}" + (" (new sheet)" if k else ""))
        if k:
            out.append("M0 ; change paper, then resume")
        for _, line in _collect(frame, transform, setup.tolerance).strokes:
            out.append(f"G0 X{line[0, 0]:.3f} Y{line[0, 1]:.3f} F{travel}")
            out.extend(down)
            out.extend(f"G1 X{x:.3f} Y{y:.3f} F{draw}" for x, y in line[1:].tolist())
            out.extend(up)
    out += ["G0 X0 Y0", "M2"]
    return "\n".join(out) + "\n"


def plotter_svg(
    frames: Iterable[Frame],
    *,
    canvas: tuple[float, float],
    setup: PlotterSetup,
    layers: str = "frame",
) -> str:
    """SVG in millimetres with one Inkscape layer per frame (or per pen colour), which vpype
    and Inkscape read as layers. Strokes only: plotters draw lines, not fills."""
    transform = setup.transform(canvas, flip_y=False)
    width, height = paper_size(setup.paper, portrait=setup.portrait)
    groups: dict[str, list[str]] = {}
    for frame in frames:
        for style, line in _collect(frame, transform, setup.tolerance).strokes:
            colour, _ = svg_colour(style.color)
            key = f"frame {frame.index + 1}" if layers == "frame" else colour
            d = "M" + " L".join(f"{_num(x)},{_num(y)}" for x, y in line.tolist())
            groups.setdefault(key, []).append(
                f'  <path d="{d}" fill="none" stroke="{colour}" stroke-width="0.3"/>'
            )
    body = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        '<svg xmlns="http://www.w3.org/2000/svg" '
        'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" version="1.1" '
        f'width="{_num(width)}mm" height="{_num(height)}mm" '
        f'viewBox="0 0 {_num(width)} {_num(height)}">',
    ]
    for k, (label, paths) in enumerate(groups.items(), start=1):
        body.append(f'<g id="layer{k}" inkscape:groupmode="layer" inkscape:label="{label}">')
        body.extend(paths)
        body.append("</g>")
    body.append("</svg>")
    return "\n".join(body) + "\n"
