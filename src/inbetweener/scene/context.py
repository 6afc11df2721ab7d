"""What every shot compiler needs: the scene's named things, and located errors.

References (a style, a drawing, a path by name; a point by index) are resolved here, so
every message has the same form: ``scene.json: layers[1].shots[0].keys[1]: drawing 'b'
does not exist (drawings: a, c)``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ..core.drawing import Drawing
from ..core.paths import MotionPath, motion_paths
from ..core.smooth import Method
from ..core.timing import Ease, Linear, ReadPoints, SpacingChart, Timing
from ..formats.drawing_json import parse_point_rows
from ..formats.jsonio import FormatError, where
from ..style import Style, parse_colour

if TYPE_CHECKING:
    from .model import SceneModel, StyleModel

__all__ = ["Context", "Loc", "Parsed"]

Loc = list[str | int]
PATH_TOLERANCE = 0.05  # pixels: motion paths are smoothed this finely


def style_from_model(model: StyleModel, *, curve: str) -> Style:
    return Style(
        width=model.width,
        color=parse_colour(model.color),
        fill=parse_colour(model.fill) if model.fill else None,
        curve=model.curve or curve,  # type: ignore[arg-type]
        marks=model.marks,
        fill_rule=model.fill_rule,
        dash=tuple(model.dash),
        dash_offset=model.dash_offset,
        cap=model.cap,
        join=model.join,
        taper_start=model.taper_start,
        taper_end=model.taper_end,
    )


@dataclass
class Parsed:
    """Drawings and motion paths parsed by earlier compiles, by name, each with the rows it
    was parsed from. Given to :func:`~.compile.compile_scene` again, a document in which one
    drawing changed parses only that drawing (the studio's preview after an edit); the
    result is the same as a compile from nothing."""

    drawings: dict[str, tuple[Any, Drawing]] = field(default_factory=dict)
    paths: dict[str, tuple[Any, MotionPath]] = field(default_factory=dict)

    def forget_all_but(self, drawings: Any, paths: Any) -> None:
        for name in [n for n in self.drawings if n not in drawings]:
            self.drawings.pop(name, None)
        for name in [n for n in self.paths if n not in paths]:
            self.paths.pop(name, None)


@dataclass
class Context:
    """The scene being compiled, its named styles, drawings and paths."""

    model: SceneModel
    source: str
    locate: Any = None  # turns a version 2 JSON path into the file's own (version 1 files)
    styles: dict[str, Style] = field(default_factory=dict)
    drawings: dict[str, Drawing] = field(default_factory=dict)
    drawing_styles: dict[str, tuple[Style, ...]] = field(default_factory=dict)
    # Per drawing with compound fills, frame.Layer.compound (the first stroke of each one's fill).
    drawing_compound: dict[str, tuple[int, ...]] = field(default_factory=dict)
    paths: dict[str, MotionPath] = field(default_factory=dict)
    uses: dict[str, set[str]] = field(default_factory=dict)
    parsed: Parsed | None = None  # what earlier compiles parsed, reused where unchanged

    @property
    def fps(self) -> float:
        return self.model.canvas.fps

    @property
    def default_style(self) -> Style:
        return Style(curve=self.model.curve)

    def where(self, loc: Loc) -> str:
        return where(self.locate(loc) if self.locate is not None else loc)

    def fail(self, loc: Loc, message: str) -> FormatError:
        return FormatError(f"{self.source}: {self.where(loc)}: {message}")

    def use(self, what: str, name: str) -> None:
        self.uses.setdefault(what, set()).add(name)

    # -- the named things, built once ---------------------------------------------------
    def build(self) -> None:
        m = self.model
        self.styles = {n: style_from_model(s, curve=m.curve) for n, s in m.styles.items()}
        parsed = self.parsed
        for name, dm in m.drawings.items():
            rows = (dm.points, dm.closed)
            hit = parsed.drawings.get(name) if parsed is not None else None
            if hit is not None and hit[0] == rows:
                d = hit[1]
            else:
                d = parse_point_rows(
                    dm.points,
                    list(dm.closed),
                    source=self.source,
                    path=["drawings", name, "points"],
                    locate=self.where,
                )
                if parsed is not None:
                    parsed.drawings[name] = (rows, d)
            self.drawings[name] = d
            self.drawing_styles[name] = self._stroke_styles(name, d)
            if dm.compound:
                self.drawing_compound[name] = self._compound(name, d)
        fresh: dict[str, tuple[Drawing, Method, tuple[Any, Method]]] = {}
        for name, pm in m.paths.items():
            curve = pm.curve or m.curve
            if curve == "polyline":
                curve = "analog"
            path_rows = (pm.points, curve)
            hit_path = parsed.paths.get(name) if parsed is not None else None
            if hit_path is not None and hit_path[0] == path_rows:
                self.paths[name] = hit_path[1]
                continue
            loc: Loc = ["paths", name, "points"]
            d = parse_point_rows(pm.points, [], source=self.source, path=loc, locate=self.where)
            if len(d.strokes) != 1:
                raise self.fail(loc, f"a motion path is one stroke; this one has {len(d.strokes)}")
            fresh[name] = (d, curve, path_rows)
        # The new paths smoothed together (a scene's paths are a few points each).
        made = motion_paths(
            [d for d, _, _ in fresh.values()],
            methods=[curve for _, curve, _ in fresh.values()],
            tolerance=PATH_TOLERANCE,
        )
        for (name, (_, _, path_rows)), path in zip(fresh.items(), made, strict=True):
            self.paths[name] = path
            if parsed is not None:
                parsed.paths[name] = (path_rows, path)
        self.paths = {name: self.paths[name] for name in m.paths}  # the scene's order
        if parsed is not None:
            parsed.forget_all_but(m.drawings, m.paths)

    def _stroke_styles(self, name: str, d: Drawing) -> tuple[Style, ...]:
        dm = self.model.drawings[name]
        loc: Loc = ["drawings", name]
        default = self.style(dm.style, [*loc, "style"])
        out = [default] * len(d.strokes)
        for key, style_name in dm.stroke_styles.items():
            here: Loc = [*loc, "stroke_styles", key]
            if int(key) >= len(d.strokes):
                raise self.fail(
                    here,
                    f"stroke {key} does not exist; drawing {name!r} has {len(d.strokes)} strokes",
                )
            out[int(key)] = self.style(style_name, here)
        return tuple(out)

    def _compound(self, name: str, d: Drawing) -> tuple[int, ...]:
        """:attr:`~inbetweener.frame.Layer.compound` of a drawing's ``compound`` runs, each
        checked: consecutive closed strokes that exist, no stroke in two."""
        out = list(range(len(d.strokes)))
        for k, run in enumerate(self.model.drawings[name].compound):
            here: Loc = ["drawings", name, "compound", k]
            if len(run) < 2 or run != list(range(run[0], run[0] + len(run))):
                raise self.fail(
                    here, f"expected two or more consecutive stroke indices, got {run[:8]}"
                )
            if run[-1] >= len(d.strokes):
                raise self.fail(
                    here,
                    f"stroke {run[-1]} does not exist; drawing {name!r} has "
                    f"{len(d.strokes)} strokes",
                )
            for i in run:
                if not d.closed[i]:
                    raise self.fail(here, f"stroke {i} is open; a compound fill is closed strokes")
                if out[i] != i:
                    raise self.fail(here, f"stroke {i} is in two compound fills")
            for i in run[1:]:
                out[i] = run[0]
        return tuple(out)

    # -- references ---------------------------------------------------------------------
    def style(self, name: str | None, loc: Loc) -> Style:
        if name is None:
            return self.default_style
        if name not in self.styles:
            known = ", ".join(sorted(self.styles)) or "none defined"
            raise self.fail(loc, f"style {name!r} does not exist (styles: {known})")
        return self.styles[name]

    def drawing(self, name: str, loc: Loc) -> Drawing:
        if name not in self.drawings:
            known = ", ".join(sorted(self.drawings)) or "none defined"
            raise self.fail(loc, f"drawing {name!r} does not exist (drawings: {known})")
        return self.drawings[name]

    def path(self, name: str, loc: Loc) -> MotionPath:
        if name not in self.paths:
            known = ", ".join(sorted(self.paths)) or "none defined"
            raise self.fail(loc, f"path {name!r} does not exist (paths: {known})")
        return self.paths[name]

    def timing(self, spec: Any, loc: Loc) -> Timing:
        if spec is None or spec == "linear":
            return Linear()
        if spec == "read_points":
            return ReadPoints()
        # EaseModel or SpacingModel, or the quick check's records of them: told apart by the
        # field each has alone, as the schema's union tells them apart.
        if hasattr(spec, "ease"):
            return Ease(spec.ease, spec.family)
        if hasattr(spec, "spacing"):
            values = spec.spacing
            if values[0] != 0.0 or values[-1] != 1.0:
                raise self.fail(
                    [*loc, "spacing"],
                    f"a spacing chart starts at 0 and ends at 1; this one runs "
                    f"{values[0]:g} … {values[-1]:g}",
                )
            return SpacingChart.of(values)
        raise self.fail(loc, f"unknown timing {spec!r}")  # pragma: no cover - the model refuses

    def point(self, value: Any, d: Drawing, dname: str, loc: Loc, *, coords_ok: bool) -> Any:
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


def names(items: Mapping[str, Any]) -> str:
    return ", ".join(sorted(items)) or "none defined"
