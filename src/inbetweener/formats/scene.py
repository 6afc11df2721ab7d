"""Scene files: load, check every reference, and compute the frames (SPEC section 4).

A scene holds the canvas, named styles, drawings and motion paths, and a list of shots
(``hold``, ``type1`` with chained keys, ``type2``). :func:`load_scene` validates the file and
reports the first problem with the file name and the JSON path, e.g.
``scene.json: shots[2].parts[0].tip: point 57 does not exist; drawing 'wave_b' has 41 points``.
Frames are computed per shot, once, and looked up by index; rendering a frame range is a
pure function of the scene and the range.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from pydantic import ValidationError

from ..core.drawing import Drawing, DrawingError
from ..core.inbetween import Frames, Part, first_difference, inbetween
from ..core.paths import MotionPath
from ..core.timing import Ease, Linear, ReadPoints, SpacingChart, Timing, TimingError
from ..style import RGBA, Style, parse_colour
from .drawing_json import parse_point_rows
from .jsonio import FormatError, read_json, where
from .scene_model import (
    SHOT_KINDS,
    AnalogShot,
    DrawingModel,
    HoldShot,
    PartModel,
    SceneModel,
    StyleModel,
    TurnShot,
    Type1Shot,
    Type2Shot,
)

__all__ = [
    "Frame",
    "Layer",
    "Scene",
    "Style",
    "load_scene",
    "parse_colour",
    "scene_from_json",
]

Loc = list[str | int]


DEFAULT_STYLE = Style()


def style_from_model(model: StyleModel) -> Style:
    fill = parse_colour(model.fill) if model.fill else None
    return Style(
        width=model.width,
        color=parse_colour(model.color),
        fill=fill,
        curve=model.curve,
        marks=model.marks,
    )


@dataclass(frozen=True)
class Layer:
    """One drawing of a frame with a style per stroke."""

    drawing: Drawing
    styles: tuple[Style, ...]


@dataclass(frozen=True)
class Frame:
    """Frame ``index`` of a scene: its layers, and whether it is a key drawing."""

    index: int
    layers: tuple[Layer, ...]
    is_key: bool = False


@dataclass(frozen=True)
class _ShotFrames:
    """The frames of one transition of a shot, with what the sheets need to show it."""

    frames: Frames | None
    styles: tuple[Style, ...]
    key_frames: frozenset[int]
    paths: tuple[NDArray[np.float64], ...] = ()
    layers: tuple[Layer, ...] | None = None  # frames whose strokes change (a turning head)

    def __len__(self) -> int:
        return len(self.layers) if self.layers is not None else len(self.frames or ())

    def layer(self, j: int) -> Layer:
        if self.layers is not None:
            return self.layers[j]
        assert self.frames is not None
        return Layer(self.frames[j], self.styles)


@dataclass(frozen=True)
class Scene:
    """A validated scene, ready to give frames."""

    model: SceneModel
    source: str
    drawings: dict[str, Drawing]
    paths: dict[str, MotionPath]
    styles: dict[str, Style]
    _pieces: tuple[_ShotFrames, ...] = field(repr=False)

    @property
    def width(self) -> int:
        return self.model.canvas.width

    @property
    def height(self) -> int:
        return self.model.canvas.height

    @property
    def fps(self) -> float:
        return self.model.canvas.fps

    @property
    def background(self) -> RGBA:
        return parse_colour(self.model.canvas.background)

    @cached_property
    def _offsets(self) -> NDArray[np.int64]:
        return np.concatenate([[0], np.cumsum([len(p) for p in self._pieces])])

    @property
    def frame_count(self) -> int:
        return int(self._offsets[-1])

    def frame(self, index: int) -> Frame:
        if not 0 <= index < self.frame_count:
            raise IndexError(f"frame {index} does not exist; the scene has {self.frame_count}")
        k = int(np.searchsorted(self._offsets, index, side="right") - 1)
        piece, j = self._pieces[k], index - int(self._offsets[k])
        return Frame(index, (piece.layer(j),), j in piece.key_frames)

    def frames(self, indices: Sequence[int] | range | None = None) -> Iterator[Frame]:
        for j in indices if indices is not None else range(self.frame_count):
            yield self.frame(j)

    def motion_paths(self) -> list[NDArray[np.float64]]:
        """Every motion path's smoothed line (for onion-skin sheets)."""
        return [line for p in self._pieces for line in p.paths]


def load_scene(path: str | os.PathLike[str]) -> Scene:
    """Read and validate a scene file; errors name the file and the JSON path."""
    return scene_from_json(read_json(path), source=str(path), base=Path(path).parent)


def _pydantic_message(source: str, exc: ValidationError) -> str:
    err = exc.errors()[0]
    loc: Loc = [p for p in err["loc"] if p not in SHOT_KINDS]
    # Union members add their type names to the location; keep the user's path only.
    loc = [p for p in loc if not (isinstance(p, str) and ("[" in p or p in _TYPE_WORDS))]
    msg = err["msg"]
    if err["type"] == "union_tag_invalid":
        msg = f"unknown shot kind {err['input'].get('kind')!r}; expected {', '.join(SHOT_KINDS)}"
    elif err["type"] == "union_tag_not_found":
        msg = f"a shot needs a 'kind': {', '.join(SHOT_KINDS)}"
    elif err["type"] == "extra_forbidden":
        msg = "unknown field"
    elif err["type"] == "missing":
        msg = "required field is missing"
    return f"{source}: {where(loc)}: {msg}"


_TYPE_WORDS = {"int", "str", "float", "list", "tuple", "dict", "literal", "function-after"}


def scene_from_json(obj: Any, *, source: str = "<scene>", base: Path | None = None) -> Scene:
    if isinstance(obj, dict):
        version = obj.get("version", 1)
        if version != 1:
            raise FormatError(
                f"{source}: version: this inbetweener reads scene version 1, "
                f"the file is version {version!r}"
            )
    try:
        model = SceneModel.model_validate(obj)
    except ValidationError as exc:
        raise FormatError(_pydantic_message(source, exc)) from None
    return _Compiler(model, source).compile()


class _Compiler:
    def __init__(self, model: SceneModel, source: str) -> None:
        self.model = model
        self.source = source

    def fail(self, loc: Loc, message: str) -> FormatError:
        return FormatError(f"{self.source}: {where(loc)}: {message}")

    def compile(self) -> Scene:
        m = self.model
        styles = {name: style_from_model(s) for name, s in m.styles.items()}
        self.styles = styles
        drawings: dict[str, Drawing] = {}
        for name, dm in m.drawings.items():
            drawings[name] = parse_point_rows(
                [list(r) for r in dm.points],
                dm.closed,
                source=self.source,
                path=["drawings", name, "points"],
            )
            self._stroke_styles(name, dm, drawings[name])
        paths: dict[str, MotionPath] = {}
        for name, pm in m.paths.items():
            d = parse_point_rows(
                [list(r) for r in pm.points], [], source=self.source, path=["paths", name, "points"]
            )
            if len(d.strokes) != 1:
                raise self.fail(
                    ["paths", name, "points"],
                    f"a motion path is one stroke; this one has {len(d.strokes)}",
                )
            paths[name] = MotionPath(d)
        self.drawings, self.paths = drawings, paths
        pieces: list[_ShotFrames] = []
        for k, shot in enumerate(m.shots):
            loc: Loc = ["shots", k]
            if isinstance(shot, HoldShot):
                pieces.append(self._hold(shot, loc))
            elif isinstance(shot, Type1Shot):
                pieces.extend(self._type1(shot, loc))
            elif isinstance(shot, Type2Shot):
                pieces.append(self._type2(shot, loc))
            elif isinstance(shot, AnalogShot):
                pieces.append(self._analog(shot, loc))
            elif isinstance(shot, TurnShot):
                pieces.append(self._turn(shot, loc))
        return Scene(m, self.source, drawings, paths, styles, tuple(pieces))

    # -- references ---------------------------------------------------------------------
    def _style(self, name: str | None, loc: Loc) -> Style:
        if name is None:
            return DEFAULT_STYLE
        if name not in self.styles:
            known = ", ".join(sorted(self.styles)) or "none defined"
            raise self.fail(loc, f"style {name!r} does not exist (styles: {known})")
        return self.styles[name]

    def _stroke_styles(self, name: str, dm: DrawingModel, d: Drawing) -> tuple[Style, ...]:
        loc: Loc = ["drawings", name]
        default = self._style(dm.style, [*loc, "style"])
        out = [default] * len(d.strokes)
        for key, style_name in dm.stroke_styles.items():
            here: Loc = [*loc, "stroke_styles", key]
            if not key.isdigit() or int(key) >= len(d.strokes):
                raise self.fail(
                    here,
                    f"stroke {key} does not exist; drawing {name!r} has {len(d.strokes)} strokes",
                )
            out[int(key)] = self._style(style_name, here)
        return tuple(out)

    def _drawing(self, name: str, loc: Loc) -> Drawing:
        if name not in self.drawings:
            known = ", ".join(sorted(self.drawings))
            raise self.fail(loc, f"drawing {name!r} does not exist (drawings: {known})")
        return self.drawings[name]

    def _path(self, ref: str | list[str], transition: int, count: int, loc: Loc) -> MotionPath:
        if isinstance(ref, list):
            if len(ref) != count:
                raise self.fail(loc, f"{len(ref)} paths given for {count} transitions")
            name, loc = ref[transition], [*loc, transition]
        else:
            name = ref
        if name not in self.paths:
            known = ", ".join(sorted(self.paths)) or "none defined"
            raise self.fail(loc, f"path {name!r} does not exist (paths: {known})")
        return self.paths[name]

    def _timing(self, spec: Any, loc: Loc) -> Timing:
        if spec is None or spec == "linear":
            return Linear()
        if spec == "read_points":
            return ReadPoints()
        try:
            if isinstance(spec, dict) and "spacing" in spec and len(spec) == 1:
                return SpacingChart.of(spec["spacing"])
            if isinstance(spec, dict) and "ease" in spec and set(spec) <= {"ease", "family"}:
                return Ease(spec["ease"], spec.get("family", "sine"))
        except (TimingError, TypeError, ValueError) as exc:
            raise self.fail(loc, str(exc)) from None
        raise self.fail(
            loc,
            'expected "linear", "read_points", {"ease": …, "family": …} or {"spacing": [0, …, 1]}',
        )

    def _point(self, value: Any, d: Drawing, dname: str, loc: Loc, *, coords_ok: bool) -> Any:
        if isinstance(value, int) and not isinstance(value, bool):
            if not 0 <= value < len(d):
                raise self.fail(
                    loc, f"point {value} does not exist; drawing {dname!r} has {len(d)} points"
                )
            return value
        if coords_ok:
            return (float(value[0]), float(value[1]))
        raise self.fail(
            loc, "expected a point index (Type I representative points are points of the keys)"
        )

    def _parts(
        self,
        parts: list[PartModel],
        d: Drawing,
        dname: str,
        loc: Loc,
        *,
        transition: int,
        count: int,
        shot_timing: Any,
        coords_ok: bool,
    ) -> list[Part]:
        out = []
        for k, pm in enumerate(parts):
            here: Loc = [*loc, "parts", k]
            first = self._point(pm.first, d, dname, [*here, "first"], coords_ok=False)
            last = self._point(pm.last, d, dname, [*here, "last"], coords_ok=False)
            if last < first:
                raise self.fail([*here, "last"], f"last point {last} comes before first {first}")
            if pm.parent is not None and not 0 <= pm.parent < len(parts):
                raise self.fail(
                    [*here, "parent"],
                    f"part {pm.parent} does not exist; the shot has {len(parts)} parts",
                )
            timing_loc: Loc = [*here, "timing"] if pm.timing is not None else [*loc, "timing"]
            out.append(Part(
                first, last,
                tip=self._point(pm.tip, d, dname, [*here, "tip"], coords_ok=coords_ok),
                base=self._point(pm.base, d, dname, [*here, "base"], coords_ok=coords_ok),
                tip_path=self._path(pm.tip_path, transition, count, [*here, "tip_path"]),
                base_path=self._path(pm.base_path, transition, count, [*here, "base_path"]),
                timing=self._timing(pm.timing if pm.timing is not None else shot_timing,
                                    timing_loc),
                parent=pm.parent,
            ))  # fmt: skip
        return out

    def _styles_of(self, name: str) -> tuple[Style, ...]:
        return self._stroke_styles(name, self.model.drawings[name], self.drawings[name])

    # -- shots --------------------------------------------------------------------------
    def _hold(self, shot: HoldShot, loc: Loc) -> _ShotFrames:
        d = self._drawing(shot.drawing, [*loc, "drawing"])
        z = np.broadcast_to(d.points[:, 0] + 1j * d.points[:, 1], (shot.frames, len(d)))
        return _ShotFrames(Frames(d, z), self._styles_of(shot.drawing), frozenset({0}))

    def _type1(self, shot: Type1Shot, loc: Loc) -> list[_ShotFrames]:
        keys = [self._drawing(n, [*loc, "keys", i]) for i, n in enumerate(shot.keys)]
        count = len(keys) - 1
        frames = shot.frames if isinstance(shot.frames, list) else [shot.frames] * count
        if len(frames) != count:
            raise self.fail(
                [*loc, "frames"], f"{len(frames)} frame counts given for {count} transitions"
            )
        for i, f in enumerate(frames):
            if f < 2:
                raise self.fail(
                    [*loc, "frames"] + ([i] if isinstance(shot.frames, list) else []),
                    f"a transition needs at least 2 frames (both keys), got {f}",
                )
        pieces = []
        for t in range(count):
            a, b = keys[t], keys[t + 1]
            why = first_difference(a, b)
            if why is not None:
                raise self.fail(
                    [*loc, "keys", t + 1],
                    f"key {shot.keys[t + 1]!r} ({len(b)} points) does not correspond "
                    f"to key {shot.keys[t]!r} ({len(a)} points): {why}; "
                    "align them first (inbetweener align)",
                )
            parts = self._parts(
                shot.parts,
                a,
                shot.keys[t],
                loc,
                transition=t,
                count=count,
                shot_timing=shot.timing,
                coords_ok=False,
            )
            try:
                fr = inbetween(a, b, parts=parts, frames=frames[t], method=shot.method)
            except (DrawingError, TimingError) as exc:
                raise self.fail(loc, str(exc)) from None
            if t > 0:  # the shared key is the previous transition's last frame
                fr = Frames(fr.template, fr.complex[1:])
            last = len(fr) - 1
            pieces.append(_ShotFrames(
                fr, self._styles_of(shot.keys[t]),
                frozenset({last} if t > 0 else {0, last}),
                tuple(p.line for part in parts for p in (part.tip_path, part.base_path)
                      if isinstance(p, MotionPath)),
            ))  # fmt: skip
        return pieces

    def _type2(self, shot: Type2Shot, loc: Loc) -> _ShotFrames:
        d = self._drawing(shot.drawing, [*loc, "drawing"])
        parts = self._parts(
            shot.parts,
            d,
            shot.drawing,
            loc,
            transition=0,
            count=1,
            shot_timing=shot.timing,
            coords_ok=True,
        )
        try:
            fr = inbetween(d, None, parts=parts, frames=shot.frames)
        except (DrawingError, TimingError) as exc:
            raise self.fail(loc, str(exc)) from None
        lines = tuple(
            p.line
            for part in parts
            for p in (part.tip_path, part.base_path)
            if isinstance(p, MotionPath)
        )
        return _ShotFrames(fr, self._styles_of(shot.drawing), frozenset({0}), lines)

    def _analog(self, shot: AnalogShot, loc: Loc) -> _ShotFrames:
        from dataclasses import replace

        from ..analog import Track, builtin, figure_from_json
        from ..analog.figure import FigureError

        try:
            if isinstance(shot.figure, str):
                figure = builtin(shot.figure)
            else:
                figure = figure_from_json(shot.figure, where="figure")
        except (FigureError, TimingError) as exc:
            raise self.fail([*loc, "figure"], str(exc)) from None
        if shot.place is not None:
            figure = replace(figure, origin=(shot.place.x, shot.place.y), scale=shot.place.scale)
        if shot.out_of_range is not None:
            figure = replace(figure, clamp=shot.out_of_range == "clamp")
        values = {}
        for pot, tm in shot.tracks.items():
            here: Loc = [*loc, "tracks", pot]
            if pot not in figure.pot_names:
                raise self.fail(
                    here,
                    f"figure {figure.name!r} has no pot {pot!r} (pots: "
                    f"{', '.join(figure.pot_names)})",
                )
            timing = self._timing(tm.timing, [*here, "timing"])
            try:
                values[pot] = Track(pot, tuple(tm.keys), timing).values(shot.frames)
            except TimingError as exc:
                raise self.fail(here, str(exc)) from None
        try:
            curves = figure.evaluate(values, frames=shot.frames, fps=self.model.canvas.fps)
            first = figure.draw({k: float(v[0]) for k, v in values.items()})
        except (FigureError, TimingError) as exc:
            raise self.fail(loc, str(exc)) from None
        z = np.concatenate(curves, axis=1)
        return _ShotFrames(Frames(first.drawing, z), first.styles, frozenset({0}))

    def _surface(self, spec: Any, loc: Loc) -> Any:
        from ..surface import Surface, SurfaceError

        try:
            if spec == "head":
                return Surface.head()
            if spec == "sphere":
                return Surface.ellipsoid(1.0, 1.0, 1.0)
            if isinstance(spec, dict) and set(spec) == {"ellipsoid"}:
                a, b, c = (float(v) for v in spec["ellipsoid"])
                return Surface.ellipsoid(a, b, c)
            if (
                isinstance(spec, dict)
                and "expression" in spec
                and set(spec) <= {"expression", "extent"}
            ):
                w, h = (float(v) for v in spec.get("extent", (1.0, 1.0)))
                return Surface.expression(
                    spec["expression"], extent=(w, h), where=f"{where(loc)}.expression"
                )
            if isinstance(spec, dict) and set(spec) == {"samples"}:
                return Surface.fit(spec["samples"])
        except (SurfaceError, TypeError, ValueError) as exc:
            raise self.fail(loc, str(exc)) from None
        raise self.fail(
            loc,
            'expected "head", "sphere", {"ellipsoid": [a, b, c]}, '
            '{"expression": …} or {"samples": [[x, y, z], …]}',
        )

    def _turn(self, shot: TurnShot, loc: Loc) -> _ShotFrames:
        from ..analog import Track
        from ..surface import SurfaceError, View, as_drawing, project_features

        surface = self._surface(shot.surface, [*loc, "surface"])
        features = self._drawing(shot.features, [*loc, "features"])
        feature_styles = self._styles_of(shot.features)
        outline_style = (
            self._style(shot.outline_style, [*loc, "outline_style"])
            if shot.outline_style
            else feature_styles[0]
        )
        grid_style = (
            self._style(shot.grid_style, [*loc, "grid_style"])
            if shot.grid_style
            else Style(width=1.0, color=(0.45, 0.5, 0.6, 1.0))
        )
        angles: dict[str, NDArray[np.float64]] = {}
        for name, tm in shot.tracks.items():
            here: Loc = [*loc, "tracks", name]
            if name not in ("yaw", "pitch", "roll"):
                raise self.fail(here, "a turn has tracks yaw, pitch and roll (degrees)")
            timing = self._timing(tm.timing, [*here, "timing"])
            try:
                angles[name] = Track(name, tuple(tm.keys), timing).values(shot.frames)
            except TimingError as exc:
                raise self.fail(here, str(exc)) from None
        v = shot.view
        frontal = View((v.x, v.y), v.scale)
        layers = []
        for j in range(shot.frames):
            yaw, pitch, roll = (
                float(angles[a][j]) if a in angles else 0.0 for a in ("yaw", "pitch", "roll")
            )
            view = View(
                (v.x, v.y),
                v.scale,
                yaw=yaw,
                pitch=pitch,
                roll=roll,
                projection=v.projection,
                distance=v.distance,
            )
            try:
                proj = project_features(
                    features,
                    surface,
                    view,
                    frontal=frontal,
                    outline=shot.outline,
                    wireframe=shot.wireframe,
                )
            except (SurfaceError, DrawingError) as exc:
                raise self.fail([*loc, "features"], str(exc)) from None
            # The outline first (its fill is the head), then the grid, then the features.
            # Everything here is dense samples already: drawn as polylines, not re-smoothed.
            flat = dataclasses.replace
            has_outline = proj.outline is not None
            parts = ([proj.outline] if proj.outline is not None else []) + list(proj.grid)
            styles = ([flat(outline_style, curve="polyline")] if has_outline else []) + [
                flat(grid_style, curve="polyline")
            ] * len(proj.grid)
            parts += proj.runs
            # A run without ink is the fill of a closed feature's visible part.
            styles += [
                flat(feature_styles[s], curve="polyline", width=feature_styles[s].width * ink)
                for s, ink in zip(proj.run_feature, proj.run_ink, strict=True)
            ]
            if not parts:
                raise self.fail(loc, f"frame {j}: nothing of the head is in view")
            closed = [0] if has_outline else []
            first_run = len(parts) - len(proj.runs)
            closed += [first_run + k for k, c in enumerate(proj.run_closed) if c]
            layers.append(Layer(as_drawing(parts, closed=closed), tuple(styles)))
        return _ShotFrames(None, (), frozenset({0}), layers=tuple(layers))
