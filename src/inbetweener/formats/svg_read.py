"""Reading SVG files into shapes: cubic segments, colours, widths, layers.

This is the first half of the SVG import (:mod:`inbetweener.formats.svg_import` fits typed
points to what it returns). The bytes, the XML and its structure are checked first by
:mod:`inbetweener.formats.svg_guard` (size, entities, DTDs, depth, recursive ``<use>``,
non-finite numbers); then geometry and styles are read by svgelements (imported only here,
only when needed), with transforms, ``<use>`` (of a ``<symbol>`` with a ``viewBox`` scaled
into the ``<use>``'s box, as browsers do), arcs and basic shapes applied, hidden shapes
(``visibility="hidden"``) left out, the fill rule kept, bounded too:
at most :data:`MAX_SEGMENTS` path segments, and every coordinate a finite number within
±:data:`MAX_COORDINATE` after the transforms. Every segment comes out as a cubic Bézier
(lines and quadratics exactly, arcs as svgelements' cubic approximation). Every refusal is a
:class:`FormatError` naming the file and the element.

Dashes (``stroke-dasharray``, ``stroke-dashoffset``, scaled by the transforms as the width
is), caps and joins are kept (:attr:`SvgShape.dash`, ``cap``, ``join``; SVG's defaults are
butt caps and miter joins). What the reader does not draw as a browser would is counted by
kind in :attr:`SvgDocument.approximated` (masks, filters, markers, dash arrays in units it
cannot read, drawn solid, patterns, gradients, painted in the mean colour of their stops,
``paint-order``, non-uniform scales of a stroke's width, which is their geometric mean,
clip paths it cannot apply), for the import to say so. Clip paths are applied to the
geometry (:mod:`inbetweener.formats.svg_clip`).
"""

from __future__ import annotations

import dataclasses
import io
import math
import os
import re
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from xml.etree import ElementTree as ET

import numpy as np

from .._types import ComplexArray
from ..limits import MAX_SVG_LAYERS, MAX_SVG_PATH_TOKENS, MAX_SVG_SHAPES
from ..style import LINE_CAPS, LINE_JOINS, RGBA, FillRule, LineCap, LineJoin
from .jsonio import FormatError
from .svg_clip import CLIP_REGION, Regions, clip_shape, clips_of, mark_clips, skia_rows, step_for
from .svg_guard import check_structure, describe, href, local_name, parse_xml, read_bytes
from .svg_text import flatten_text

__all__ = [
    "MAX_COORDINATE",
    "MAX_SEGMENTS",
    "SvgDocument",
    "SvgShape",
    "read_svg",
]


MAX_SEGMENTS = 500_000
MAX_COORDINATE = 1e6

_INKSCAPE_NS = "{http://www.inkscape.org/namespaces/inkscape}"
# Elements whose content is never drawn as such (clip paths are copied where they clip first,
# by svg_clip.mark_clips; we do not mask or fill with patterns).
_NOT_DRAWN = {"clipPath", "mask", "pattern", "marker", "metadata", "title", "desc"}
_GRADIENTS = {"linearGradient", "radialGradient"}
_LAYER_ID = "__inbetweener_layer_{}"
_MARKERS = ("marker", "marker-start", "marker-mid", "marker-end")


@dataclass(frozen=True)
class SvgShape:
    """One drawn element: its subpaths as (k, 4) complex arrays of cubic Bézier controls
    (P0, C1, C2, P3 per row) with a closed flag each, and its paint.

    ``stroke`` and ``fill`` are RGBA in 0..1 (alpha includes the opacities) or None;
    ``width`` is the stroke width in user units of the outermost viewport; ``fill_rule``
    is how its subpaths fill together ("nonzero" or "evenodd"); ``dash`` (lengths in the
    width's units; empty: solid), ``dash_offset``, ``cap`` and ``join`` how it is inked.
    """

    element: str
    layer: str | None
    subpaths: tuple[tuple[ComplexArray, bool], ...]
    stroke: RGBA | None
    width: float
    fill: RGBA | None
    fill_rule: FillRule = "nonzero"
    dash: tuple[float, ...] = ()
    dash_offset: float = 0.0
    cap: LineCap = "butt"
    join: LineJoin = "miter"


@dataclass(frozen=True)
class SvgDocument:
    """What the file draws: its shapes in document order, the canvas, and the layers
    (Inkscape layer names in document order; empty without layers); ``skipped`` counts the
    elements left out by tag (text, images), ``approximated`` the elements drawn otherwise
    than a browser would, by feature (see the module docstring); ``background`` the colour
    of a first shape that is only a fill covering the whole canvas (as our own SVG frames
    and many editors write the paper), which is then not a shape."""

    source: str
    canvas: tuple[float, float]
    shapes: tuple[SvgShape, ...]
    layers: tuple[str, ...]
    skipped: dict[str, int]
    approximated: dict[str, int] = field(default_factory=dict)
    background: RGBA | None = None


def _prepare(root: ET.Element) -> tuple[dict[str, str], list[str]]:
    """Drop what is never drawn, and give every Inkscape layer an id.

    Returns layer id -> drawing name (a sublayer is named ``outer/inner``; repeated names
    get `` 2``, `` 3``) and the names in document order.
    """
    parents = {id(c): p for p in root.iter() for c in p}
    for elem in list(root.iter()):
        for child in list(elem):
            if local_name(child.tag) in _NOT_DRAWN:
                elem.remove(child)
    names: dict[int, str] = {}
    layer_ids: dict[str, str] = {}
    order: list[str] = []
    used: set[str] = set()
    for k, elem in enumerate(root.iter()):
        if local_name(elem.tag) != "g" or elem.get(f"{_INKSCAPE_NS}groupmode") != "layer":
            continue
        label = (elem.get(f"{_INKSCAPE_NS}label") or elem.get("id") or f"layer {k}").strip()
        label = label or f"layer {k}"
        parent = parents.get(id(elem))
        while parent is not None and id(parent) not in names:
            parent = parents.get(id(parent))
        name = f"{names[id(parent)]}/{label}" if parent is not None else label
        base, n = name, 2
        while name in used:
            name, n = f"{base} {n}", n + 1
        used.add(name)
        names[id(elem)] = name
        ident = _LAYER_ID.format(k)
        elem.set("id", ident)  # the layer's own id is not needed: only <use> refers by id
        layer_ids[ident] = name
        order.append(name)
    return layer_ids, order


_PROPS_URL = re.compile(r"url\(\s*['\"]?#([^)'\"]+)")


def _props(elem: ET.Element) -> dict[str, str]:
    """An element's own presentation attributes and ``style`` properties (style wins)."""
    out = {local_name(k): v.strip() for k, v in elem.attrib.items()}
    for item in (elem.get("style") or "").split(";"):
        if ":" in item:
            key, value = item.split(":", 1)
            out[key.strip()] = value.strip()
    return out


def _non_uniform(transform: str) -> bool:
    """Whether a transform stretches one way more than another (beyond 1%)."""
    from svgelements import Matrix

    try:
        m = Matrix(transform)
        sv = np.linalg.svd(np.array([[m.a, m.c], [m.b, m.d]], dtype=np.float64), compute_uv=False)
    except Exception:  # svgelements on hostile input; the reader refuses it later
        return False
    return bool(sv[1] > 0 and sv[0] / sv[1] > 1.01)


def _approximations(root: ET.Element) -> dict[str, int]:
    """How many elements use each feature that is not drawn as a browser would."""
    patterns = {e.get("id") for e in root.iter() if local_name(e.tag) == "pattern"}
    gradients = {e.get("id") for e in root.iter() if local_name(e.tag) in _GRADIENTS}
    counts: Counter[str] = Counter()
    stroked: dict[int, bool] = {}

    def visit(elem: ET.Element, inherited: bool) -> bool:
        props = _props(elem)
        stroke = props.get("stroke")
        here = inherited if stroke is None else stroke != "none"
        below = any([visit(child, here) for child in elem])
        stroked[id(elem)] = here or below
        return here or below

    visit(root, False)
    for elem in root.iter():
        props = _props(elem)
        if _PROPS_URL.match(props.get("mask", "")):
            counts["masks (ignored: drawn unmasked)"] += 1
        if _PROPS_URL.match(props.get("filter", "")):
            counts["filters (ignored: drawn unfiltered)"] += 1
        if any(_PROPS_URL.match(props.get(k, "")) for k in _MARKERS):
            counts["markers (left out)"] += 1
        if _dashes(props.get("stroke-dasharray", "none")) is None:
            counts["dash arrays in units not read (drawn solid)"] += 1
        for key in ("fill", "stroke"):
            m = _PROPS_URL.match(props.get(key, ""))
            if m and m.group(1) in patterns:
                counts["patterns (painted grey)"] += 1
        if any(
            (m := _PROPS_URL.match(props.get(key, ""))) and m.group(1) in gradients
            for key in ("fill", "stroke")
        ):
            counts["gradients (painted in the mean colour of their stops)"] += 1
        if props.get("stroke-linejoin", "miter") in ("miter-clip", "arcs"):
            counts["miter-clip or arcs joins (drawn as miter)"] += 1
        order = props.get("paint-order", "normal").split()
        if order and order[0] in ("stroke", "markers") and order != ["normal"]:
            counts["paint-order (fill drawn over the stroke as usual)"] += 1
        if elem.get("transform") and stroked[id(elem)] and _non_uniform(elem.get("transform", "")):
            counts["non-uniform scales of stroke widths (width averaged)"] += 1
    return dict(counts)


_LENGTH = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?(px)?$")


def _user_length(text: str) -> float | None:
    """A length in user units ("4", "4px"), or None (percentages, other units)."""
    text = text.strip()
    if _LENGTH.match(text) is None:
        return None
    v = float(text.removesuffix("px"))
    return v if math.isfinite(v) and abs(v) <= MAX_COORDINATE else None


def _dashes(text: str) -> tuple[float, ...] | None:
    """A ``stroke-dasharray`` as lengths (empty: solid), or None for one we cannot read
    (percentages, other units, negative lengths), which is drawn solid and said."""
    text = text.strip()
    if text in ("none", "", "inherit", "initial"):
        return ()
    out: list[float] = []
    for part in re.split(r"[\s,]+", text):
        v = _user_length(part)
        if v is None or v < 0:
            return None
        out.append(v)
    if sum(out) <= 0:
        return ()  # all zero: solid, as SVG says
    return tuple(out * 2 if len(out) % 2 else out)


def _line_style(elem: Any, width: float) -> dict[str, Any]:
    """A shape's dashes (scaled as its ``width`` was by the transforms), caps and joins."""
    values = elem.values
    cap = str(values.get("stroke-linecap", "butt")).strip()
    join = str(values.get("stroke-linejoin", "miter")).strip()
    join = "miter" if join in ("miter-clip", "arcs") else join
    out: dict[str, Any] = {
        "cap": cap if cap in LINE_CAPS else "butt",
        "join": join if join in LINE_JOINS else "miter",
    }
    dash = _dashes(str(values.get("stroke-dasharray", "none")))
    if dash:
        # the width before the transforms: the dashes scale as it did
        raw = _user_length(str(values.get("stroke-width", "1"))) or 0.0
        scale = width / raw if raw > 0 and width > 0 else 1.0
        offset = _user_length(str(values.get("stroke-dashoffset", "0"))) or 0.0
        out["dash"] = tuple(v * scale for v in dash)
        out["dash_offset"] = offset * scale
    return out


def _length(text: str | None, relative: float, default: float) -> float:
    from svgelements import Length

    if text is None or not text.strip():
        return default
    try:
        value = float(Length(text.strip()).value(relative_length=relative, ppi=96))
    except Exception:  # svgelements on hostile input
        return default
    return value if math.isfinite(value) else default


def _viewport(root: ET.Element) -> tuple[float, float]:
    view = root.get("viewBox")
    nums = [float(v) for v in re.split(r"[\s,]+", view.strip()) if v] if view else []
    if len(nums) == 4 and nums[2] > 0 and nums[3] > 0:
        return nums[2], nums[3]
    return _length(root.get("width"), 100.0, 100.0), _length(root.get("height"), 100.0, 100.0)


def _scale_symbols(root: ET.Element) -> None:
    """Give every ``<use>`` of a ``<symbol>`` with a ``viewBox`` the transform that maps the
    viewBox into the ``<use>``'s box (x, y, width and height, by default the whole viewport)
    by its ``preserveAspectRatio``, as browsers do (svgelements does not)."""
    symbols = {
        e.get("id"): e for e in root.iter() if local_name(e.tag) == "symbol" and e.get("viewBox")
    }
    if not symbols:
        return
    vw, vh = _viewport(root)
    for use in root.iter():
        ref = href(use) if local_name(use.tag) == "use" else None
        symbol = symbols.get(ref[1:]) if ref and ref.startswith("#") else None
        if symbol is None:
            continue
        try:
            bx, by, bw, bh = (
                float(v) for v in re.split(r"[\s,]+", symbol.get("viewBox", "").strip())
            )
        except ValueError:
            continue
        if not (bw > 0 and bh > 0 and all(map(math.isfinite, (bx, by, bw, bh)))):
            continue
        x, y = _length(use.get("x"), vw, 0.0), _length(use.get("y"), vh, 0.0)
        w, h = _length(use.get("width"), vw, vw), _length(use.get("height"), vh, vh)
        sx, sy = w / bw, h / bh
        aspect = (symbol.get("preserveAspectRatio") or "xMidYMid meet").split()
        tx, ty = x - bx * sx, y - by * sy
        if aspect[0] != "none":
            k = max(sx, sy) if aspect[-1] == "slice" else min(sx, sy)
            fx = {"xMin": 0.0, "xMax": 1.0}.get(aspect[0][:4], 0.5)
            fy = {"YMin": 0.0, "YMax": 1.0}.get(aspect[0][4:], 0.5)
            sx = sy = k
            tx = x - bx * k + (w - bw * k) * fx
            ty = y - by * k + (h - bh * k) * fy
        for key in ("x", "y", "width", "height"):
            use.attrib.pop(key, None)
        own = use.get("transform", "")
        use.set("transform", f"{own} matrix({sx!r} 0 0 {sy!r} {tx!r} {ty!r})".strip())


def _canvas_args(root: ET.Element) -> tuple[dict[str, float], bool]:
    """svgelements' viewport options, and whether the file states its size at all."""
    width, height = root.get("width"), root.get("height")
    absolute = all(v is not None and "%" not in v for v in (width, height))
    view = root.get("viewBox")
    nums = [float(v) for v in re.split(r"[\s,]+", view.strip())] if view else []
    if absolute:
        return {}, True
    if nums and (len(nums) != 4 or not all(v > 0 for v in nums[2:])):
        raise ValueError(view)
    if nums:
        return {"width": nums[2], "height": nums[3]}, True
    return {}, False


def read_svg(path: str | os.PathLike[str]) -> SvgDocument:
    """Read an SVG file into shapes (see the module docstring for the limits)."""
    source = str(path)
    data = read_bytes(Path(path), source)
    root = parse_xml(data, source)
    _collapse_closes(root)
    _check_size(root, source, expand=False)  # before anything costs: the elements as written
    check_structure(root, source)
    _check_size(root, source, expand=True)  # and with every <use> drawn
    gradients = _gradient_colours(root)
    approximated = _approximations(root)
    approximated.update(mark_clips(root))
    nested = flatten_text(root)
    if nested:
        approximated["text with <tspan> or <textPath> placed by the glyphs before (left out)"] = (
            nested
        )
    _scale_symbols(root)
    layer_ids, layer_order = _prepare(root)
    try:
        options, sized = _canvas_args(root)
    except ValueError:
        raise FormatError(
            f"{source}: <svg>: viewBox={root.get('viewBox')!r}; expected four numbers "
            "min-x min-y width height, with a positive width and height"
        ) from None
    try:
        doc = _read_shapes(
            ET.tostring(root), source, options, sized, layer_ids, tuple(layer_order), gradients
        )
    except _ParseFailure as failure:
        raise FormatError(f"{source}: {_culprit(root)}{failure}") from None
    approximated.update(doc.approximated)
    return _background(dataclasses.replace(doc, approximated=approximated))


# A close-path followed by more close-paths: the ones after the first close empty subpaths
# and draw nothing, and svgelements takes time growing with the path for each one.
_REPEATED_CLOSE = re.compile(r"([Zz])(?:[\s,]*[Zz])+")
_PATH_TOKEN = re.compile(r"[A-Za-z]|[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_SHAPES = {"path", "rect", "circle", "ellipse", "line", "polyline", "polygon", "text", "image"}


def _collapse_closes(root: ET.Element) -> None:
    """Each run of close-path commands becomes one (``Z Z Z`` draws what ``Z`` draws)."""
    for elem in root.iter():
        d = elem.get("d")
        if d and ("Z" in d or "z" in d):
            elem.set("d", _REPEATED_CLOSE.sub(r"\1", d))


def _own_size(elem: ET.Element) -> tuple[int, int]:
    """An element's own shapes (0 or 1) and path tokens."""
    name = local_name(elem.tag)
    d = elem.get("d") or ""
    text = d + " " + (elem.get("points") or "") if name in ("polyline", "polygon") else d
    # A token takes a character at least: only long path data is counted token by token.
    tokens = len(_PATH_TOKEN.findall(text)) if len(text) > 64 else len(text.split())
    return (1 if name in _SHAPES else 0), tokens


def _check_size(root: ET.Element, source: str, *, expand: bool) -> None:
    """Refuse, on the raw XML and before svgelements parses anything, files with more path
    data, shapes or Inkscape layers than it reads in reasonable time: as written
    (``expand`` False: one pass over the elements), or with ``<use>`` copies counted as
    often as they are drawn (after check_structure has refused cycles)."""
    if not expand:
        sizes = [_own_size(e) for e in root.iter()]
        _refuse_size(sum(s for s, _ in sizes), sum(t for _, t in sizes), source)
        layers = sum(
            1
            for e in root.iter()
            if local_name(e.tag) == "g" and e.get(f"{_INKSCAPE_NS}groupmode") == "layer"
        )
        if layers > MAX_SVG_LAYERS:
            raise FormatError(
                f"{source}: the file has {layers:,} Inkscape layers; SVG files are read with "
                f"up to {MAX_SVG_LAYERS} (each becomes a drawing); expected fewer layers"
            )
        return
    if not any(local_name(e.tag) == "use" for e in root.iter()):
        return  # as written is as drawn
    ids = {e.get("id"): e for e in root.iter() if e.get("id") is not None}
    counts: dict[int, tuple[int, int]] = {}  # element -> (shapes, path tokens) below it
    # Post-order without recursion (check_structure refused cycles and deep nesting).
    stack: list[tuple[ET.Element, bool]] = [(root, False)]
    while stack:
        elem, done = stack.pop()
        if id(elem) in counts:
            continue
        kids = list(elem)
        if local_name(elem.tag) == "use":
            ref = href(elem)
            if ref and ref.startswith("#") and ref[1:] in ids:
                kids.append(ids[ref[1:]])
        if not done:
            stack.append((elem, True))
            stack.extend((k, False) for k in kids if id(k) not in counts)
            continue
        shapes, own = _own_size(elem)
        for k in kids:
            ks, kt = counts.get(id(k), (0, 0))
            shapes, own = shapes + ks, own + kt
        counts[id(elem)] = (shapes, own)
    _refuse_size(*counts[id(root)], source)


def _refuse_size(shapes: int, tokens: int, source: str) -> None:
    if shapes > MAX_SVG_SHAPES:
        raise FormatError(
            f"{source}: the file has {shapes:,} shapes (<use> copies included); SVG files are "
            f"read up to {MAX_SVG_SHAPES:,}; expected a drawing of reasonable size"
        )
    if tokens > MAX_SVG_PATH_TOKENS:
        raise FormatError(
            f"{source}: the file's paths hold {tokens:,} commands and numbers (<use> copies "
            f"included); SVG files are read up to {MAX_SVG_PATH_TOKENS:,}; expected a drawing "
            "of reasonable size (simplify its paths)"
        )


def _background(doc: SvgDocument) -> SvgDocument:
    """The document with a first shape that fills the whole canvas as its background."""
    if len(doc.shapes) < 2:  # a file that is only a filled rectangle draws that rectangle
        return doc
    first = doc.shapes[0]
    if first.stroke is not None or first.fill is None or len(first.subpaths) != 1:
        return doc
    ctrl, _ = first.subpaths[0]
    w, h = doc.canvas
    x0, x1 = float(ctrl.real.min()), float(ctrl.real.max())
    y0, y1 = float(ctrl.imag.min()), float(ctrl.imag.max())
    nodes = ctrl[:, 0]
    square = bool(np.all((np.abs(nodes.real - x0) < 1e-6) | (np.abs(nodes.real - x1) < 1e-6)))
    square &= bool(np.all((np.abs(nodes.imag - y0) < 1e-6) | (np.abs(nodes.imag - y1) < 1e-6)))
    covers = x0 <= 0.5 and y0 <= 0.5 and x1 >= w - 0.5 and y1 >= h - 0.5
    if not (square and covers and first.fill[3] >= 1.0):
        return doc
    return dataclasses.replace(doc, shapes=doc.shapes[1:], background=first.fill)


class _ParseFailure(Exception):
    """svgelements failed on the whole document; :func:`_culprit` looks for the element."""


def _culprit(root: ET.Element) -> str:
    """The first element whose path or transform svgelements cannot read on its own."""
    from svgelements import Matrix, Path

    for k, elem in enumerate(root.iter()):
        try:
            if elem.get("d"):
                abs(Path(elem.get("d")))
            if elem.get("transform"):
                Matrix(elem.get("transform"))
        except Exception:  # svgelements on hostile input
            return f"{describe(elem, k)}: "
    return ""


def _gradient_colours(root: ET.Element) -> dict[str, RGBA]:
    """The mean colour of each gradient's stops (following href chains, as Inkscape writes)."""
    from svgelements import Color

    by_id = {e.get("id"): e for e in root.iter() if local_name(e.tag) in _GRADIENTS and e.get("id")}
    out: dict[str, RGBA] = {}
    for ident, grad in by_id.items():
        elem: ET.Element | None = grad
        for _ in range(8):
            if elem is None or any(local_name(s.tag) == "stop" for s in elem):
                break
            ref = href(elem)
            elem = by_id.get(ref[1:]) if ref and ref.startswith("#") else None
        stops = [s for s in elem if local_name(s.tag) == "stop"] if elem is not None else []
        rgba: list[RGBA] = []
        for stop in stops:
            style = dict(
                item.split(":", 1) for item in (stop.get("style") or "").split(";") if ":" in item
            )
            style = {k.strip(): v.strip() for k, v in style.items()}
            colour = style.get("stop-color", stop.get("stop-color", "black"))
            opacity = style.get("stop-opacity", stop.get("stop-opacity", "1"))
            try:
                c = Color(colour)
                a = float(opacity) if opacity else 1.0
            except (ValueError, TypeError):
                continue
            if c.value is None or not math.isfinite(a):
                continue
            rgba.append((c.red / 255, c.green / 255, c.blue / 255, c.alpha / 255 * a))
        if ident is not None and rgba:
            mean = np.mean(np.array(rgba), axis=0)
            out[ident] = (float(mean[0]), float(mean[1]), float(mean[2]), float(mean[3]))
    return out


def _paint(shape: Any, key: str, gradients: dict[str, RGBA], opacity: float) -> RGBA | None:
    raw = str(shape.values.get(key, "")).strip()
    if raw.startswith("url("):
        ref = raw[4:].split(")", 1)[0].strip().strip("'\"").lstrip("#")
        found = gradients.get(ref)
        if found is None:
            return (0.5, 0.5, 0.5, opacity) if key == "fill" else None
        r, g, b, a = found
        return (r, g, b, a * opacity * _opacity(shape, f"{key}-opacity"))
    colour = shape.fill if key == "fill" else shape.stroke
    if colour is None or colour.value is None:
        return None
    a = colour.alpha / 255 * opacity
    return (colour.red / 255, colour.green / 255, colour.blue / 255, a) if a > 0 else None


def _opacity(shape: Any, key: str) -> float:
    try:
        value = float(shape.values.get(key, 1.0))
    except (TypeError, ValueError):
        return 1.0
    return min(max(value, 0.0), 1.0) if math.isfinite(value) else 1.0


def _segments(path: Any, where: str, budget: list[int]) -> list[tuple[ComplexArray, bool]]:
    """The subpaths of a reified svgelements Path as cubic control rows."""
    from svgelements import Arc, Close, CubicBezier, Line, Move, QuadraticBezier

    out: list[tuple[ComplexArray, bool]] = []
    rows: list[tuple[complex, complex, complex, complex]] = []
    closed = False

    def flush() -> None:
        if rows:
            out.append((np.array(rows, dtype=np.complex128), closed))

    def z(p: Any) -> complex:
        return complex(float(p[0]), float(p[1]))

    for seg in path:
        if isinstance(seg, Move):
            flush()
            rows, closed = [], False
            continue
        if seg.start is None or seg.end is None:
            continue
        a, b = z(seg.start), z(seg.end)
        if isinstance(seg, (Line, Close)):
            if isinstance(seg, Close):
                closed = True
            if a != b or not isinstance(seg, Close):
                rows.append((a, a + (b - a) / 3, a + 2 * (b - a) / 3, b))
        elif isinstance(seg, CubicBezier):
            rows.append((a, z(seg.control1), z(seg.control2), b))
        elif isinstance(seg, QuadraticBezier):
            c = z(seg.control)
            rows.append((a, a + 2 * (c - a) / 3, b + 2 * (c - b) / 3, b))
        elif isinstance(seg, Arc):
            if a == b:
                continue
            try:
                cubics = list(seg.as_cubic_curves())
            except (ZeroDivisionError, ValueError, ArithmeticError):
                cubics = []
            for cub in cubics:
                rows.append((z(cub.start), z(cub.control1), z(cub.control2), z(cub.end)))
            if not cubics:  # a zero radius: SVG draws a straight line
                rows.append((a, a + (b - a) / 3, a + 2 * (b - a) / 3, b))
        budget[0] += 1
        if budget[0] > MAX_SEGMENTS:
            raise FormatError(
                f"{where}: the file has more than {MAX_SEGMENTS:,} path segments; "
                "expected a drawing of reasonable size"
            )
        if isinstance(seg, Close):
            flush()
            rows, closed = [], False
    flush()
    _check_rows(out, where)
    return out


def _check_rows(out: list[tuple[ComplexArray, bool]], where: str) -> None:
    """Refuse coordinates that are not finite or beyond ±:data:`MAX_COORDINATE`."""
    for ctrl, _ in out:
        # Nodes first, then the controls between them (which a node far off drags along).
        values = np.concatenate([ctrl[:, [0, 3]].ravel(), ctrl[:, [1, 2]].ravel()])
        ok = np.isfinite(values) & (np.abs(values.real) <= MAX_COORDINATE)
        ok &= np.abs(values.imag) <= MAX_COORDINATE
        if not ok.all():
            v = values[int(np.argmin(ok))]
            raise FormatError(
                f"{where}: coordinate ({v.real:g}, {v.imag:g}) after transforms; expected "
                f"finite numbers within ±{MAX_COORDINATE:g}"
            )


def _read_shapes(
    data: bytes,
    source: str,
    options: dict[str, float],
    sized: bool,
    layer_ids: dict[str, str],
    layer_order: tuple[str, ...],
    gradients: dict[str, RGBA],
) -> SvgDocument:
    import svgelements as se

    try:
        svg = se.SVG.parse(io.BytesIO(data), **options)
    except FormatError:  # pragma: no cover - svgelements raises its own errors only
        raise
    except Exception as exc:  # svgelements on hostile input: any error is the file's fault
        msg = " ".join(str(exc).split())[:120]
        raise _ParseFailure(
            f"svgelements cannot read this ({type(exc).__name__}: {msg}); expected valid SVG"
        ) from None
    shapes: list[SvgShape] = []
    clipped: list[tuple[int, ...]] = []  # each shape's clip numbers
    regions = Regions()
    skipped: dict[str, int] = {}
    budget = [0]
    stack: list[tuple[Any, str | None]] = [(svg, None)]
    count = texts = 0
    while stack:
        elem, layer = stack.pop()
        if isinstance(elem, (se.Shape, se.Text)) and elem.values.get(CLIP_REGION) is not None:
            _read_region(elem, regions, source, budget, gradients)
            continue
        if isinstance(elem, se.Shape):
            count += 1
            if str(elem.values.get("visibility", "visible")).strip() in ("hidden", "collapse"):
                continue
            shape = _read_shape(elem, layer, source, count, budget, gradients)
            if shape is not None:
                shapes.append(shape)
                clipped.append(clips_of(elem.values))
            continue
        if isinstance(elem, se.Text):
            count += 1
            if str(elem.values.get("visibility", "visible")).strip() in ("hidden", "collapse"):
                continue
            shape = _text_shape(elem, layer, source, count, gradients, budget)
            if shape is not None:
                shapes.append(shape)
                clipped.append(clips_of(elem.values))
                texts += 1
            continue
        if isinstance(elem, se.Image):
            skipped["image"] = skipped.get("image", 0) + 1
            continue
        if isinstance(elem, (se.Group, se.Use)):  # SVG and Group are groups; Use holds its copy
            here = layer_ids.get(str(elem.id), layer) if elem.id is not None else layer
            stack.extend((child, here) for child in reversed(elem))
    canvas = _canvas(svg, sized, shapes, source)
    approximated = {"text drawn as outlines in the fonts at hand": texts} if texts else {}
    if any(clipped):
        shapes, failed = _apply_clips(shapes, clipped, regions, step_for(canvas))
        if failed:
            approximated["clip paths too complex to apply (drawn unclipped)"] = failed
    return SvgDocument(source, canvas, tuple(shapes), layer_order, skipped, approximated)


def _read_region(
    elem: Any, regions: Regions, source: str, budget: list[int], gradients: dict[str, RGBA]
) -> None:
    """One element of a clip path's copy (see :mod:`inbetweener.formats.svg_clip`)."""
    import svgelements as se

    number = int(str(elem.values[CLIP_REGION]))
    rule: FillRule = (
        "evenodd" if str(elem.values.get("clip-rule", "")).strip() == "evenodd" else "nonzero"
    )
    if isinstance(elem, se.Text):
        text = _text_shape(elem, None, source, 0, gradients, budget)
        regions.add(number, list(text.subpaths) if text is not None else [], rule)
        return
    where = f"{source}: <clipPath> content"
    try:
        path = abs(se.Path(elem))
    except Exception as exc:  # svgelements on hostile input
        msg = " ".join(str(exc).split())[:120]
        raise FormatError(
            f"{where}: cannot read its geometry ({type(exc).__name__}: {msg})"
        ) from None
    regions.add(number, _segments(path, where, budget), rule)


def _apply_clips(
    shapes: list[SvgShape], clipped: list[tuple[int, ...]], regions: Regions, step: float
) -> tuple[list[SvgShape], int]:
    """The shapes with their clip paths applied; how many could not be."""
    out: list[SvgShape] = []
    failed = 0
    for shape, numbers in zip(shapes, clipped, strict=True):
        region = regions.region(numbers) if numbers else None
        kept = clip_shape(shape, region, step, regions) if region is not None else None
        if numbers and kept is None:
            failed += 1
        out.extend([shape] if kept is None else kept)
    return out, failed


def _read_shape(
    elem: Any,
    layer: str | None,
    source: str,
    count: int,
    budget: list[int],
    gradients: dict[str, RGBA],
) -> SvgShape | None:
    import svgelements as se

    tag = str(elem.values.get("tag", type(elem).__name__.lower()))
    where = f"{source}: <{tag} id={elem.id!r}>" if elem.id else f"{source}: <{tag}> (shape {count})"
    try:
        path = abs(se.Path(elem))
        width = float(elem.implicit_stroke_width) if elem.stroke is not None else 0.0
    except Exception as exc:  # svgelements on hostile input
        msg = " ".join(str(exc).split())[:120]
        raise FormatError(
            f"{where}: cannot read its geometry ({type(exc).__name__}: {msg})"
        ) from None
    subpaths = _segments(path, where, budget)
    if not math.isfinite(width) or width > MAX_COORDINATE:
        raise FormatError(
            f"{where}: stroke width {width:g} after transforms; expected a finite width "
            f"within {MAX_COORDINATE:g}"
        )
    opacity = _opacity(elem, "opacity")
    stroke = _paint(elem, "stroke", gradients, opacity) if width > 0 else None
    fill = _paint(elem, "fill", gradients, opacity)
    if not subpaths or (stroke is None and fill is None):
        return None
    rule: FillRule = (
        "evenodd" if str(elem.values.get("fill-rule", "")).strip() == "evenodd" else "nonzero"
    )
    return SvgShape(
        element=where.split(": ", 1)[1],
        layer=layer,
        subpaths=tuple(subpaths),
        stroke=stroke,
        width=width if stroke is not None else 0.0,
        fill=fill,
        fill_rule=rule,
        **(_line_style(elem, width) if stroke is not None else {}),
    )


_WEIGHTS = {"normal": 400, "bold": 700, "bolder": 700, "lighter": 300}


def _text_shape(
    elem: Any,
    layer: str | None,
    source: str,
    count: int,
    gradients: dict[str, RGBA],
    budget: list[int],
) -> SvgShape | None:
    """A ``<text>`` (its ``<tspan>`` lines made texts by svg_text) as the outlines of its
    glyphs, by skia's fonts (the family named, or the nearest one fontconfig finds), placed
    by ``x``, ``y`` and ``text-anchor`` and carried by the element's transform."""
    import skia

    text = str(elem.text or "")
    size = float(elem.font_size or 16.0)
    if not text.strip() or not (math.isfinite(size) and 0 < size <= MAX_COORDINATE):
        return None
    family = str(elem.font_family or "sans-serif").split(",")[0].strip().strip("'\"")
    raw = str(elem.font_weight or "normal").strip()
    weight = _WEIGHTS.get(raw, int(raw) if raw.isdigit() else 400)
    italic = str(elem.values.get("font-style", "")).strip() in ("italic", "oblique")
    slant = skia.FontStyle.kItalic_Slant if italic else skia.FontStyle.kUpright_Slant
    face = skia.Typeface.MakeFromName(
        family, skia.FontStyle(weight, skia.FontStyle.kNormal_Width, slant)
    )
    font = skia.Font(face, size)
    glyphs = font.textToGlyphs(text)
    xs = font.getXPos(glyphs)
    shift = {"middle": -0.5, "end": -1.0}.get(str(elem.anchor or "start"), 0.0)
    x0 = float(elem.x or 0.0) + shift * font.measureText(text)
    y0 = float(elem.y or 0.0)
    m = elem.transform
    out: list[tuple[ComplexArray, bool]] = []
    for glyph, gx in zip(glyphs, xs, strict=True):
        path = font.getPath(glyph)
        if path is not None:
            out.extend(skia_rows(path, x0 + gx, y0))
    if not out:
        return None
    a, b, c, d, e, f = (float(v) for v in (m.a, m.b, m.c, m.d, m.e, m.f))
    moved = [
        (
            (a * ctrl.real + c * ctrl.imag + e) + 1j * (b * ctrl.real + d * ctrl.imag + f),
            closed,
        )
        for ctrl, closed in out
    ]
    where = f"{source}: <text> (shape {count})"
    budget[0] += sum(len(ctrl) for ctrl, _ in moved)
    if budget[0] > MAX_SEGMENTS:
        raise FormatError(
            f"{where}: the file has more than {MAX_SEGMENTS:,} path segments; "
            "expected a drawing of reasonable size"
        )
    _check_rows(moved, where)
    opacity = _opacity(elem, "opacity")
    fill = _paint(elem, "fill", gradients, opacity)
    width = float(elem.implicit_stroke_width) if elem.stroke is not None else 0.0
    stroke = _paint(elem, "stroke", gradients, opacity) if width > 0 else None
    if fill is None and stroke is None:
        return None
    return SvgShape(
        element=f"<text> (shape {count})",
        layer=layer,
        subpaths=tuple(moved),
        stroke=stroke,
        width=width if stroke is not None and math.isfinite(width) else 0.0,
        fill=fill,
    )


def _canvas(svg: Any, sized: bool, shapes: list[SvgShape], source: str) -> tuple[float, float]:
    if sized:
        w, h = float(svg.width), float(svg.height)
    else:  # no size in the file: the content's extent from the origin
        ends = [c for s in shapes for c, _ in s.subpaths]
        w = max((float(c.real.max()) for c in ends), default=1.0)
        h = max((float(c.imag.max()) for c in ends), default=1.0)
    if not (math.isfinite(w) and math.isfinite(h)) or w > MAX_COORDINATE or h > MAX_COORDINATE:
        raise FormatError(
            f"{source}: <svg>: size {w:g} × {h:g}; expected a finite size within {MAX_COORDINATE:g}"
        )
    return (max(w, 1.0), max(h, 1.0))
