"""Lottie animations (JSON, and the zipped .lottie): every stroke a path of Bézier curves.

Each stroke of each layer becomes a shape group whose path is keyframed at every frame as
the cubic Bézier pieces that redraw its smoothed curve within the tolerance
(:mod:`inbetweener.backends.bezier`: a vertex at every typed point, corners kept, with in and
out tangents, the fewest pieces between), with the same number of vertices at every frame
(a frame with fewer has pieces split in two, the curve unchanged), and its stroke width and
colour and, for closed strokes, its fill. Between two frames whose paths have the same
structure the path is interpolated (a 60 Hz player moves it smoothly between the scene's
frames, and shows exactly our frames at their times), with a keyframe only where that
interpolation misses; elsewhere it holds (``"h": 1``). A stroke that only moves (its first
shape translated, with the same spans) is that shape once, carried by its group's position
keyframed per frame, where that is shorter than its own path at every frame. A group that
is the one before it moved by a constant offset is a repeater's second copy of that one
(Oba-Q's two eyes). A stroke missing from some frames (a layer not yet started, a feature
hidden behind a turning head) is keyframed transparent there. Layers are Lottie shape
layers, in the same order (Lottie lists the top one first), drawing in units of 0.05 px
(coordinates as integers) scaled back by the layer, over a solid layer of the canvas's
background. Colours keep their alpha (as the opacity of the stroke or the fill). The
strokes of a compound fill (:attr:`inbetweener.frame.Layer.compound`) are the paths of one
group, filled together by its fill rule, so holes stay holes. Caps, joins and dashes are
the stroke's (its first frame's style). A stroke with a line weight (width factors, tapered
ends: :mod:`inbetweener.backends.weight`) is inked by its outline filled, a group over the
stroke's own (Lottie strokes have one width along a path).
"""

from __future__ import annotations

import dataclasses
import io
import json
import math
import zipfile
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from .._types import BoolArray, FloatArray, IntArray
from ..backends.bezier import fit_strokes, split_to, stroke_breaks_of
from ..backends.pen import stroke_polylines
from ..backends.weight import profiled, stroke_weights, weight_outline
from ..errors import OptionError
from ..formats.atomic import atomic_path
from ..frame import Frame
from ..records import TOLERANCE_PX
from ..style import RGBA, Style

__all__ = ["LottieOptions", "check_lottie", "lottie_document", "write_lottie"]

LOTTIE_VERSION = "5.7.4"


@dataclass(frozen=True)
class LottieOptions:
    """The output's size (default the scene's canvas) and the curve tolerance in pixels
    (a third of it for the smoothed curve, a third for the Bézier fit to it, a third for
    rounding and for the frames left to interpolation; a ``polyline`` stroke, its typed
    points as they are, gives half the smoothing's third to the fit)."""

    size: tuple[int, int] | None = None
    tolerance_px: float = TOLERANCE_PX


def _rgba(colour: tuple[float, float, float, float]) -> list[float]:
    return [round(c, 4) for c in colour[:3]] + [1]


def _alpha(colour: tuple[float, float, float, float] | None) -> int:
    return round(100 * colour[3]) if colour is not None else 0


def _hold(frames: Sequence[int], values: Sequence[Any], *, shape: bool = False) -> dict[str, Any]:
    """A property keyframed at ``frames`` (holding each value), or static if it never moves.

    A path's keyframe value is a list of one shape, its static value the shape itself."""
    if all(v == values[0] for v in values):
        return {"a": 0, "k": values[0] if not shape else values[0][0]}
    keys = [
        {"t": t, "s": v if isinstance(v, list) else [v], "h": 1}
        for j, (t, v) in enumerate(zip(frames, values, strict=True))
        if j == 0 or v != values[j - 1]  # a held value needs no keyframe until it changes
    ]
    return {"a": 1, "k": keys}


def lottie_document(
    frames: Sequence[Frame],
    *,
    canvas: tuple[float, float],
    fps: float,
    options: LottieOptions,
    name: str = "inbetweener",
    background: RGBA | None = None,
) -> dict[str, Any]:
    """The Lottie JSON of ``frames`` (consecutive, from frame 0 of the output), over a
    solid ``background`` layer when one is given."""
    width, height = options.size or (int(canvas[0]), int(canvas[1]))
    scale = min(width / canvas[0], height / canvas[1])
    dx, dy = (width - canvas[0] * scale) / 2, (height - canvas[1] * scale) / 2
    tolerance = options.tolerance_px / 3 / scale
    # Shape layers draw in units of 0.05 px (0.005 px below a third of a tolerance of 0.15),
    # scaled back by the layer: coordinates rounded to whole units, written as integers
    # (at most 0.025 px a coordinate; what is left of the third, for interpolation).
    unit = 20 if options.tolerance_px / 3 >= 0.05 else 200
    # slot (layer position, layer name, stroke) -> per frame: (fit, closed, style, opacity)
    slots: dict[tuple[int, str, int], list[Any]] = {}
    layer_names: list[tuple[int, str]] = []
    runs: dict[tuple[int, str], list[range]] = {}  # each layer's compound fills, as first seen
    firsts: dict[tuple[int, str, int], int] = {}  # each stroke's first fit (its job)
    weighted: dict[tuple[int, str, int], list[Any]] = {}  # line weights' outlines per frame
    jobs: list[tuple[FloatArray, IntArray, BoolArray, bool]] = []  # strokes to fit
    fit_px: list[float] = []  # and their tolerances
    for k, frame in enumerate(frames):
        for li, layer in enumerate(frame.layers):
            if (li, layer.name) not in layer_names:
                layer_names.append((li, layer.name))
                runs[li, layer.name] = [
                    r for r in layer.fill_groups()
                    if len(r) > 1 and layer.styles[r.start].fill is not None
                ]  # fmt: skip
            own = stroke_polylines(layer, tolerance=tolerance)  # drawing units
            lines = [(line * scale + [dx, dy]) * unit for line in own]
            joined = {i for r in runs[li, layer.name] for i in r}
            for s, (line, where) in enumerate(zip(lines, stroke_breaks_of(layer, own),
                                                  strict=True)):  # fmt: skip
                key = (li, layer.name, s)
                # A stroke that only moves is its first shape (fitted once) carried by its
                # group's position (not in a compound fill, whose group carries several).
                first = firsts.get(key)
                alone = first is not None and s not in joined
                shift = line[0] - jobs[first][0][0] if alone and first is not None else np.zeros(2)
                if first is None or not alone or not _moved(jobs[first], line - shift, where):
                    job = len(jobs)
                    jobs.append((line - shift, where.breaks, where.corners, where.closed))
                    exact = layer.styles[s].curve == "polyline"  # no smoothing: no error
                    fit_px.append(options.tolerance_px / 3 * (1.5 if exact else 1) * unit)
                    firsts.setdefault(key, job)
                else:
                    job = first
                style = layer.styles[s]
                if profiled(layer.drawing, style):
                    # A line weight along the stroke: its ink is the filled outline of a
                    # round pen of varying size (backends/weight.py), a group of its own
                    # over the stroke's, whose ink is then left out (its fill is kept).
                    widths = stroke_weights(own[s], layer.drawing, s, style) * scale * unit
                    per = weighted.setdefault(key, [None] * len(frames))
                    outline = _outline_polygons(
                        line, widths, tolerance=options.tolerance_px / 3 * unit
                    )
                    per[k] = (outline, style, layer.opacity)
                    style = dataclasses.replace(style, width=0.0)
                slot = slots.setdefault(key, [None] * len(frames))
                slot[k] = (job, where.closed, style, layer.opacity, shift)
    # Every stroke of every frame fitted together (one batch of fits a step for all).
    fitted = fit_strokes(jobs, tolerance=fit_px)
    fits = [_Fit(j[0], j[1], j[2], *got) for j, got in zip(jobs, fitted, strict=True)]
    # A stroke that sometimes only moves may be carried by its group's position; its own
    # path at every frame instead (``uncarried``) when that is shorter (written below).
    uncarried: dict[tuple[int, str, int], list[Any]] = {}
    for key, per in slots.items():
        paths = [None if p is None else (_moved_by(fits[p[0]], p[4]), *p[1:4], np.zeros(2))
                 for p in per]  # fmt: skip
        if sum(p is not None and p[0] == firsts[key] for p in per) > 1:
            per[:] = [None if p is None else (fits[p[0]], *p[1:]) for p in per]
            uncarried[key] = paths
        else:  # a stroke that never only moves is never carried
            per[:] = paths
    n = len(frames)
    layers = []
    for index, (li, lname) in enumerate(sorted(layer_names)):
        mine = {s: per for (sli, sname, s), per in slots.items() if (sli, sname) == (li, lname)}
        together = {r.start: r for r in runs[li, lname]}
        groups = []
        for s in sorted(mine):
            run = together.get(s, range(s, s + 1))
            if s in together or not any(s in r for r in together.values()):
                members = [mine[m] for m in run if m in mine]
                group = _group(members, s, options.tolerance_px / 3 * unit, scale * unit)
                if len(run) == 1 and (li, lname, s) in uncarried:
                    other = _group([uncarried[li, lname, s]], s,
                                   options.tolerance_px / 3 * unit, scale * unit)  # fmt: skip
                    group = min(group, other, key=_length)
                groups.append(group)
                if (li, lname, s) in weighted:
                    groups.append(_weighted_group(weighted[li, lname, s], s))
        groups = _repeated(groups)
        groups.reverse()  # Lottie draws a list's first item on top
        layers.append(
            {
                "ddd": 0, "ind": index + 1, "ty": 4, "nm": lname or f"layer {li}", "sr": 1,
                "ks": {"o": {"a": 0, "k": 100}, "r": {"a": 0, "k": 0},
                       "p": {"a": 0, "k": [0, 0, 0]}, "a": {"a": 0, "k": [0, 0, 0]},
                       "s": {"a": 0, "k": [100 / unit, 100 / unit, 100]}},
                "ao": 0, "shapes": groups, "ip": 0, "op": n, "st": 0, "bm": 0,
            }
        )  # fmt: skip
    if background is not None:  # the bottom layer (the list is reversed below)
        r, g, b, _ = (min(max(round(c * 255), 0), 255) for c in background)
        layers.insert(
            0,
            {
                "ddd": 0, "ind": len(layers) + 1, "ty": 1, "nm": "background", "sr": 1,
                "ks": {"o": {"a": 0, "k": 100}, "r": {"a": 0, "k": 0},
                       "p": {"a": 0, "k": [0, 0, 0]}, "a": {"a": 0, "k": [0, 0, 0]},
                       "s": {"a": 0, "k": [100, 100, 100]}},
                "ao": 0, "sc": f"#{r:02x}{g:02x}{b:02x}", "sw": width, "sh": height,
                "ip": 0, "op": n, "st": 0, "bm": 0,
            },
        )  # fmt: skip
    layers.reverse()  # the top layer first
    return {
        "v": LOTTIE_VERSION, "fr": fps, "ip": 0, "op": n, "w": width, "h": height,
        "nm": name, "ddd": 0, "assets": [], "layers": layers,
    }  # fmt: skip


class _Fit(NamedTuple):
    """One stroke at one frame: its polyline (output pixels, less the group's position),
    spans and Bézier pieces."""

    line: FloatArray
    breaks: IntArray
    corners: BoolArray
    ctrls: list[FloatArray]
    counts: list[int]


def _moved(first: tuple[FloatArray, IntArray, BoolArray, bool], line: FloatArray,
           where: Any) -> bool:  # fmt: skip
    """Whether ``line`` (a frame's stroke less its shift) is the stroke's first shape, to
    a millionth of a pixel, with the same spans."""
    return (
        line.shape == first[0].shape
        and np.array_equal(where.breaks, first[1])
        and np.array_equal(where.corners, first[2])
        and bool(np.abs(line - first[0]).max() < 1e-6)
    )


def _length(item: Any) -> int:
    return len(json.dumps(item, separators=(",", ":")))


def _repeated(groups: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Groups in drawing order, where a group that is the one before it moved by a constant
    offset (the same path and styles and opacity, moved: see :func:`_offset`) is a
    repeater's second copy of that one."""
    out: list[dict[str, Any]] = []
    for g in groups:
        before = out[-1] if out else None
        offset = _offset(before, g) if before is not None else None
        if before is None or offset is None:
            out.append(g)
            continue
        copies = {"ty": "rp", "nm": f"{g['nm']} repeated", "c": {"a": 0, "k": 2},
                  "o": {"a": 0, "k": 0}, "m": 1,
                  "tr": {"ty": "tr", "p": {"a": 0, "k": offset}, "a": {"a": 0, "k": [0, 0]},
                         "s": {"a": 0, "k": [100, 100]}, "r": {"a": 0, "k": 0},
                         "so": {"a": 0, "k": 100}, "eo": {"a": 0, "k": 100}}}  # fmt: skip
        before["it"] = [*before["it"][:-1], copies, before["it"][-1]]
        before["nm"] = f"{before['nm']}, {g['nm']}"
    return out


def _offset(a: dict[str, Any], b: dict[str, Any]) -> list[float] | None:
    """The constant offset from group ``a`` to ``b`` if ``b`` is ``a`` moved by it (see
    :func:`_repeated`), else None: the paths' vertices the same moved by a constant (to
    a tenth of a pixel: each is rounded), the positions too (to a hundredth of a pixel)."""
    ia, ib = a["it"], b["it"]
    if len(ia) != len(ib) or any(x.get("ty") == "rp" for x in ia) or len(ia) < 2:
        return None
    if ia[0].get("ty") != "sh" or any(x.get("ty") == "sh" for x in ia[1:]):
        return None  # one path a group (not a compound fill)
    if not all(x == y for x, y in zip(ia[1:-1], ib[1:-1], strict=True)):
        return None
    shape = _path_offset(ia[0]["ks"], ib[0]["ks"])
    ta, tb = ia[-1], ib[-1]
    if shape is None or ta["o"] != tb["o"]:
        return None
    pa, pb = ta["p"], tb["p"]
    if pa["a"] == 0 and pb["a"] == 0:
        tracks = [(pa["k"], pb["k"])]
    elif pa["a"] == 1 and pb["a"] == 1 and [k["t"] for k in pa["k"]] == [k["t"] for k in pb["k"]]:
        tracks = [(x["s"], y["s"]) for x, y in zip(pa["k"], pb["k"], strict=True)]
    else:
        return None
    d = np.array([[q - p for p, q in zip(x, y, strict=True)] for x, y in tracks])
    if np.abs(d - d[0]).max() > 0.11:  # positions rounded to 0.1 units each
        return None
    return [_number(round(float(v), 1)) for v in d.mean(axis=0) + shape]


def _path_offset(ka: dict[str, Any], kb: dict[str, Any]) -> FloatArray | None:
    """The offset by which every vertex of path ``kb`` is path ``ka``'s moved (its tangents
    and keyframes the same; the vertices, rounded, within a unit of it), or None."""
    if ka["a"] != kb["a"]:
        return None
    if ka["a"] == 0:
        pairs = [(ka["k"], kb["k"])]
    else:
        if len(ka["k"]) != len(kb["k"]):
            return None
        pairs = []
        for x, y in zip(ka["k"], kb["k"], strict=True):
            if {k: v for k, v in x.items() if k != "s"} != {k: v for k, v in y.items() if k != "s"}:
                return None
            pairs.append((x["s"][0], y["s"][0]))
    moves = []
    for x, y in pairs:
        if x["i"] != y["i"] or x["o"] != y["o"] or x["c"] != y["c"] or len(x["v"]) != len(y["v"]):
            return None
        moves.append(np.asarray(y["v"], dtype=np.float64) - np.asarray(x["v"], dtype=np.float64))
    d = np.concatenate(moves)
    if len(d) == 0 or (d.max(axis=0) - d.min(axis=0)).max() > 1:  # each vertex rounded
        return None
    out: FloatArray = d.mean(axis=0)
    return out


def _moved_by(f: _Fit, shift: FloatArray) -> _Fit:
    """The stroke carried by ``shift`` (exactly: a fit moves with its polyline)."""
    return _Fit(f.line + shift, f.breaks, f.corners, [c + shift for c in f.ctrls], f.counts)


def _vertices(ctrls: list[FloatArray], closed: bool) -> FloatArray:
    """Lottie's shape of cubic pieces: per vertex its in and out tangents (relative to it)
    and its position, as an (n, 3, 2) array."""
    c = np.array(ctrls)  # (n, 4, 2)
    if closed:
        v, o, i = c[:, 0], c[:, 1] - c[:, 0], np.roll(c[:, 2] - c[:, 3], 1, axis=0)
    else:
        v = np.concatenate([c[:, 0], c[-1:, 3]])
        o = np.concatenate([c[:, 1] - c[:, 0], [[0.0, 0.0]]])
        i = np.concatenate([[[0.0, 0.0]], c[:, 2] - c[:, 3]])
    out: FloatArray = np.stack([i, o, v], axis=1)
    return out


def _shape(value: FloatArray, closed: bool) -> list[dict[str, Any]]:
    rows = _compact(value)
    i, o, v = ([row[j] for row in rows] for j in range(3))
    return [{"i": i, "o": o, "v": v, "c": bool(closed)}]


def _kept(values: list[FloatArray], glide: list[bool], eps: float) -> list[int]:
    """The frames that need a keyframe: a frame is left out when the keyframes around it
    give its value anyway (held unchanged, or on the straight line of a glide, within
    ``eps`` pixels)."""
    kept = [0]
    n = len(values)
    for t in range(1, n):
        a = kept[-1]
        if t + 1 < n and all(glide[u] == glide[a] for u in range(a, t + 1)):
            b = t + 1
            ok = True
            for u in range(a + 1, t + 1):
                f = (u - a) / (b - a) if glide[a] else 0.0
                guess = values[a] + (values[b] - values[a]) * f
                if float(np.abs(guess - values[u]).max()) > eps:
                    ok = False
                    break
            if ok:
                continue
        kept.append(t)
    return kept


def _spread(f: _Fit, pieces: list[int]) -> _Fit:
    """The stroke with at least ``pieces`` in each span: its pieces split in two (the
    curve unchanged) where it has fewer."""
    out: list[FloatArray] = []
    at = 0
    for k, want in zip(f.counts, pieces, strict=True):
        out.extend(split_to(f.ctrls[at : at + k], want))
        at += k
    return _Fit(
        f.line, f.breaks, f.corners, out, [max(k, w) for k, w in zip(f.counts, pieces, strict=True)]
    )


def _number(x: float) -> float:
    """A whole number as an integer (JSON's shortest), others as they are."""
    return int(x) if x == int(x) else x


def _compact(value: FloatArray) -> list[Any]:
    """Rounded numbers as JSON writes them shortest: whole ones as integers (``12`` for
    ``12.0``, ``0`` for ``-0.0``)."""
    return [[[int(x) if x == int(x) else x for x in pair] for pair in row]
            for row in value.tolist()]  # fmt: skip


def _path(per_frame: list[Any], tolerance: float) -> dict[str, Any]:
    """One stroke's path at every frame, with the same vertex count throughout (a frame
    without it holds the last); interpolated between frames of the same structure, with a
    keyframe only where the motion needs one."""
    present = [p for p in per_frame if p is not None]
    fits: list[_Fit] = [p[0] for p in present]
    if len({len(f.counts) for f in fits}) == 1:  # the same spans: the same pieces in each
        # (so that frames glide), the pieces split where a frame has fewer
        most = [int(k) for k in np.max([f.counts for f in fits], axis=0)]
        fits = [f if f.counts == most else _spread(f, most) for f in fits]
    count = max(len(f.ctrls) for f in fits)
    closed = bool(present[0][1])
    made = iter(fits)
    values: list[FloatArray] = []
    keys: list[tuple[Any, ...] | None] = []
    for p in per_frame:
        if p is None:  # not in this frame: the shape shown last (or first), transparent
            values.append(values[-1] if values else np.empty(0))
            keys.append(None)
            continue
        f = next(made)
        values.append(np.round(_vertices(split_to(f.ctrls, count), closed)))  # whole units
        keys.append((tuple(f.counts), len(f.ctrls)) if len(f.ctrls) == count else None)
    first = next(k for k, p in enumerate(per_frame) if p is not None)
    for k in range(first):
        values[k] = values[first]
    if all(np.array_equal(v, values[0]) for v in values):
        return {"a": 0, "k": _shape(values[0], closed)[0]}
    glide = [
        t + 1 < len(values) and keys[t] is not None and keys[t] == keys[t + 1]
        for t in range(len(values))
    ]
    out = []
    for t in _kept(values, glide, eps=max(tolerance - 0.5, 0.0)):
        if glide[t]:
            out.append({"t": t, "s": _shape(values[t], closed),
                        "i": {"x": 1, "y": 1}, "o": {"x": 0, "y": 0}})  # fmt: skip
        else:
            out.append({"t": t, "s": _shape(values[t], closed), "h": 1})
    return {"a": 1, "k": out}


# Lottie's caps (1 butt, 2 round, 3 square) and joins (1 miter, 2 round, 3 bevel).
_CAPS = {"butt": 1, "round": 2, "square": 3}
_JOINS = {"miter": 1, "round": 2, "bevel": 3}


def _group(members: list[list[Any]], s: int, tolerance: float, scale: float) -> dict[str, Any]:
    """The group of stroke ``s`` (and of the others of its compound fill, ``members``, the
    first one's style inking and filling all of them, by its fill rule)."""
    per_frame = members[0]
    present = [p for p in per_frame if p is not None]
    times = list(range(len(per_frame)))
    widths, colours, inks, fills, fill_alpha, opacity = [], [], [], [], [], []
    shown = present[0]
    for p in per_frame:
        if p is None:  # not in this frame: keep the shape shown last, transparent
            opacity.append(0)
        else:
            shown = p
            opacity.append(round(100 * p[3]))
        st: Style = shown[2]
        widths.append(_number(round(st.width * scale, 3)))
        colours.append(_rgba(st.color))
        inks.append(_alpha(st.color) if st.width > 0 else 0)
        fills.append(_rgba(st.fill) if st.fill is not None else None)
        fill_alpha.append(_alpha(st.fill))
    items: list[dict[str, Any]] = [
        {"ty": "sh", "nm": f"stroke {s + m}", "ks": _path(member, tolerance)}
        for m, member in enumerate(members)
    ]
    first: Style = present[0][2]
    ink = {"ty": "st", "c": _hold(times, colours), "o": _hold(times, inks),
           "w": _hold(times, widths), "lc": _CAPS[first.cap], "lj": _JOINS[first.join],
           "ml": 4}  # fmt: skip
    if first.dash and sum(first.dash) > 0:
        ink["d"] = [{"n": "d" if j % 2 == 0 else "g", "nm": f"{j}", "v": {"a": 0, "k": round(
            v * scale, 3)}} for j, v in enumerate(first.dash)] + [
            {"n": "o", "nm": "offset", "v": {"a": 0, "k": round(first.dash_offset * scale, 3)}}
        ]  # fmt: skip
    items.append(ink)
    if any(f is not None for f in fills):
        solid = [f if f is not None else [0, 0, 0, 1] for f in fills]
        rule = 2 if len(members) > 1 and present[0][2].fill_rule == "evenodd" else 1
        items.append({"ty": "fl", "c": _hold(times, solid), "o": _hold(times, fill_alpha),
                      "r": rule})  # fmt: skip
    items.append({"ty": "tr", "p": _position(per_frame), "a": {"a": 0, "k": [0, 0]},
                  "s": {"a": 0, "k": [100, 100]}, "r": {"a": 0, "k": 0},
                  "o": _hold(times, opacity)})  # fmt: skip
    return {"ty": "gr", "nm": f"stroke {s}", "it": items}


def _position(per_frame: list[Any]) -> dict[str, Any]:
    """The group's position at every frame (what its path is carried by), gliding from
    frame to frame as the path does; a frame without the stroke holds the last."""
    shifts: list[list[float]] = []
    for p in per_frame:
        here = [_number(round(float(v), 1)) for v in p[4]] if p is not None else None
        shifts.append(here if here is not None else (shifts[-1] if shifts else []))
    start = next(v for v in shifts if v)
    shifts = [v or start for v in shifts]
    if all(v == shifts[0] for v in shifts):
        return {"a": 0, "k": shifts[0]}
    keys = [
        {"t": t, "s": v, "i": {"x": 1, "y": 1}, "o": {"x": 0, "y": 0}}
        for t, v in enumerate(shifts)
        if t in (0, len(shifts) - 1) or not (shifts[t - 1] == v == shifts[t + 1])
    ]
    return {"a": 1, "k": keys}


def check_lottie(job: Any) -> None:
    """Refuse, before any work, frames that a Lottie animation cannot hold."""
    indices = list(job.indices)
    if indices != list(range(indices[0], indices[0] + len(indices))):
        raise OptionError(f"{job.out}: a Lottie animation holds consecutive frames")


def write_lottie(job: Any) -> int:
    """The writer: ``.json`` (Lottie) or ``.lottie`` (a dotLottie archive holding it)."""
    opts: LottieOptions = job.options
    indices = list(job.indices)
    check_lottie(job)
    frames = list(job.scene.frames(indices, fps=job.fps))
    doc = lottie_document(
        frames, canvas=(job.scene.width, job.scene.height), fps=job.rate, options=opts,
        name=job.out.stem, background=job.scene.background,
    )  # fmt: skip
    text = json.dumps(doc, separators=(",", ":"))
    job.advance(len(indices))
    with atomic_path(job.out) as tmp:
        if job.format == "dotlottie":
            buf = io.BytesIO()
            with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
                manifest = {"version": "1", "generator": "inbetweener",
                            "animations": [{"id": job.out.stem}]}  # fmt: skip
                z.writestr("manifest.json", json.dumps(manifest))
                z.writestr(f"animations/{job.out.stem}.json", text)
            tmp.write_bytes(buf.getvalue())
        else:
            tmp.write_text(text, encoding="utf-8")
    return 0


def _outline_polygons(line: FloatArray, widths: FloatArray, *, tolerance: float) -> list[Any]:
    """The outline of a stroke of varying width along ``line`` (widths in the same units) as
    polygons within ``tolerance``: the discs (as polygons) and hulls of
    :func:`..backends.weight.weight_outline`, united by skia's path operations (holes by
    the even-odd rule)."""
    import skia

    discs, hulls = weight_outline(line, widths)
    path = skia.Path()
    path.setFillType(skia.PathFillType.kWinding)
    for x, y, r in discs:
        if r <= 0:
            continue
        sides = max(8, math.ceil(math.pi / math.acos(max(-1.0, 1.0 - tolerance / r))))
        # a polygon whose edges' middles are on the circle, turning as the hulls do
        a = -np.linspace(0.0, 2 * math.pi, sides, endpoint=False)
        rr = r / math.cos(math.pi / sides)
        path.addPoly([skia.Point(float(x + rr * math.cos(t)), float(y + rr * math.sin(t)))
                      for t in a], True)  # fmt: skip
    for h in hulls:
        path.addPoly([skia.Point(float(px), float(py)) for px, py in h], True)
    union = skia.Simplify(path)  # non-overlapping contours, holes by the even-odd rule
    polygons: list[Any] = []
    current: list[list[int]] = []
    for verb, points in skia.Path.Iter(union, False):
        if verb == skia.Path.Verb.kMove_Verb:
            current = [[round(points[0].x()), round(points[0].y())]]
        elif verb == skia.Path.Verb.kLine_Verb:
            q = [round(points[1].x()), round(points[1].y())]
            if q != current[-1]:
                current.append(q)
        elif verb in (skia.Path.Verb.kClose_Verb, skia.Path.Verb.kDone_Verb):
            if len(current) >= 3:
                polygons.append(current)
            current = []
    if len(current) >= 3:
        polygons.append(current)
    return polygons


def _weighted_group(per_frame: list[Any], s: int) -> dict[str, Any]:
    """The ink of stroke ``s`` drawn with a line weight: its outline's polygons at every
    frame (held from frame to frame, as many paths as the frame with the most), filled by
    the ink's colour."""
    times = list(range(len(per_frame)))
    count = max((len(p[0]) for p in per_frame if p is not None), default=0)
    items: list[dict[str, Any]] = []
    for c in range(count):
        polys = [p[0][c] if p is not None and c < len(p[0]) else None for p in per_frame]
        # lottie-web keeps a shape's first vertex count: every frame's polygon is given the
        # most (its last vertex repeated), a frame without it one point repeated
        most = max(len(q) for q in polys if q is not None)
        values = []
        for poly in polys:
            v = poly + [poly[-1]] * (most - len(poly)) if poly is not None else [[0, 0]] * most
            zeros = [[0, 0]] * most
            values.append([{"i": zeros, "o": zeros, "v": v, "c": poly is not None}])
        items.append({"ty": "sh", "nm": f"weight {s}.{c}", "ks": _hold(times, values, shape=True)})
    shown = next(p for p in per_frame if p is not None)
    colours, alphas, opacity = [], [], []
    for p in per_frame:
        shown = p if p is not None else shown
        colours.append(_rgba(shown[1].color))
        alphas.append(_alpha(shown[1].color))
        opacity.append(round(100 * p[2]) if p is not None else 0)
    # the outline's holes (a loop's inside) by the even-odd rule, as skia's union gives them
    items.append({"ty": "fl", "c": _hold(times, colours), "o": _hold(times, alphas), "r": 2})
    items.append({"ty": "tr", "p": {"a": 0, "k": [0, 0]}, "a": {"a": 0, "k": [0, 0]},
                  "s": {"a": 0, "k": [100, 100]}, "r": {"a": 0, "k": 0},
                  "o": _hold(times, opacity)})  # fmt: skip
    return {"ty": "gr", "nm": f"weight {s}", "it": items}
