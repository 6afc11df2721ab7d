"""SVG import: drawings of typed points from vector drawings (SPEC section 1, beyond the paper).

:func:`import_svg` reads a file safely (:mod:`inbetweener.formats.svg_read`), turns every
subpath into a stroke and fits the fewest typed points that redraw it within a tolerance
(:mod:`inbetweener.formats.svg_fit`). Inkscape layers become separate named drawings (an
animator draws key 1 and key 2 as two layers); the paint becomes styles. :func:`svg_scene`
writes a scene document from an import (the layers held, or drawn as keys and inbetweened),
and :func:`write_import` does both for the command line, writing atomically.

Units: coordinates, widths and the tolerance are in the user units of the outermost
viewport (CSS pixels, 96 per inch), the units of the canvas; they are the file's own user
units when it has no ``viewBox`` or one of the same size as its ``width``/``height``.

Holes: the filled subpaths of one element become consecutive closed strokes of one
compound fill (:attr:`inbetweener.frame.Layer.compound`, in :attr:`SvgImport.compound`)
with the element's fill rule, so an outline inside another cuts a hole where the rule says
(evenodd, or nonzero with the inner loop drawn the other way). An open subpath that is
filled becomes a closed fill-only stroke plus the open stroke.

What does not carry over is said, one line per kind, in :attr:`SvgImport.warnings` (and by
the command): images are left out (counted in :attr:`SvgImport.skipped`), text is drawn as
the outlines of its glyphs in the fonts at hand (skia's; ``<tspan>`` lines placed by their
own ``x`` and ``y``; a ``<tspan>`` or ``<textPath>`` placed after other glyphs is left out),
clip paths are applied to the geometry (:mod:`inbetweener.formats.svg_clip`), and masks,
filters, markers, patterns, dash arrays in units not read (drawn solid), ``paint-order``
and non-uniform scales of a stroke's width are approximated or left out (counted in
:attr:`SvgImport.approximated`), and so are gradients, painted in the mean of their stops.
Dashes, caps and joins are the strokes' styles (SVG's defaults: butt caps, miter joins).
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .._types import ComplexArray
from ..core.align import Alignment
from ..core.drawing import Drawing
from ..core.smooth import DEFAULT_METHOD, METHODS, Method
from ..errors import OptionError
from ..frame import Layer
from ..style import RGBA, Style
from .atomic import write_text_atomic
from .drawing_json import drawing_to_json
from .jsonio import FormatError, dumps_readable
from .svg_read import SvgDocument, SvgShape, read_svg

__all__ = ["ImportSummary", "SvgImport", "import_svg", "svg_scene", "write_import"]


SCENE_FORMAT = "inbetweener/scene"
SCENE_VERSION = 2
DEFAULT_TOLERANCE = 0.5
# Decimals of the coordinates written to files (well below any useful tolerance).
_DECIMALS = 3
# What the scene model accepts (scene/model.py's StyleModel.width and fields.Name): a scene
# file written here loads, with what had to change said.
_SCENE_MAX_WIDTH = 1000.0
_SCENE_MAX_NAME = 100


@dataclass(frozen=True)
class SvgImport:
    """What an SVG file became: named drawings, one style per stroke of each, the canvas
    (width, height) and, per drawing, the achieved error of the fit (the largest distance
    between the file's curves and our redraw, in canvas units) and of each stroke."""

    source: str
    canvas: tuple[float, float]
    drawings: dict[str, Drawing]
    styles: dict[str, tuple[Style, ...]]
    errors: dict[str, float]
    stroke_errors: dict[str, tuple[float, ...]]
    tolerance: float
    method: str
    skipped: dict[str, int]
    compound: dict[str, tuple[int, ...]] = field(default_factory=dict)
    approximated: dict[str, int] = field(default_factory=dict)
    # The paper: a first shape that only fills the whole canvas (not a stroke).
    background: RGBA | None = None

    @property
    def warnings(self) -> tuple[str, ...]:
        """One line per kind of what is not drawn as a browser draws it, naming the file and
        how many elements (no line when everything is)."""
        left = [f"{n} {tag} element{'s' if n > 1 else ''} (left out)" for tag, n in
                sorted(self.skipped.items())]  # fmt: skip
        left += [f"{n} × {what}" for what, n in sorted(self.approximated.items())]
        return tuple(f"{self.source}: warning: not as drawn: {what}" for what in left)

    def layers(self) -> tuple[Layer, ...]:
        """The drawings as the layers of one frame (bottom to top), with their styles and
        compound fills: what the file shows."""
        return tuple(
            Layer(d, self.styles[n], name=n, compound=self.compound.get(n, ()))
            for n, d in self.drawings.items()
        )

    @property
    def error(self) -> float:
        """The largest achieved error over all drawings."""
        return max(self.errors.values(), default=0.0)


def _check_options(tolerance: float, method: str, corner_angle: float) -> Method:
    tol = float(tolerance)
    if not (math.isfinite(tol) and tol > 0):
        raise OptionError(f"tolerance: expected a positive number of units, got {tolerance!r}")
    if method not in METHODS:
        raise OptionError(f"method: unknown curve {method!r}; expected one of {', '.join(METHODS)}")
    if not (math.isfinite(corner_angle) and 0 < corner_angle < 180):
        raise OptionError(f"corner_angle: expected degrees in (0, 180), got {corner_angle!r}")
    return method


def _area(ctrl: ComplexArray) -> float:
    """Area enclosed by an outline's nodes (closing it straight), by the shoelace formula."""
    z = np.append(ctrl[:, 0], ctrl[-1, 3])
    return float(abs((z.conjugate() * np.roll(z, -1)).imag.sum()) / 2)


_Outline = tuple[ComplexArray, bool, Style, bool]


def _outlines(shape: SvgShape, method: Method, tol: float) -> list[_Outline]:
    """The strokes of one shape with their styles, and whether each is in the shape's
    compound fill (see the module docstring for fills): the filled ones first, in the
    file's order, then the open strokes, as SVG paints the fill under the stroke."""
    filled: list[tuple[ComplexArray, float]] = []
    hollow: list[ComplexArray] = []
    rest: list[ComplexArray] = []
    ink = shape.stroke or (0.0, 0.0, 0.0, 1.0)
    for ctrl, closed in shape.subpaths:
        fills = shape.fill is not None and (closed or _area(ctrl) > tol * tol)
        if closed and fills:
            filled.append((ctrl, shape.width))
        elif closed:
            if shape.stroke is not None:
                hollow.append(ctrl)
        else:
            if fills:
                filled.append((ctrl, 0.0))
            if shape.stroke is not None:
                rest.append(ctrl)
    compound = len(filled) > 1
    rule = shape.fill_rule if compound else "nonzero"
    pen = Style(shape.width, ink, None, method)
    if shape.stroke is not None:
        pen = dataclasses.replace(
            pen, dash=shape.dash, dash_offset=shape.dash_offset, cap=shape.cap, join=shape.join
        )
    out: list[_Outline] = [
        (ctrl, True, dataclasses.replace(pen, width=w, fill=shape.fill, fill_rule=rule), compound)
        for ctrl, w in filled
    ]
    out += [(ctrl, True, pen, False) for ctrl in hollow]
    out += [(ctrl, False, pen, False) for ctrl in rest]
    return out


def _compound(groups: list[int | None]) -> tuple[int, ...]:
    """:attr:`Layer.compound` from each kept stroke's shape number (None: filled alone)."""
    out: list[int] = []
    for i, g in enumerate(groups):
        joins = g is not None and i > 0 and groups[i - 1] == g
        out.append(out[-1] if joins else i)
    return tuple(out) if any(c != i for i, c in enumerate(out)) else ()


def _drawing_of_shapes(doc: SvgDocument) -> tuple[list[str], list[str]]:
    """Each shape's drawing, and the drawings in the order they paint (bottom to top).

    A shape in an Inkscape layer belongs to that layer's drawing; the shapes outside every
    layer to one named after the file. Where those come between layers (a card's figures
    after its layer of paper), each run of them is a drawing of its own (``stem``,
    ``stem 2``, ...) so that it paints over the layers before it and under those after,
    as in the file; the drawings are in the order of their first shapes.
    """
    stem = Path(doc.source).stem or "drawing"
    used = set(doc.layers)
    runs: list[str] = []

    def fresh() -> str:
        name, n = stem, 2
        while name in used:
            name, n = f"{stem} {n}", n + 1
        used.add(name)
        return name

    of_shape: list[str] = []
    previous: str | None = None
    for shape in doc.shapes:
        if shape.layer is not None:
            name = shape.layer
        elif previous is not None and previous in runs:
            name = previous
        else:
            name = fresh()
            runs.append(name)
        of_shape.append(name)
        previous = name
    order = list(dict.fromkeys(of_shape))
    return of_shape, order


def import_svg(
    path: str | os.PathLike[str],
    *,
    tolerance: float = DEFAULT_TOLERANCE,
    method: str = DEFAULT_METHOD,
    corner_angle: float = 10.0,
) -> SvgImport:
    """Read an SVG file into drawings of typed points (one per Inkscape layer, or one).

    Each subpath becomes a stroke (a closed subpath a closed stroke); nodes where the
    tangent turns by more than ``corner_angle`` degrees become ``corner`` points. The points
    are the fewest we find such that the parabolic tangents and the curve generator
    ``method`` (a name in :data:`inbetweener.core.smooth.METHODS`) redraw every curve within
    ``tolerance`` canvas units; :attr:`SvgImport.errors` reports what was achieved.

    Raises :class:`FormatError` for files that cannot be read safely (naming the file and the
    element) and :class:`OptionError` for bad options.
    """
    from .svg_fit import fit_outlines

    curve = _check_options(tolerance, method, corner_angle)
    doc = read_svg(path)
    of_shape, names = _drawing_of_shapes(doc)
    drawings: dict[str, Drawing] = {}
    styles: dict[str, tuple[Style, ...]] = {}
    errors: dict[str, float] = {}
    stroke_errors: dict[str, tuple[float, ...]] = {}
    compound: dict[str, tuple[int, ...]] = {}
    for name in names:
        parts: list[_Outline] = []
        groups: list[int | None] = []
        for k, shape in enumerate(doc.shapes):
            if of_shape[k] != name:
                continue
            for o in _outlines(shape, curve, float(tolerance)):
                parts.append(o)
                groups.append(k if o[3] else None)
        if not parts:
            continue
        try:
            fit = fit_outlines(
                [(c, closed) for c, closed, _, _ in parts],
                tolerance=float(tolerance),
                method=curve,
                corner_angle=corner_angle,
            )
        except ValueError:  # every outline of this layer has zero length
            continue
        drawings[name] = fit.drawing
        styles[name] = tuple(parts[k][2] for k in fit.kept)
        runs = _compound([groups[k] for k in fit.kept])
        if runs:
            compound[name] = runs
        errors[name] = fit.error
        stroke_errors[name] = tuple(float(e) for e in fit.errors)
    if not drawings:
        found = ", ".join(f"{n} {tag}" for tag, n in sorted(doc.skipped.items()))
        raise FormatError(
            f"{doc.source}: nothing to import: no visible path or shape with a stroke or a "
            f"fill (images are not imported{'; the file has ' + found if found else ''})"
        )
    return SvgImport(
        source=doc.source,
        canvas=doc.canvas,
        drawings=drawings,
        styles=styles,
        errors=errors,
        stroke_errors=stroke_errors,
        tolerance=float(tolerance),
        method=method,
        skipped=dict(doc.skipped),
        compound=compound,
        approximated=dict(doc.approximated),
        background=doc.background,
    )


# -- scene documents ------------------------------------------------------------------------


def _hex(rgba: RGBA) -> str:
    r, g, b, a = (min(max(round(c * 255), 0), 255) for c in rgba)
    return f"#{r:02x}{g:02x}{b:02x}" + (f"{a:02x}" if a < 255 else "")


def _style_json(style: Style) -> dict[str, Any]:
    """A style as the scene file writes it (what is the default left out)."""
    out: dict[str, Any] = {
        "width": round(style.width, _DECIMALS),
        "color": _hex(style.color),
        "fill": _hex(style.fill) if style.fill is not None else None,
        "curve": style.curve,
    }
    if style.fill_rule != "nonzero":
        out["fill_rule"] = style.fill_rule
    if style.dash:
        out["dash"] = [round(v, _DECIMALS) for v in style.dash]
        if style.dash_offset:
            out["dash_offset"] = round(style.dash_offset, _DECIMALS)
    if style.cap != "round":
        out["cap"] = style.cap
    if style.join != "round":
        out["join"] = style.join
    return out


def _rows(drawing: Drawing) -> list[list[Any]]:
    return [[round(x, _DECIMALS), round(y, _DECIMALS), k] for x, y, k in drawing.rows()]


def _runs(compound: tuple[int, ...]) -> list[list[int]]:
    """A drawing's ``compound`` (scene files) from :attr:`Layer.compound`: the runs of
    strokes filled as one path."""
    runs: dict[int, list[int]] = {}
    for i, first in enumerate(compound):
        runs.setdefault(first, []).append(i)
    return [run for run in runs.values() if len(run) > 1]


def _drawing_json(
    drawing: Drawing,
    styles: tuple[Style, ...],
    names: dict[Style, str],
    compound: tuple[int, ...] = (),
) -> dict[str, Any]:
    own = [names[s] for s in styles]
    common = Counter(own).most_common(1)[0][0] if own else None
    out: dict[str, Any] = {
        "points": _rows(drawing),
        "closed": [i for i, c in enumerate(drawing.closed) if c],
        "style": common,
        "stroke_styles": {str(i): n for i, n in enumerate(own) if n != common},
    }
    runs = [r for r in _runs(compound) if all(drawing.closed[i] for i in r)]
    if runs:
        out["compound"] = runs
    return out


def _key_points(keys: list[Drawing]) -> tuple[int, int]:
    """Base (point 0) and tip (the point farthest from it in the first key)."""
    first = keys[0].points
    return int(np.argmax(np.hypot(*(first - first[0]).T))), 0


def aligned_keys(
    imported: SvgImport, *, turn: float | None = None
) -> tuple[list[str], list[Drawing], list[tuple[Style, ...]], list[Alignment]]:
    """The drawings in order, made to correspond point by point (automatic correspondence:
    strokes paired, loops turned to match, then resampled), with their styles reordered,
    and the alignment of each later key with the first (its ``turn``, ``scale`` and the
    ``rivals``). ``turn`` (degrees): prefer, for every later key, the match nearest that
    turn from the first key (a symmetric figure fits itself several ways; default: the
    smallest turn)."""
    from ..core.align import align
    from ..core.drawing import DrawingError

    names = list(imported.drawings)
    if len(names) < 2:
        raise FormatError(
            f"{imported.source}: drawing keys needs two or more layers; the file has "
            f"{len(names)} drawing ({', '.join(names)})"
        )
    ref = imported.drawings[names[0]]
    keys: list[Drawing] = []
    orders: list[list[int]] = []
    found: list[Alignment] = []
    for name in names[1:]:
        other = imported.drawings[name]
        try:
            al = align(ref, other, auto=True, tolerance=imported.tolerance / 4, turn=turn)
        except DrawingError as exc:
            raise FormatError(
                f"{imported.source}: layers {names[0]!r} ({len(ref.strokes)} strokes) and "
                f"{name!r} ({len(other.strokes)} strokes) cannot be the keys of one shot: "
                f"{exc}; to keep each layer a layer of its own, import with --scene --layers"
            ) from None
        ref = al.start
        keys.append(al.end)
        orders.append(list(al.end_strokes))
        found.append(al)
    # Keys aligned early are aligned again with the final reference (which kept their
    # points where the counts already agreed), so that every key corresponds to every other.
    final = [ref] + [align(ref, k, tolerance=imported.tolerance / 4).end for k in keys]
    first_styles = imported.styles[names[0]]
    styles = [first_styles] + [
        tuple(imported.styles[n][s] for s in order)
        for n, order in zip(names[1:], orders, strict=True)
    ]
    return names, final, styles, found


def _turn_notes(names: list[str], found: list[Alignment]) -> list[str]:
    """One line per later key: the turn and scale it was matched at, and its rivals."""
    out = []
    for name, al in zip(names[1:], found, strict=True):
        line = f"{name}: matched to {names[0]} turned {al.turn:.1f}° (scale {al.scale:.3g})"
        if al.rivals:
            others = ", ".join(f"{deg:.1f}°" for deg, _ in al.rivals)
            line += f"; fitting about as well: {others} (choose one with --turn DEGREES)"
        out.append(line)
    return out


def _scene_names(names: list[str], notes: list[str]) -> list[str]:
    """Layer labels as scene names (at most 100 characters, unique): a longer one is cut,
    and a note says so."""
    out: list[str] = []
    for name in names:
        if len(name) <= _SCENE_MAX_NAME:
            out.append(name)
            continue
        short, n = name[:_SCENE_MAX_NAME], 2
        while short in out or short in names:
            tail = f" {n}"
            short, n = name[: _SCENE_MAX_NAME - len(tail)] + tail, n + 1
        notes.append(
            f"layer {name[:40]}…: its label of {len(name)} characters is longer than a scene "
            f"name may be ({_SCENE_MAX_NAME}); written as {short[:40]}…"
        )
        out.append(short)
    return out


def svg_scene(
    imported: SvgImport, *, keys: bool = False, frames: int = 12, turn: float | None = None
) -> dict[str, Any]:
    """A scene document (format version 2) from an import.

    Without ``keys``, every drawing is a layer of its own, held for ``frames`` frames (the
    layers composite like the file's). With ``keys``, the drawings (two or more layers) are
    key drawings in layer order: they are aligned so that they correspond, and one layer
    holds a Type I shot through them, moving the whole picture with its base (point 0) and
    tip (the point farthest from it), with no paths drawn: Type I moves them as the keys'
    similarity implies, about its fixed point (``paths_about``; SPEC section 4: a turning
    figure keeps its size, where straight paths from key to key shrank it mid-shot);
    ``turn`` as in :func:`aligned_keys`.
    """
    return _svg_scene(imported, keys=keys, frames=frames, turn=turn)[0]


def _svg_scene(
    imported: SvgImport, *, keys: bool, frames: int, turn: float | None
) -> tuple[dict[str, Any], list[str]]:
    """:func:`svg_scene`, and what the alignment found (lines for a command to print)."""
    notes: list[str] = []
    width, height = (math.ceil(v) for v in imported.canvas)
    paper = _hex(imported.background)[:7] if imported.background is not None else "#ffffff"
    if width > 16384 or height > 16384:
        raise FormatError(
            f"{imported.source}: <svg>: canvas {width} × {height}; scenes allow up to "
            "16384 × 16384 pixels"
        )
    if keys:
        names, drawings, per_stroke, found = aligned_keys(imported, turn=turn)
        notes = _turn_notes(names, found)
        # Every frame is drawn in the first key's stroke order, so its holes are every key's.
        holes = [imported.compound.get(names[0], ())] * len(names)
    else:
        names = list(imported.drawings)
        drawings = [imported.drawings[n] for n in names]
        per_stroke = [imported.styles[n] for n in names]
        holes = [imported.compound.get(n, ()) for n in names]
    names = _scene_names(names, notes)
    style_names: dict[Style, str] = {}
    for styles in per_stroke:
        for st in styles:
            style_names.setdefault(st, f"style{len(style_names) + 1}")
    styles_json = {n: _style_json(st) for st, n in style_names.items()}
    for n, entry in styles_json.items():
        if entry["width"] > _SCENE_MAX_WIDTH:
            notes.append(
                f"{n}: stroke width {entry['width']:g} is more than a scene allows; written as "
                f"{_SCENE_MAX_WIDTH:g}"
            )
            entry["width"] = _SCENE_MAX_WIDTH
    doc: dict[str, Any] = {
        "format": SCENE_FORMAT,
        "version": SCENE_VERSION,
        "canvas": {"width": width, "height": height, "fps": 12, "background": paper},
        "styles": styles_json,
        "drawings": {
            n: _drawing_json(d, st, style_names, h)
            for n, d, st, h in zip(names, drawings, per_stroke, holes, strict=True)
        },
        "paths": {},
    }
    if not keys:
        doc["layers"] = [
            {"name": n, "shots": [{"kind": "hold", "drawing": n, "frames": frames}]} for n in names
        ]
        return doc, notes
    tip, base = _key_points(drawings)
    part = {"first": 0, "last": len(drawings[0]) - 1, "tip": tip, "base": base}
    # Keys drawn separately say nothing of how the figure travels but the similarity
    # between them: every point moves as that similarity carried evenly (about its fixed
    # point), where a rig's default (the centre moving straight) swings the figure off it.
    shot = {
        "kind": "type1", "keys": names, "frames": frames, "parts": [part],
        "paths_about": "fixed_point",
    }  # fmt: skip
    doc["layers"] = [{"name": "keys", "shots": [shot]}]
    return doc, notes


# -- for the command line -------------------------------------------------------------------


@dataclass(frozen=True)
class ImportSummary:
    """What :func:`write_import` wrote: the output file, and per drawing its points,
    strokes and achieved error (canvas units)."""

    source: str
    output: str
    scene: bool
    tolerance: float
    keys: bool
    drawings: dict[str, tuple[int, int, float]]
    # Keys: the turn each later key was matched at, and the turns that fit about as well.
    notes: tuple[str, ...] = ()
    # What of the file is not drawn as a browser draws it (SvgImport.warnings).
    warnings: tuple[str, ...] = ()

    def lines(self) -> list[str]:
        """What of the file is not as drawn, then one line per drawing (and per later key,
        how it was matched), for a command."""
        return (
            list(self.warnings)
            + [
                f"{name}: {pts} points in {strokes} strokes, error {err:.3g} "
                f"(tolerance {self.tolerance:g})"
                for name, (pts, strokes, err) in self.drawings.items()
            ]
            + list(self.notes)
        )


def write_import(
    path: str | os.PathLike[str],
    out: str | os.PathLike[str],
    *,
    scene: bool = False,
    keys: bool | None = False,
    tolerance: float = DEFAULT_TOLERANCE,
    method: str = DEFAULT_METHOD,
    turn: float | None = None,
) -> ImportSummary:
    """Import ``path`` and write ``out`` atomically: a drawing file (a file with a single
    drawing), or with ``scene`` a scene file (``keys``: the layers as keys, see
    :func:`svg_scene`; None: keys when there are two layers or more). Returns what was
    written, with the achieved errors (and for keys, the turns they were matched at;
    ``turn``: see :func:`aligned_keys`)."""
    notes: list[str] = []
    imported = import_svg(path, tolerance=tolerance, method=method)
    if keys is None:
        keys = scene and len(imported.drawings) >= 2
    if scene or keys:
        doc, notes = _svg_scene(imported, keys=keys, frames=12, turn=turn)
        text = dumps_readable(doc)
    else:
        if len(imported.drawings) != 1:
            raise OptionError(
                f"{imported.source} has {len(imported.drawings)} layers "
                f"({', '.join(imported.drawings)}); a drawing file holds one: write a scene"
            )
        (drawing,) = imported.drawings.values()
        obj = drawing_to_json(drawing)
        obj["points"] = _rows(drawing)
        text = dumps_readable(obj)
    write_text_atomic(out, text)
    return ImportSummary(
        source=imported.source,
        output=str(out),
        scene=scene or keys,
        keys=keys,
        tolerance=imported.tolerance,
        drawings={
            n: (len(d), len(d.strokes), imported.errors[n]) for n, d in imported.drawings.items()
        },
        notes=tuple(notes),
        warnings=imported.warnings,
    )
