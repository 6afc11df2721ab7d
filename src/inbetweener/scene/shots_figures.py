"""Shots of figures made by equations: ``analog`` (SPEC section 5) and ``turn`` (section 6).

An analog figure is a function of time: its pots follow keyframed tracks, its expressions
read t (seconds) and f (the frame), so any instant can be drawn. A turning head projects its
frontal features for the view of that instant. Neither computes a frame before it is asked.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .._types import FloatArray
from ..core.drawing import DrawingError
from ..core.smooth import Method
from ..core.timing import TimingError
from ..errors import InbetweenerError
from ..frame import Layer
from ..style import GRID_STYLE, Style
from .clips import FigureClip, TurnClip
from .context import Context, Loc

if TYPE_CHECKING:
    from ..analog.model import FigureModel
    from ..surface import Projected
    from .model import AnalogShot, TrackModel, TurnShot

__all__ = ["compile_analog", "compile_turn", "turned_layer"]


def _tracks(
    ctx: Context, tracks: dict[str, TrackModel], frames: int, loc: Loc
) -> dict[str, Callable[[FloatArray], FloatArray]]:
    """Each track as a function of the shot's local frame position."""
    from ..analog import Track

    out: dict[str, Callable[[FloatArray], FloatArray]] = {}
    for name, tm in tracks.items():
        here: Loc = [*loc, "tracks", name]
        timing = ctx.timing(tm.timing, [*here, "timing"])
        try:
            track = Track(name, tuple((int(k), float(v)) for k, v in tm.keys), timing)
            track.at(np.array([0.0]))
        except TimingError as exc:
            raise ctx.fail(here, str(exc)) from None
        out[name] = track.at
    return out


def _figure(ctx: Context, spec: str | FigureModel, loc: Loc) -> Any:
    from ..analog import builtin, builtin_names, figure_from_model

    if isinstance(spec, str):
        if spec in ctx.model.figures:
            ctx.use("figures", spec)
            spec = ctx.model.figures[spec]
        elif spec in builtin_names():
            ctx.use("figures", spec)
            return builtin(spec)
        else:
            known = sorted(set(ctx.model.figures) | set(builtin_names()))
            raise ctx.fail(loc, f"figure {spec!r} does not exist (figures: {', '.join(known)})")
    ctx.use("figures", spec.name)
    try:
        return figure_from_model(spec)
    except InbetweenerError as exc:
        raise ctx.fail(loc, str(exc)) from None


def compile_analog(ctx: Context, shot: AnalogShot, loc: Loc) -> FigureClip:
    figure = _figure(ctx, shot.figure, [*loc, "figure"])
    if shot.place is not None:
        figure = dataclasses.replace(
            figure, origin=(shot.place.x, shot.place.y), scale=shot.place.scale
        )
    if shot.out_of_range is not None:
        figure = dataclasses.replace(figure, clamp=shot.out_of_range == "clamp")
    for pot in shot.tracks:
        if pot not in figure.pot_names:
            raise ctx.fail(
                [*loc, "tracks", pot],
                f"figure {figure.name!r} has no pot {pot!r} (pots: {', '.join(figure.pot_names)})",
            )
    tracks = _tracks(ctx, shot.tracks, shot.frames, loc)
    fps = ctx.fps
    every = np.arange(shot.frames, dtype=np.float64)

    def evaluate(w: FloatArray) -> list[Any]:
        values = {pot: fn(w) for pot, fn in tracks.items()}
        return list(figure.evaluate(values, frames=len(w), t=w / fps, f=w))

    try:
        # Every pot over every frame (cheap) and the first frame's curves, checked at load.
        for pot, fn in tracks.items():
            figure._pot_values({pot: fn(every)}, shot.frames)
        first = figure.draw({pot: float(fn(np.zeros(1))[0]) for pot, fn in tracks.items()})
        evaluate(np.zeros(1))
    except InbetweenerError as exc:
        raise ctx.fail(loc, str(exc)) from None
    return FigureClip(first.drawing, first.styles, shot.frames, _located(ctx, loc, evaluate))


def _located(
    ctx: Context, loc: Loc, fn: Callable[[FloatArray], Any]
) -> Callable[[FloatArray], Any]:
    """``fn`` with its errors located in the scene file (errors found mid-render)."""

    def run(w: FloatArray) -> Any:
        try:
            return fn(w)
        except InbetweenerError as exc:
            raise ctx.fail(loc, str(exc)) from None

    return run


def _surface(ctx: Context, spec: Any, loc: Loc) -> Any:
    from ..surface import Surface

    try:
        if spec == "head":
            return Surface.head()
        if spec == "sphere":
            return Surface.ellipsoid(1.0, 1.0, 1.0)
        # The models, or the quick check's records of them (scene/quick_check.py): told
        # apart by the field each has alone, as the schema's union tells them apart.
        if hasattr(spec, "ellipsoid"):
            return Surface.ellipsoid(*spec.ellipsoid)
        if hasattr(spec, "expression"):
            return Surface.expression(
                spec.expression, extent=spec.extent, where=f"{ctx.where(loc)}.expression"
            )
        if hasattr(spec, "samples"):
            return Surface.fit([list(r) for r in spec.samples])
    except InbetweenerError as exc:
        raise ctx.fail(loc, str(exc)) from None
    raise ctx.fail(loc, f"unknown surface {spec!r}")  # pragma: no cover - the model refuses


def compile_turn(ctx: Context, shot: TurnShot, loc: Loc) -> TurnClip:
    from ..surface import View, project_features

    surface = _surface(ctx, shot.surface, [*loc, "surface"])
    ctx.use("surfaces", surface.name)
    features = ctx.drawing(shot.features, [*loc, "features"])
    feature_styles = ctx.drawing_styles[shot.features]
    outline_style = (
        ctx.style(shot.outline_style, [*loc, "outline_style"])
        if shot.outline_style
        else feature_styles[0]
    )
    grid_style = ctx.style(shot.grid_style, [*loc, "grid_style"]) if shot.grid_style else GRID_STYLE
    tracks = _tracks(ctx, shot.tracks, shot.frames, loc)
    v = shot.view
    frontal = View((v.x, v.y), v.scale)
    curve: Method = "analog" if ctx.model.curve == "polyline" else ctx.model.curve

    def at(name: str, w: float, default: float) -> float:
        fn = tracks.get(name)
        return default if fn is None else float(fn(np.array([w]))[0])

    def project(w: float) -> Layer:
        view = View(
            (at("x", w, v.x), at("y", w, v.y)),
            at("scale", w, v.scale),
            yaw=at("yaw", w, 0.0),
            pitch=at("pitch", w, 0.0),
            roll=at("roll", w, 0.0),
            projection=v.projection,
            distance=at("distance", w, v.distance),
        )
        if not (view.scale > 0 and view.distance > 1.0):
            raise ctx.fail(
                [*loc, "tracks"],
                f"frame {w:g}: the view's scale must stay above 0 and its distance above 1",
            )
        try:
            proj = project_features(
                features,
                surface,
                view,
                frontal=frontal,
                # The features' curves as the scene draws them where no style says otherwise.
                method=curve,
                outline=shot.outline,
                wireframe=shot.wireframe,
            )
        except InbetweenerError as exc:
            raise ctx.fail([*loc, "features"], str(exc)) from None
        try:
            layer = turned_layer(
                proj, feature_styles, outline_style=outline_style, grid_style=grid_style
            )
        except DrawingError as exc:
            raise ctx.fail(loc, f"frame {w:g}: {exc}") from None
        if layer is None:
            raise ctx.fail(loc, f"frame {w:g}: nothing of the head is in view")
        return layer

    project(0.0)  # the first frame is checked at load: a face off the surface is reported
    return TurnClip(shot.frames, project)


def turned_layer(
    proj: Projected,
    feature_styles: Sequence[Style],
    *,
    outline_style: Style,
    grid_style: Style = GRID_STYLE,
) -> Layer | None:
    """One view of a turning head as a layer (None if nothing of it is in view): the outline
    first (its fill is the head), then the grid, then the visible runs of the features, each
    in its feature's style. Everything is dense samples already: drawn as polylines, not
    re-smoothed. Raises :class:`DrawingError` if a run cannot be drawn."""
    from ..surface import as_drawing

    flat = dataclasses.replace
    has_outline = proj.outline is not None
    parts = ([proj.outline] if proj.outline is not None else []) + list(proj.grid)
    styles: list[Style] = ([flat(outline_style, curve="polyline")] if has_outline else []) + [
        flat(grid_style, curve="polyline")
    ] * len(proj.grid)
    parts += proj.runs
    # A partly hidden closed feature comes as a fill ring without ink, then its inked runs.
    styles += [
        flat(feature_styles[s], curve="polyline", width=feature_styles[s].width * ink)
        for s, ink in zip(proj.run_feature, proj.run_ink, strict=True)
    ]
    if not parts:
        return None
    closed = [0] if has_outline else []
    first_run = len(parts) - len(proj.runs)
    closed += [first_run + k for k, c in enumerate(proj.run_closed) if c]
    return Layer(as_drawing(parts, closed=closed), tuple(styles))
