"""Live redraws for the sliders: an analog figure's pots, a turning head's yaw, pitch, roll.

Each request names a shot of the document and the slider values; the answer is the drawn
figure's polylines. The figure is built once per (shot, figure) and then only evaluated
(SPEC section 5: the pots are turned, the equations stay), so a redraw costs well under a
display frame. A turning head is projected by the core through a one-frame scene of the
same shot, so the studio and ``inbetweener render`` draw the same head. While a slider is
dragged the page draws from a sweep instead (:mod:`.sweep`), and asks here only for the
positions the sweep does not have yet.
"""

from __future__ import annotations

import copy
import json
import threading
from collections import OrderedDict
from typing import Any

from ..errors import InbetweenerError
from ..frame import Layer
from ..scene import scene_from_json
from .geometry import encode_layer, encode_layer_binary, located

__all__ = [
    "LIVE_TOLERANCE",
    "TURN_AXES",
    "LiveError",
    "LiveFigures",
    "live_shot",
    "pot_values",
    "track_values",
    "turn_document",
]

TURN_AXES = {"yaw": (-90.0, 90.0), "pitch": (-60.0, 60.0), "roll": (-45.0, 45.0)}
LIVE_TOLERANCE = 0.5


class LiveError(InbetweenerError):
    """A live request that names no usable shot."""


def live_shot(doc: Any, layer: int, shot: int) -> dict[str, Any]:
    """Shot ``shot`` of layer ``layer`` of the document, or :class:`LiveError`."""
    try:
        s = doc["layers"][layer]["shots"][shot]
    except (KeyError, IndexError, TypeError):
        raise LiveError(f"layers[{layer}].shots[{shot}]: there is no such shot") from None
    if not isinstance(s, dict):
        raise LiveError(f"layers[{layer}].shots[{shot}]: not a shot")
    return s


class LiveFigures:
    """Figures and heads ready to redraw, the last few kept."""

    def __init__(self, keep: int = 8) -> None:
        self._figures: OrderedDict[str, Any] = OrderedDict()
        self.keep = keep
        self._lock = threading.Lock()

    def figure(self, doc: Any, layer: int, shot: int) -> Any:
        """The figure of an analog shot (bundled or the scene's own), placed as the shot
        places it."""
        import dataclasses

        from ..analog import builtin, builtin_names, figure_from_json

        s = live_shot(doc, layer, shot)
        if s.get("kind") != "analog":
            raise LiveError(f"layers[{layer}].shots[{shot}]: not an analog shot")
        spec = s.get("figure")
        figures = doc.get("figures") or {}
        key = self.figure_key(doc, layer, shot)
        with self._lock:
            hit = self._figures.get(key)
            if hit is not None:
                self._figures.move_to_end(key)
                return hit
        if isinstance(spec, str) and spec in figures:
            fig = figure_from_json(figures[spec], where=f"figures.{spec}")
        elif isinstance(spec, str) and spec in builtin_names():
            fig = builtin(spec)
        elif isinstance(spec, dict):
            fig = figure_from_json(spec, where=f"layers[{layer}].shots[{shot}].figure")
        else:
            raise LiveError(f"layers[{layer}].shots[{shot}].figure: no figure {spec!r}")
        place = s.get("place")
        if isinstance(place, dict):
            fig = dataclasses.replace(
                fig,
                origin=(float(place.get("x", 0.0)), float(place.get("y", 0.0))),
                scale=float(place.get("scale", 1.0)),
            )
        with self._lock:
            self._figures[key] = fig
            while len(self._figures) > self.keep:
                self._figures.popitem(last=False)
        return fig

    def figure_key(self, doc: Any, layer: int, shot: int) -> str:
        """What names the figure of an analog shot (its spec and its placing)."""
        s = live_shot(doc, layer, shot)
        spec = s.get("figure")
        figures = doc.get("figures") or {}
        return json.dumps([spec, figures.get(spec) if isinstance(spec, str) else None,
                           s.get("place")], sort_keys=True)  # fmt: skip

    def pots(self, doc: Any, layer: int, shot: int) -> list[dict[str, Any]]:
        fig = self.figure(doc, layer, shot)
        return [
            {"name": p.name, "low": p.low, "high": p.high, "default": p.default} for p in fig.pots
        ]

    def analog(self, doc: Any, layer: int, shot: int, values: dict[str, Any]) -> dict[str, Any]:
        return encode_layer(self._analog(doc, layer, shot, values), tolerance=LIVE_TOLERANCE)

    def analog_binary(
        self, doc: Any, layer: int, shot: int, values: dict[str, Any], extra: dict[str, Any]
    ) -> bytes:
        drawn = self._analog(doc, layer, shot, values)
        return encode_layer_binary(drawn, tolerance=LIVE_TOLERANCE, extra=extra)

    def _analog(self, doc: Any, layer: int, shot: int, values: dict[str, Any]) -> Layer:
        fig = self.figure(doc, layer, shot)
        clean = pot_values(fig, values)
        drawn = fig.draw(clean)
        return Layer(drawn.drawing, drawn.styles)

    def turn_binary(
        self, doc: Any, layer: int, shot: int, values: dict[str, Any], extra: dict[str, Any]
    ) -> bytes:
        drawn = self._turn(doc, layer, shot, values)
        return encode_layer_binary(drawn, tolerance=LIVE_TOLERANCE, extra=extra)

    def turn(self, doc: Any, layer: int, shot: int, values: dict[str, Any]) -> dict[str, Any]:
        return encode_layer(self._turn(doc, layer, shot, values), tolerance=LIVE_TOLERANCE)

    def _turn(self, doc: Any, layer: int, shot: int, values: dict[str, Any]) -> Layer:
        """The turning head of shot ``shot`` seen at the sliders' yaw, pitch and roll."""
        try:
            scene = scene_from_json(turn_document(doc, layer, shot, values), source="scene")
        except InbetweenerError as exc:
            raise LiveError(located(exc, source="scene")["message"]) from None
        return scene.frame(0).layers[0]


def pot_values(fig: Any, values: dict[str, Any]) -> dict[str, float]:
    """The numbers of ``values`` that name pots of ``fig`` (the rest is ignored)."""
    return {
        k: float(v)
        for k, v in values.items()
        if k in fig.pot_names and isinstance(v, (int, float)) and not isinstance(v, bool)
    }


def turn_document(
    doc: Any,
    layer: int,
    shot: int,
    values: dict[str, Any],
    *,
    axis: str | None = None,
    along: list[float] | None = None,
) -> dict[str, Any]:
    """A scene of one turning head: shot ``shot`` of ``doc`` seen at the sliders' ``values``
    (yaw, pitch, roll; the other tracks as they are at ``values["frame"]``), one frame. With
    ``axis`` and ``along``, frame j shows that axis at ``along[j]`` (a slider's sweep)."""
    s = copy.deepcopy(live_shot(doc, layer, shot))
    if s.get("kind") != "turn":
        raise LiveError(f"layers[{layer}].shots[{shot}]: not a turning head")
    tracks = dict(s.get("tracks") or {})
    frame = values.get("frame", 0)
    frame = int(frame) if isinstance(frame, int) and not isinstance(frame, bool) else 0
    for name, (lo, hi) in TURN_AXES.items():
        v = values.get(name)
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            tracks[name] = {"keys": [[0, max(lo, min(hi, float(v)))]]}
        elif name in tracks:
            tracks[name] = {"keys": [[0, _value_at(tracks[name], frame)]]}
    for name in list(tracks):
        if name not in TURN_AXES:
            tracks[name] = {"keys": [[0, _value_at(tracks[name], frame)]]}
    s["frames"] = 1
    if axis is not None and along:
        tracks[axis] = {"keys": [[j, v] for j, v in enumerate(along)]}
        s["frames"] = len(along)
    s["tracks"] = tracks
    features = s.get("features")
    return {
        "format": "inbetweener/scene",
        "version": 2,
        "canvas": doc.get("canvas", {}),
        "curve": doc.get("curve", "analog"),
        "styles": doc.get("styles", {}),
        "drawings": {features: (doc.get("drawings") or {}).get(features)},
        "layers": [{"name": "head", "shots": [s]}],
    }


def track_values(doc: Any, layer: int, shot: int, frame: float) -> dict[str, float]:
    """Every track of a shot at ``frame`` (the shot's own frames), as the renderer reads
    them: the core's :class:`~inbetweener.analog.Track` with the scene's timings."""
    from ..analog import Track
    from ..scene.context import Context
    from ..scene.load import validate_scene

    model, _, _ = validate_scene(doc, source="scene")
    try:
        sm = model.layers[layer].shots[shot]
    except IndexError:
        raise LiveError(f"layers[{layer}].shots[{shot}]: there is no such shot") from None
    ctx = Context(model, "scene")
    out = {}
    for name, tm in (getattr(sm, "tracks", None) or {}).items():
        loc: list[str | int] = ["layers", layer, "shots", shot, "tracks", name]
        keys = tuple((int(k), float(v)) for k, v in tm.keys)
        track = Track(name, keys, ctx.timing(tm.timing, loc))
        out[name] = float(track.at([frame])[0])
    return out


def _value_at(track: Any, frame: int) -> float:
    keys = track.get("keys") if isinstance(track, dict) else None
    if not keys:
        return 0.0
    best = keys[0]
    for k in keys:
        if k[0] <= frame:
            best = k
    return float(best[1])
