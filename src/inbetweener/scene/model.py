"""The scene file's structure as pydantic models; its JSON Schema is generated from them.

A scene (version 2) is a canvas with a frame rate, named styles, drawings and motion paths,
and a timeline of **layers**, bottom to top, each a list of shots in time order. This module
only describes shapes and ranges; what refers to what (drawing names, point indices,
matching keys, carrying layers) is checked by the compiler (:mod:`.compile`). Version 1
files (one list of shots) are read by turning them into version 2 first (:mod:`.upgrade`).
"""

from __future__ import annotations

import functools
import operator
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import ConfigDict, Discriminator, Field, Strict, Tag, model_validator

from ..records import MAX_FPS, MIN_FPS
from ..records import SHOT_KINDS as KINDS
from ..style import (
    DEFAULT_BACKGROUND,
    DEFAULT_COLOUR,
    DEFAULT_CURVE,
    DEFAULT_WIDTH,
    FILL_RULES,
    LINE_CAPS,
    LINE_JOINS,
)
from .fields import (
    MAX_FRAMES,
    Colour,
    Coord,
    Count,
    CurveName,
    LazyModel,
    Name,
    PathRow,
    PlaceModel,
    Row,
    Strict_,
    TimingSpec,
)
from .fields import TrackModel as TrackModel
from .surface_model import SurfaceSpec

if TYPE_CHECKING:
    from ..analog.model import FigureModel
else:  # built only when a scene has a figure of its own (see LazyModel)
    FigureModel = Annotated[Any, LazyModel("inbetweener.analog.model", "FigureModel")]

__all__ = [
    "SCENE_FORMAT",
    "SCENE_VERSION",
    "SHOT_KINDS",
    "AnalogShot",
    "CanvasModel",
    "CarryModel",
    "DrawingModel",
    "HoldShot",
    "LayerModel",
    "PartModel",
    "PathModel",
    "SceneModel",
    "StyleModel",
    "TurnShot",
    "Type1Shot",
    "Type2Shot",
    "scene_json_schema",
]

SCENE_FORMAT = "inbetweener/scene"
SCENE_VERSION = 2

Index = Annotated[int, Strict(), Field(ge=0, le=10_000_000)]
PointRef = Index | tuple[Coord, Coord]
PathRef = Name | list[Name]
Degrees = Annotated[float, Strict(), Field(ge=-36_000, le=36_000, allow_inf_nan=False)]
TurnRef = Degrees | list[Degrees | None]
Seconds = Annotated[str, Field(pattern=r"^[0-9]+(\.[0-9]+)?s$", description='e.g. "1.5s"')]


class CanvasModel(Strict_):
    """The picture: size in pixels, frames per second, background colour."""

    width: Annotated[int, Strict(), Field(ge=1, le=16384)] = 640
    height: Annotated[int, Strict(), Field(ge=1, le=16384)] = 480
    fps: Annotated[float, Strict(), Field(ge=MIN_FPS, le=MAX_FPS, allow_inf_nan=False)] = 12.0
    background: Colour = DEFAULT_BACKGROUND


class StyleModel(Strict_):
    """How a stroke is inked: line width (pixels), colour, a fill for closed strokes, the
    curve generator (default: the scene's ``curve``), and whether to mark the read points
    (as in the paper's Figure 10); the fill rule of a compound fill that this style starts
    (see :attr:`DrawingModel.compound`), and dashes, caps and joins as SVG's; tapered ends
    (line weight along the stroke, with the points' width factors)."""

    width: Annotated[float, Strict(), Field(ge=0, le=1000, allow_inf_nan=False)] = DEFAULT_WIDTH
    color: Colour = DEFAULT_COLOUR
    fill: Colour | None = None
    curve: CurveName | None = None
    marks: bool = False
    fill_rule: Literal[FILL_RULES] = Field(  # type: ignore[valid-type]
        "nonzero",
        description="compound fills: nonzero (a loop drawn the other way cuts a hole) or "
        "evenodd (every inner loop cuts a hole)",
    )
    dash: list[Annotated[float, Strict(), Field(ge=0, le=1e5, allow_inf_nan=False)]] = Field(
        default_factory=list,
        max_length=64,
        description="dash and gap lengths in pixels, repeated along the stroke (SVG's "
        "stroke-dasharray); empty: solid",
    )
    dash_offset: Annotated[float, Strict(), Field(ge=-1e5, le=1e5, allow_inf_nan=False)] = 0.0
    cap: Literal[LINE_CAPS] = "round"  # type: ignore[valid-type]
    join: Literal[LINE_JOINS] = "round"  # type: ignore[valid-type]
    taper_start: Annotated[float, Strict(), Field(ge=0, le=1, allow_inf_nan=False)] = Field(
        0.0,
        description="tapered start: the fraction of the stroke's length over which the line "
        "weight grows from nothing to full (0: no taper)",
    )
    taper_end: Annotated[float, Strict(), Field(ge=0, le=1, allow_inf_nan=False)] = Field(
        0.0,
        description="tapered end: the fraction of the stroke's length over which the line "
        "weight falls to nothing (0: no taper)",
    )


class DrawingModel(Strict_):
    """A key drawing: (x, y, kind) rows, closed strokes by index, styles by stroke."""

    points: list[Row] = Field(
        min_length=1,
        max_length=1_000_000,
        description="[x, y, kind] rows; kind is start/smooth/corner/end; a row may end with "
        "the point's width factor, [x, y, kind, width]: the line weight there as a multiple "
        "of the stroke's style width (rows without one: 1)",
    )
    closed: list[Index] = Field(default_factory=list, description="indices of closed strokes")
    style: Name | None = Field(None, description="name of the style for every stroke")
    stroke_styles: dict[Annotated[str, Field(pattern=r"^[0-9]{1,7}$")], Name] = Field(
        default_factory=dict, description="stroke index (as a string) -> style name"
    )
    compound: list[list[Index]] = Field(
        default_factory=list,
        max_length=1_000_000,
        description="compound fills (holes): each a run of consecutive closed strokes filled "
        "as one path by the first one's fill and fill rule, e.g. [[0, 1]] for a ring",
    )


class PathModel(Strict_):
    """A motion path: a one-stroke drawing of typed points, and how it is smoothed."""

    points: list[PathRow] = Field(min_length=2, max_length=1_000_000)
    curve: CurveName | None = None


class PartModel(Strict_):
    """A moving part: a range of points with its representative points and their paths.

    Without ``tip`` and ``base`` the range's first and last points are the representative
    points, as in the paper. A nested part (``parent``) may leave out the path of a point
    that belongs to its parent: that point then follows the parent exactly (in Type I the
    base, and a tip that is the parent's tip or base). In Type I any other path may be left
    out: it is made from the keys, the part turning and scaling evenly from one key to the
    next (beyond the paper, SPEC section 4), the shorter way or by ``turn``."""

    name: Name | None = None
    first: Index
    last: Index
    tip: PointRef | None = None
    base: PointRef | None = None
    tip_path: PathRef | None = Field(
        None, description="path name, or one per transition of chained keys"
    )
    base_path: PathRef | None = None
    timing: TimingSpec | None = None
    parent: Index | Name | None = Field(
        None, description="index or name of an enclosing part (nested motion)"
    )
    turn: TurnRef | None = Field(
        None,
        description="Type I, paths made from the keys: the degrees by which the part turns "
        "from one key to the next (the keys fix it up to whole turns; e.g. 270 for the long "
        "way round); one per transition of chained keys; default the shorter way",
    )


class AlignModel(Strict_):
    """Make keys that were drawn separately correspond before inbetweening them."""

    pairs: list[tuple[Index, Index]] = Field(
        default_factory=list,
        description="[point of the earlier key, point of the later key]: named correspondences",
    )


class HoldShot(Strict_):
    """A drawing held still for some frames."""

    kind: Literal["hold"]
    drawing: Name
    frames: Count


class Type1Shot(Strict_):
    """Type I inbetweens between chained keys (a -> b -> c …)."""

    kind: Literal["type1"]
    keys: list[Name] = Field(min_length=2, max_length=1000)
    frames: (
        Annotated[int, Strict(), Field(ge=2, le=MAX_FRAMES)]
        | list[Annotated[int, Strict(), Field(ge=2, le=MAX_FRAMES)]]
    ) = Field(description="frames per transition, both keys included")
    parts: list[PartModel] = Field(default_factory=list, max_length=1000)
    method: Literal["similarity", "linear"] = "similarity"
    timing: TimingSpec | None = None
    align: AlignModel | None = None
    turn: TurnRef | None = Field(
        None,
        description="the turn (degrees) of the parts without a parent and a turn of their "
        "own, where their paths are made from the keys; one per transition of chained keys",
    )
    paths_about: Literal["centre", "fixed_point"] = Field(
        "centre",
        description="where a part without a parent and without paths goes while it turns: "
        "'centre', its reference vector's centre on a straight line; 'fixed_point', every "
        "point as the keys' similarity carried evenly about its fixed point (the arcs the "
        "keys imply; what `import --scene` writes)",
    )
    keep_size: bool = Field(
        False,
        description="drawn paths whose timings disagree make the figure's size pulse: keep "
        "the paths' directions and bases but make the size go evenly from key to key",
    )


class Type2Shot(Strict_):
    """Type II: one drawing carried along paths."""

    kind: Literal["type2"]
    drawing: Name
    frames: Annotated[int, Strict(), Field(ge=2, le=MAX_FRAMES)]
    parts: list[PartModel] = Field(min_length=1, max_length=1000)
    timing: TimingSpec | None = None


class AnalogShot(Strict_):
    """The analog computer method: a figure of equations whose pots follow tracks."""

    kind: Literal["analog"]
    figure: Annotated[
        Annotated[Name, Tag("name")] | Annotated[FigureModel, Tag("figure")],
        Discriminator(
            lambda v: "name" if isinstance(v, str) else "figure",
            custom_error_type="figure",
            custom_error_message="expected a figure's name or a figure",
        ),
    ] = Field(description="a bundled figure's name, a figure of the scene's figures, or a figure")
    frames: Count
    tracks: dict[Name, TrackModel] = Field(default_factory=dict)
    place: PlaceModel | None = None
    out_of_range: Literal["clamp", "refuse"] | None = Field(
        None, description="pot values outside their range: clamp them, or refuse the scene"
    )


class ViewModel(Strict_):
    """Where a turning head is seen from: centre (pixels), scale (pixels per model unit),
    the projection, and the camera distance (model units) for perspective."""

    x: Coord = 320.0
    y: Coord = 240.0
    scale: Annotated[float, Strict(), Field(gt=1e-3, le=1e5, allow_inf_nan=False)] = 150.0
    projection: Literal["orthographic", "perspective"] = "orthographic"
    distance: Annotated[float, Strict(), Field(gt=1.0, le=1e4, allow_inf_nan=False)] = 6.0


TURN_TRACKS = ("yaw", "pitch", "roll", "x", "y", "scale", "distance")


class TurnShot(Strict_):
    """3D from a clay model: frontal features lifted onto a surface and turned."""

    kind: Literal["turn"]
    surface: SurfaceSpec
    features: Name = Field(description="the frontal drawing's name (canvas pixels)")
    frames: Count
    view: ViewModel = Field(default_factory=lambda: ViewModel())
    tracks: dict[Literal[TURN_TRACKS], TrackModel] = Field(  # type: ignore[valid-type]
        default_factory=dict,
        description="yaw, pitch and roll in degrees, and the view's x, y, scale and "
        "distance, over the frames",
    )
    outline: bool = True
    wireframe: bool = False
    outline_style: Name | None = None
    grid_style: Name | None = None


# The union of the shot kinds' models, in the order of their records (records.SHOT_KINDS,
# the one list of kinds). mypy reads the same union written out; a test ties the two.
if TYPE_CHECKING:
    AnyShot = HoldShot | Type1Shot | Type2Shot | AnalogShot | TurnShot
else:
    AnyShot = functools.reduce(
        operator.or_, (globals()[k.model.split(":")[1]] for k in KINDS.values())
    )
Shot = Annotated[AnyShot, Field(discriminator="kind")]
SHOT_KINDS = tuple(KINDS)


class CarryModel(Strict_):
    """Pin a layer on a part of another layer, as an animator pins a drawing on a peg: every
    frame it moves by the similarity that carries the part's base -> tip from the other
    layer's first frame to that layer's current frame. Give a ``part`` (its name or index in
    the other layer's first shot that has parts) or the two points ``tip`` and ``base``."""

    layer: Name
    part: Name | Index | None = None
    tip: Index | None = None
    base: Index | None = None

    @model_validator(mode="after")
    def _one_way(self) -> CarryModel:
        if (self.part is None) == (self.tip is None or self.base is None):
            raise ValueError("give either a part, or both tip and base point indices")
        return self


class LayerModel(Strict_):
    """One layer of the timeline: its shots in time order, when it starts, what it shows
    after its last shot, its opacity, and what carries it."""

    name: Name
    shots: list[Shot] = Field(min_length=1, max_length=10_000)
    start: Annotated[int, Strict(), Field(ge=0, le=MAX_FRAMES)] | Seconds = Field(
        0, description='frame (an integer) or time ("1.5s") at which the layer begins'
    )
    after: Literal["hold", "hide"] = Field(
        "hold", description="after its last shot: hold its last frame, or hide"
    )
    opacity: Annotated[float, Strict(), Field(ge=0, le=1, allow_inf_nan=False)] = 1.0
    visible: bool = True
    carried_by: CarryModel | None = None


class SceneModel(Strict_):
    """An inbetweener scene: canvas, styles, drawings, paths and a timeline of layers."""

    model_config = ConfigDict(
        extra="forbid",
        frozen=True,
        json_schema_extra={"$id": "https://inbetweener.example/scene-2.schema.json"},
    )

    format: Literal["inbetweener/scene"] = "inbetweener/scene"
    version: Literal[2] = 2
    canvas: CanvasModel = Field(default_factory=lambda: CanvasModel())
    curve: CurveName = Field(
        DEFAULT_CURVE, description="curve generator of the styles and paths that name none"
    )
    styles: dict[Name, StyleModel] = Field(default_factory=dict)
    drawings: dict[Name, DrawingModel] = Field(default_factory=dict)
    paths: dict[Name, PathModel] = Field(default_factory=dict)
    figures: dict[Name, FigureModel] = Field(default_factory=dict)
    layers: list[LayerModel] = Field(min_length=1, max_length=1000)

    @model_validator(mode="after")
    def _unique_layers(self) -> SceneModel:
        seen: set[str] = set()
        for layer in self.layers:
            if layer.name in seen:
                raise ValueError(f"two layers are named {layer.name!r}; layer names are unique")
            seen.add(layer.name)
        return self


def scene_json_schema() -> dict[str, Any]:
    """The JSON Schema of scene files (shipped as ``data/scene.schema.json``)."""
    schema = _figure_model_as_def(SceneModel.model_json_schema())
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "inbetweener scene, version 2"
    return schema


def _figure_model_as_def(schema: dict[str, Any]) -> dict[str, Any]:
    """The figures' model is lazy (see :class:`.fields.LazyModel`), so its schema comes
    inline wherever it is used: it is put back among the ``$defs`` once, and referred to,
    as pydantic does for the other models."""
    from ..analog.model import FigureModel as Figure

    own = Figure.model_json_schema()
    own.pop("$defs", None)
    own.pop("title", None)
    name = Figure.__name__

    def walk(node: Any) -> Any:
        if isinstance(node, dict):
            if {k: v for k, v in node.items() if k != "title"} == own:
                return {"$ref": f"#/$defs/{name}"}
            return {k: walk(v) for k, v in node.items()}
        if isinstance(node, list):
            return [walk(v) for v in node]
        return node

    out: dict[str, Any] = walk(schema)
    out["$defs"] = dict(sorted({**out.get("$defs", {}), name: {**own, "title": name}}.items()))
    return out


if __name__ == "__main__":  # python -m inbetweener.scene.model: rewrite the shipped schema
    import json
    from pathlib import Path

    target = Path(__file__).parent.parent / "data" / "scene.schema.json"
    target.write_text(json.dumps(scene_json_schema(), indent=1) + "\n", encoding="utf-8")
    print(f"wrote {target}")
