"""Clip paths applied to the geometry: what a ``clip-path`` leaves of a shape.

The SVG reader (:mod:`inbetweener.formats.svg_read`) calls :func:`mark_clips` on the XML:
every element that refers to a ``<clipPath>`` is marked with a number, and a copy of the
clip path's content is put beside it, in the element's own user space (its ``transform``,
then the clip path's), marked as that number's region. svgelements then reads the copies
like any shape; the reader hands their geometry to :class:`Regions` instead of drawing it,
and each shape marked with one or more numbers (its own clip and its groups') goes through
:func:`clip_shape`:

- a fill becomes its intersection with the region (skia's path operations, imported only
  here, only when a file clips), in cubic segments again, with the result's fill rule;
- a stroke keeps the pieces of its centre line inside the region: each segment is sampled,
  every sample tested against the region's outlines (winding numbers, numpy), and the
  segment split (de Casteljau) where the chord between two samples either side crosses
  the outline (samples a 2000th of the canvas apart). The ink's width is not cut along
  the outline as a browser cuts it: only its line is.

A shape wholly inside its region is kept as it is. As browsers do, a ``clip-path`` naming
no ``<clipPath>`` (a missing id, another element) clips nothing; a clip path's own content
is never clipped again (a clip path referring to itself is read once). Clip paths in
``objectBoundingBox`` units, of elements that ``<use>`` draws (the region would stay where
the element is written), beyond :data:`MAX_CLIP_COPIES` copies, or on lines beyond
:data:`MAX_CLIP_WORK`, are left unapplied and counted for the import's warning.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import re
from collections import Counter
from typing import Any
from xml.etree import ElementTree as ET

import numpy as np

from .._types import ComplexArray
from ..style import FillRule
from .svg_guard import href, local_name

__all__ = [
    "CLIP_REGION",
    "CLIP_USE",
    "MAX_CLIP_COPIES",
    "MAX_CLIP_WORK",
    "Regions",
    "clip_shape",
    "clips_of",
    "mark_clips",
    "skia_rows",
]

# The attributes marking a clip path's copy (its number) and an element it clips.
CLIP_REGION = "data-inbetweener-clip-region"
CLIP_USE = "data-inbetweener-clipped-"
# At most this many elements of clip-path content are copied beside the elements they clip.
MAX_CLIP_COPIES = 20_000
# At most this many (sample, outline edge) pairs are tested for the clipped lines of one file
# (seconds of numpy); beyond, lines are drawn unclipped and said.
MAX_CLIP_WORK = 500_000_000
_URL = re.compile(r"url\(\s*['\"]?#([^)'\"]+)")
_OUTSIDE = {"clipPath", "mask", "pattern", "marker", "defs", "symbol"}

_Subpath = tuple[ComplexArray, bool]


def _props(elem: ET.Element, key: str) -> str:
    value = elem.get(key, "")
    for item in (elem.get("style") or "").split(";"):
        if ":" in item:
            k, v = item.split(":", 1)
            if k.strip() == key:
                value = v
    return value.strip()


def mark_clips(root: ET.Element) -> dict[str, int]:
    """Mark the elements that are clipped and put their clip paths' copies beside them
    (see the module docstring); the clip paths not applied, counted by reason."""
    clips = {e.get("id"): e for e in root.iter() if local_name(e.tag) == "clipPath"}
    parents = {id(c): p for p in root.iter() for c in p}
    left: Counter[str] = Counter()
    todo: list[tuple[ET.Element, ET.Element, ET.Element]] = []

    used = {ref[1:] for e in root.iter() if (ref := href(e)) and ref.startswith("#")}

    def visit(elem: ET.Element, hidden: bool, copied: bool) -> None:
        hidden = hidden or local_name(elem.tag) in _OUTSIDE
        copied = copied or elem.get("id") in used
        m = _URL.match(_props(elem, "clip-path"))
        clip = clips.get(m.group(1)) if m else None
        parent = parents.get(id(elem))
        if clip is not None and parent is not None and copied:
            # its region would stay where the element is written, not go with each copy
            left["clip paths of elements drawn by <use> (ignored: drawn unclipped)"] += 1
        elif clip is not None and parent is not None and not hidden:
            todo.append((elem, parent, clip))
        for child in elem:
            visit(child, hidden, copied)

    # check_structure has bounded the depth, so the recursion is bounded too.
    visit(root, False, False)
    copies = 0
    after: dict[int, tuple[ET.Element, dict[int, ET.Element]]] = {}
    for n, (elem, parent, clip) in enumerate(todo):
        size = sum(1 for _ in clip.iter())
        if clip.get("clipPathUnits", "").strip() == "objectBoundingBox":
            left["clip paths in objectBoundingBox units (ignored: drawn unclipped)"] += 1
            continue
        if copies + size > MAX_CLIP_COPIES:
            left["clip paths beyond the copies read (ignored: drawn unclipped)"] += 1
            continue
        copies += size
        ns = elem.tag[: elem.tag.index("}") + 1] if elem.tag.startswith("{") else ""
        outer = ET.Element(f"{ns}g", {CLIP_REGION: str(n)})
        if elem.get("transform"):
            outer.set("transform", elem.get("transform", ""))
        inner = ET.SubElement(outer, f"{ns}g")
        if clip.get("transform"):
            inner.set("transform", clip.get("transform", ""))
        for child in clip:
            if local_name(child.tag) in _OUTSIDE:
                continue
            piece = copy.deepcopy(child)
            for e in piece.iter():  # a copy is never clipped again, and holds no ids
                e.attrib.pop("id", None)
                e.attrib.pop("clip-path", None)
                if "clip-path" in (e.get("style") or ""):
                    e.set("style", re.sub(r"clip-path\s*:[^;]*;?", "", e.get("style", "")))
            inner.append(piece)
        elem.set(f"{CLIP_USE}{n}", "1")
        after.setdefault(id(parent), (parent, {}))[1][id(elem)] = outer
    # Each copy right after the element it clips, every parent's children rebuilt once.
    for parent, outers in after.values():
        kids = list(parent)
        parent[:] = [
            e for kid in kids for e in ((kid, outers[id(kid)]) if id(kid) in outers else (kid,))
        ]
    return dict(left)


def clips_of(values: dict[str, Any]) -> tuple[int, ...]:
    """The clip numbers an svgelements element carries (its own and its groups')."""
    return tuple(int(k[len(CLIP_USE) :]) for k in values if str(k).startswith(CLIP_USE))


def _bezier(rows: ComplexArray, t: np.ndarray[Any, Any]) -> ComplexArray:
    s = 1.0 - t
    out: ComplexArray = (
        s**3 * rows[:, 0] + 3 * s * s * t * rows[:, 1] + 3 * s * t * t * rows[:, 2]
    ) + t**3 * rows[:, 3]
    return out


def _split(row: ComplexArray, t0: float, t1: float) -> ComplexArray:
    """The piece of one cubic between parameters t0 < t1, as control points."""

    def left(p: ComplexArray, t: float) -> ComplexArray:
        a, b, c = p[0] + t * (p[1] - p[0]), p[1] + t * (p[2] - p[1]), p[2] + t * (p[3] - p[2])
        d, e = a + t * (b - a), b + t * (c - b)
        return np.array([p[0], a, d, d + t * (e - d)], dtype=np.complex128)

    def right(p: ComplexArray, t: float) -> ComplexArray:
        a, b, c = p[0] + t * (p[1] - p[0]), p[1] + t * (p[2] - p[1]), p[2] + t * (p[3] - p[2])
        d, e = a + t * (b - a), b + t * (c - b)
        return np.array([d + t * (e - d), e, c, p[3]], dtype=np.complex128)

    piece = left(row, t1) if t1 < 1.0 else row
    return right(piece, t0 / t1) if t0 > 0.0 and t1 > 0.0 else piece


def skia_rows(path: Any, dx: float = 0.0, dy: float = 0.0) -> list[_Subpath]:
    """A skia path's contours as cubic control rows (quadratics exactly, conics as
    quadratics), moved by (dx, dy)."""
    import skia

    verbs = skia.Path.Verb
    out: list[_Subpath] = []
    rows: list[tuple[complex, complex, complex, complex]] = []

    def z(p: Any) -> complex:
        return complex(p.fX + dx, p.fY + dy)

    for verb, pts in skia.Path.Iter(path, False):
        if verb == verbs.kMove_Verb:
            if rows:
                out.append((np.array(rows, dtype=np.complex128), False))
            rows = []
        elif verb == verbs.kLine_Verb:
            p, q = z(pts[0]), z(pts[1])
            rows.append((p, p + (q - p) / 3, p + 2 * (q - p) / 3, q))
        elif verb in (verbs.kQuad_Verb, verbs.kConic_Verb):
            p, k, q = z(pts[0]), z(pts[1]), z(pts[2])
            rows.append((p, p + 2 * (k - p) / 3, q + 2 * (k - q) / 3, q))
        elif verb == verbs.kCubic_Verb:
            rows.append((z(pts[0]), z(pts[1]), z(pts[2]), z(pts[3])))
        elif verb == verbs.kClose_Verb and rows:
            first, last = rows[0][0], rows[-1][3]
            if first != last:
                rows.append((last, last + (first - last) / 3, last + 2 * (first - last) / 3, first))
            out.append((np.array(rows, dtype=np.complex128), True))
            rows = []
    if rows:
        out.append((np.array(rows, dtype=np.complex128), False))
    return out


def _skia_path(subpaths: tuple[_Subpath, ...] | list[_Subpath], rule: FillRule) -> Any:
    """Subpaths as one closed skia path with a fill rule (an open one closed straight, as
    a fill is)."""
    import skia

    path = skia.Path()
    for ctrl, _ in subpaths:
        path.moveTo(ctrl[0, 0].real, ctrl[0, 0].imag)
        for _, c1, c2, p in ctrl:
            path.cubicTo(c1.real, c1.imag, c2.real, c2.imag, p.real, p.imag)
        path.close()
    evenodd = skia.PathFillType.kEvenOdd
    path.setFillType(evenodd if rule == "evenodd" else skia.PathFillType.kWinding)
    return path


def _op(a: Any, b: Any, op: str) -> Any | None:
    """A skia path operation, or None where it fails."""
    import skia

    kind = {"and": skia.PathOp.kIntersect_PathOp, "or": skia.PathOp.kUnion_PathOp}
    kind["minus"] = skia.PathOp.kDifference_PathOp
    try:
        out = skia.Op(a, b, kind[op])
    except Exception:  # skia cannot combine these (degenerate input)
        return None
    return out


@dataclasses.dataclass(frozen=True)
class _Outline:
    """A region's outline flattened: edges from ``a`` to ``b``; evenodd or nonzero."""

    a: ComplexArray
    b: ComplexArray
    evenodd: bool

    def inside(self, z: ComplexArray) -> np.ndarray[Any, Any]:
        """Which points are inside (winding numbers, in chunks to bound the memory)."""
        out = np.zeros(z.shape, dtype=bool)
        if not len(self.a):
            return out
        step = max(1, 2_000_000 // len(self.a))
        ax, ay, bx, by = self.a.real, self.a.imag, self.b.real, self.b.imag
        for k in range(0, len(z), step):
            p = z[k : k + step, None]
            px, py = p.real, p.imag
            cross = (bx - ax) * (py - ay) - (px - ax) * (by - ay)
            up = (ay <= py) & (by > py) & (cross > 0)
            down = (by <= py) & (ay > py) & (cross < 0)
            wind = up.sum(axis=1) - down.sum(axis=1)
            out[k : k + step] = (wind % 2 == 1) if self.evenodd else (wind != 0)
        return out


def _flatten(path: Any, samples: int = 16) -> _Outline:
    import skia

    t = np.linspace(0.0, 1.0, samples + 1)
    a: list[ComplexArray] = []
    b: list[ComplexArray] = []
    for ctrl, _ in skia_rows(path):
        pts = _bezier(ctrl[:, None, :].repeat(len(t), axis=1).reshape(-1, 4), np.tile(t, len(ctrl)))
        pts = pts.reshape(len(ctrl), len(t))
        ring = np.append(pts[:, :-1].ravel(), pts[0, 0])  # every contour closed, as a fill is
        a.append(ring[:-1])
        b.append(ring[1:])
    evenodd = path.getFillType() in (skia.PathFillType.kEvenOdd, skia.PathFillType.kInverseEvenOdd)
    empty = np.zeros(0, dtype=np.complex128)
    return _Outline(
        np.concatenate(a) if a else empty, np.concatenate(b) if b else empty, bool(evenodd)
    )


class Regions:
    """The clip regions of a document, by number, as the reader finds their copies."""

    def __init__(self) -> None:
        self._paths: dict[int, list[Any]] = {}
        self._outlines: dict[tuple[int, ...], tuple[Any, _Outline]] = {}
        self.failed = 0
        self.work = 0  # (sample, edge) pairs tested so far

    def add(self, number: int, subpaths: list[_Subpath], rule: FillRule) -> None:
        """One element of clip path ``number``'s content (its geometry only: paint does not
        matter to a clip)."""
        self._paths.setdefault(number, [])
        if subpaths:
            self._paths[number].append(_skia_path(subpaths, rule))

    def region(self, numbers: tuple[int, ...]) -> tuple[Any, _Outline] | None:
        """The intersection of the regions ``numbers`` (a skia path and its outline), or
        None where skia cannot make it."""
        import skia

        key = tuple(sorted(set(numbers)))
        if key in self._outlines:
            return self._outlines[key]
        out: Any | None = None
        for n in key:
            builder = skia.OpBuilder()
            for p in self._paths.get(n, []):
                builder.add(p, skia.PathOp.kUnion_PathOp)
            try:
                one = builder.resolve()
            except Exception:  # skia cannot combine these
                one = None
            if one is None:
                self.failed += 1
                return None
            out = one if out is None else _op(out, one, "and")
            if out is None:
                self.failed += 1
                return None
        if out is None:
            return None
        self._outlines[key] = (out, _flatten(out))
        return self._outlines[key]


def _counts(ctrl: ComplexArray, step: float) -> np.ndarray[Any, Any]:
    """Samples per segment: one every ``step`` along the control polygon, 8 to 256."""
    span = np.abs(np.diff(ctrl, axis=1)).sum(axis=1)
    out: np.ndarray[Any, Any] = np.clip(np.ceil(span / step).astype(np.int64), 8, 256)
    return out


def _line_work(subpaths: tuple[_Subpath, ...], outline: _Outline, step: float) -> int:
    """The (sample, edge) pairs clipping these lines tests."""
    samples = sum(int(_counts(ctrl, step).sum()) + len(ctrl) for ctrl, _ in subpaths)
    return samples * max(len(outline.a), 1)


def _chord_crossings(p: ComplexArray, q: ComplexArray, outline: _Outline) -> np.ndarray[Any, Any]:
    """For each chord p -> q, the fraction along it where it first crosses an edge of the
    outline (0.5 where none is found: a chord grazing a corner)."""
    out = np.full(len(p), 0.5)
    step = max(1, 2_000_000 // max(len(outline.a), 1))
    a, e = outline.a[None, :], outline.b[None, :] - outline.a[None, :]
    for k in range(0, len(p), step):
        p0, d = p[k : k + step, None], (q - p)[k : k + step, None]
        den = d.real * e.imag - d.imag * e.real
        w = a - p0
        with np.errstate(divide="ignore", invalid="ignore"):
            f = (w.real * e.imag - w.imag * e.real) / den
            u = (w.real * d.imag - w.imag * d.real) / den
        ok = (den != 0) & (f >= 0) & (f <= 1) & (u >= 0) & (u <= 1)
        f = np.where(ok, f, np.inf).min(axis=1)
        out[k : k + step] = np.where(np.isfinite(f), f, 0.5)
    return out


def _clip_line(subpath: _Subpath, outline: _Outline, step: float) -> list[_Subpath]:
    """The pieces of one subpath's line inside the outline (see the module docstring)."""
    ctrl, closed = subpath
    counts = _counts(ctrl, step)
    seg = np.repeat(np.arange(len(ctrl)), counts + 1)
    t = np.concatenate([np.linspace(0.0, 1.0, c + 1) for c in counts])
    inside = outline.inside(_bezier(ctrl[seg], t))
    if inside.all():
        return [subpath]
    if not inside.any():
        return []
    # Crossings between consecutive samples of one segment: where the chord between them
    # crosses the outline (samples are a 2000th of the canvas apart: the chord is the curve).
    change = np.flatnonzero((inside[1:] != inside[:-1]) & (seg[1:] == seg[:-1]))
    lo, hi = t[change], t[change + 1]
    where = _chord_crossings(
        _bezier(ctrl[seg[change]], lo), _bezier(ctrl[seg[change]], hi), outline
    )
    start_in = inside[change]
    cuts = [
        (int(seg[c]), float(a + f * (b - a)), bool(s))
        for c, a, b, f, s in zip(change, lo, hi, where, start_in, strict=True)
    ]
    # Runs inside: from an entry (or the start) to an exit (or the end).
    runs: list[tuple[tuple[int, float], tuple[int, float]]] = []
    begin: tuple[int, float] | None = (0, 0.0) if inside[0] else None
    for j, tc, was_in in cuts:
        if was_in and begin is not None:
            runs.append((begin, (j, tc)))
            begin = None
        elif not was_in:
            begin = (j, tc)
    if begin is not None:
        end = (len(ctrl) - 1, 1.0)
        if closed and runs and inside[0]:  # the last run goes on into the first
            first = runs.pop(0)
            pieces = _run(ctrl, begin, end) + _run(ctrl, (0, 0.0), first[1])
            out = [(np.array(pieces, dtype=np.complex128), False)]
            return out + [(np.array(_run(ctrl, *r), dtype=np.complex128), False) for r in runs]
        runs.append((begin, end))
    return [(np.array(_run(ctrl, *r), dtype=np.complex128), False) for r in runs]


def _run(ctrl: ComplexArray, a: tuple[int, float], b: tuple[int, float]) -> list[ComplexArray]:
    (j0, t0), (j1, t1) = a, b
    if j0 == j1:
        return [_split(ctrl[j0], t0, t1)] if t1 > t0 else []
    out = [_split(ctrl[j0], t0, 1.0)] if t0 < 1.0 else []
    out += list(ctrl[j0 + 1 : j1])
    if t1 > 0.0:
        out.append(_split(ctrl[j1], 0.0, t1))
    return out


def clip_shape(
    shape: Any, region: tuple[Any, _Outline], step: float, regions: Regions
) -> list[Any] | None:
    """What the region leaves of an :class:`~inbetweener.formats.svg_read.SvgShape`: the
    shape itself when it is wholly inside, else a fill-only shape (the fill's intersection)
    and a stroke-only one (the line's pieces inside, sampled every ``step`` units at
    least), either left out when nothing is left of it. None when clipping its lines would
    take ``regions`` beyond :data:`MAX_CLIP_WORK`."""
    path, outline = region
    if shape.stroke is not None and shape.width > 0:
        work = _line_work(shape.subpaths, outline, step)
        if regions.work + work > MAX_CLIP_WORK:
            return None
        regions.work += work
    whole_fill = whole_line = True
    out: list[Any] = []
    if shape.fill is not None:
        import skia

        own = _skia_path(shape.subpaths, shape.fill_rule)
        rest = _op(own, path, "minus")
        whole_fill = rest is not None and rest.isEmpty()
        kept = own if whole_fill else _op(own, path, "and")
        if not whole_fill and kept is not None and not kept.isEmpty():
            evenodd = kept.getFillType() == skia.PathFillType.kEvenOdd
            fill = dataclasses.replace(
                shape,
                subpaths=tuple(skia_rows(kept)),
                stroke=None,
                width=0.0,
                dash=(),
                dash_offset=0.0,
                fill_rule="evenodd" if evenodd else "nonzero",
            )
            out.append(fill)
    if shape.stroke is not None and shape.width > 0:
        lines = [_clip_line(s, outline, step) for s in shape.subpaths]
        whole_line = all(
            len(p) == 1 and p[0] is s for p, s in zip(lines, shape.subpaths, strict=True)
        )
        pieces = [p for ps in lines for p in ps]
        if whole_fill and whole_line:
            return [shape]
        if whole_fill and shape.fill is not None:
            out.append(dataclasses.replace(shape, stroke=None, width=0.0, dash=(), dash_offset=0.0))
        if pieces:
            out.append(dataclasses.replace(shape, subpaths=tuple(pieces), fill=None))
    elif whole_fill:
        return [shape]
    return out


def step_for(canvas: tuple[float, float]) -> float:
    """The sampling step of clipped lines for a canvas: a 2000th of its diagonal."""
    return max(math.hypot(*canvas) / 2000.0, 1e-6)
