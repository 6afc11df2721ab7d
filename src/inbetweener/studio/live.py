"""Live redraws for the sliders: an analog figure's pots, a turning head's yaw, pitch, roll.

Each request names a shot of the document and the slider values; the answer is the drawn
figure's polylines. The figure is built once per (shot, figure) and then only evaluated
(SPEC section 5: the pots are turned, the equations stay), so a redraw costs well under a
display frame. A turning head is projected by the core through a one-frame scene of the
same shot, so the studio and ``inbetweener render`` draw the same head.
"""

from __future__ import annotations

import copy
import json
import threading
from collections import OrderedDict
from typing import Any

import numpy as np

from ..core.drawing import Drawing
from ..errors import InbetweenerError
from ..frame import Layer
from ..scene import scene_from_json
from .geometry import encode_layer, encode_layer_binary, located

__all__ = ["TURN_AXES", "LiveFigures", "track_values"]

TURN_AXES = {"yaw": (-90.0, 90.0), "pitch": (-60.0, 60.0), "roll": (-45.0, 45.0)}
LIVE_TOLERANCE = 0.5
# A slider's positions. When a drag begins, the figure is evaluated at every one of them at
# once (one matrix product per curve, as for the frames of a shot), so each redraw while
# dragging only looks its row up: the pots turn, the equations stay.
SWEEP_STEPS = 200


class LiveError(InbetweenerError):
    """A live request that names no usable shot."""


def _shot(doc: Any, layer: int, shot: int) -> dict[str, Any]:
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
        self._sweeps: OrderedDict[str, Any] = OrderedDict()  # key -> curves, or None: computing
        self._lock = threading.Lock()

    def figure(self, doc: Any, layer: int, shot: int) -> Any:
        """The figure of an analog shot (bundled or the scene's own), placed as the shot
        places it."""
        import dataclasses

        from ..analog import builtin, builtin_names, figure_from_json

        s = _shot(doc, layer, shot)
        if s.get("kind") != "analog":
            raise LiveError(f"layers[{layer}].shots[{shot}]: not an analog shot")
        spec = s.get("figure")
        figures = doc.get("figures") or {}
        key = json.dumps([spec, figures.get(spec) if isinstance(spec, str) else None,
                          s.get("place")], sort_keys=True)  # fmt: skip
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
        self._figures[key] = fig
        while len(self._figures) > self.keep:
            self._figures.popitem(last=False)
        return fig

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
        clean = {
            k: float(v)
            for k, v in values.items()
            if k in fig.pot_names and isinstance(v, (int, float)) and not isinstance(v, bool)
        }
        sweep = values.get("sweep")
        if isinstance(sweep, str) and sweep in fig.pot_names:
            row = self._swept(fig, sweep, clean)
            if row is not None:
                drawing = Drawing.from_polylines(
                    [np.stack([z.real, z.imag], axis=1) for z in row],
                    closed=[c.closed for c in fig.curves],
                )
                return Layer(drawing, tuple(c.style for c in fig.curves))
        drawn = fig.draw(clean)
        return Layer(drawn.drawing, drawn.styles)

    def _swept(self, fig: Any, pot: str, values: dict[str, float]) -> list[Any] | None:
        """The figure's curves at ``values`` from the sweep of ``pot`` (the other pots as
        they are), when that value is one of the slider's positions; the sweep is computed
        in the background the first time it is asked for."""
        p = next(q for q in fig.pots if q.name == pot)
        v = values.get(pot, p.default)
        span = p.high - p.low
        if span <= 0:
            return None
        k = round((v - p.low) / span * SWEEP_STEPS)
        if not 0 <= k <= SWEEP_STEPS or abs(p.low + k * span / SWEEP_STEPS - v) > 1e-9 * span:
            return None
        others = sorted((n, x) for n, x in values.items() if n != pot)
        key = json.dumps([id(fig), pot, others])
        with self._lock:
            if key in self._sweeps:
                table = self._sweeps[key]
                return None if table is None else [c[k] for c in table]
            self._sweeps[key] = None
            while len(self._sweeps) > 2:  # a sweep is a few MB; keep the last ones
                self._sweeps.popitem(last=False)

        def compute() -> None:
            grid = p.low + np.arange(SWEEP_STEPS + 1) * (span / SWEEP_STEPS)
            try:
                # At t = 0 and frame 0, as ``Figure.draw`` draws a single setting.
                curves = fig.evaluate({**values, pot: grid}, frames=len(grid), t=0.0, f=0.0)
            except InbetweenerError:
                curves = None
            with self._lock:
                if curves is None:
                    self._sweeps.pop(key, None)
                elif key in self._sweeps:
                    self._sweeps[key] = curves

        threading.Thread(target=compute, name="sweep", daemon=True).start()
        return None

    def turn_binary(
        self, doc: Any, layer: int, shot: int, values: dict[str, Any], extra: dict[str, Any]
    ) -> bytes:
        drawn = self._turn(doc, layer, shot, values)
        return encode_layer_binary(drawn, tolerance=LIVE_TOLERANCE, extra=extra)

    def turn(self, doc: Any, layer: int, shot: int, values: dict[str, Any]) -> dict[str, Any]:
        return encode_layer(self._turn(doc, layer, shot, values), tolerance=LIVE_TOLERANCE)

    def _turn(self, doc: Any, layer: int, shot: int, values: dict[str, Any]) -> Layer:
        """The turning head of shot ``shot`` seen at the sliders' yaw, pitch and roll."""
        s = copy.deepcopy(_shot(doc, layer, shot))
        if s.get("kind") != "turn":
            raise LiveError(f"layers[{layer}].shots[{shot}]: not a turning head")
        tracks = dict(s.get("tracks") or {})
        frame = values.get("frame", 0)
        frame = int(frame) if isinstance(frame, int) and not isinstance(frame, bool) else 0
        for axis, (lo, hi) in TURN_AXES.items():
            v = values.get(axis)
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                tracks[axis] = {"keys": [[0, max(lo, min(hi, float(v)))]]}
            elif axis in tracks:
                tracks[axis] = {"keys": [[0, _value_at(tracks[axis], frame)]]}
        for axis in list(tracks):
            if axis not in TURN_AXES:
                tracks[axis] = {"keys": [[0, _value_at(tracks[axis], frame)]]}
        s["tracks"] = tracks
        s["frames"] = 1
        features = s.get("features")
        mini = {
            "format": "inbetweener/scene",
            "version": 2,
            "canvas": doc.get("canvas", {}),
            "curve": doc.get("curve", "analog"),
            "styles": doc.get("styles", {}),
            "drawings": {features: (doc.get("drawings") or {}).get(features)},
            "layers": [{"name": "head", "shots": [s]}],
        }
        try:
            scene = scene_from_json(mini, source="scene")
        except InbetweenerError as exc:
            raise LiveError(located(exc, source="scene")["message"]) from None
        return scene.frame(0).layers[0]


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
