"""The scene file's structure as pydantic models; its JSON Schema is generated from them.

This module only describes shapes and simple ranges. What refers to what (drawing names,
point indices, matching keys) is checked in :mod:`inbetweener.formats.scene`.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

__all__ = [
    "SCENE_FORMAT",
    "SCENE_VERSION",
    "AnalogShot",
    "CanvasModel",
    "DrawingModel",
    "HoldShot",
    "PartModel",
    "PathModel",
    "SceneModel",
    "StyleModel",
    "TurnShot",
    "Type1Shot",
    "Type2Shot",
]

SCENE_FORMAT = "inbetweener/scene"
SCENE_VERSION = 1

Colour = Annotated[
    str,
    Field(
        pattern=r"^#([0-9a-fA-F]{3}|[0-9a-fA-F]{6}|[0-9a-fA-F]{8})$",
        description="#rgb, #rrggbb or #rrggbbaa",
    ),
]
Row = tuple[float, float, str]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class CanvasModel(_Strict):
    """The picture: size in pixels, frames per second, background colour."""

    width: int = Field(640, ge=1, le=16384)
    height: int = Field(480, ge=1, le=16384)
    fps: float = Field(12.0, gt=0, le=240)
    background: Colour = "#ffffff"


class StyleModel(_Strict):
    """How a stroke is inked: line width (pixels), colour, a fill for closed strokes, the
    curve generator, and whether to mark the read points (as in the paper's Figure 10)."""

    width: float = Field(2.0, ge=0, le=1000)
    color: Colour = "#1a1a1a"
    fill: Colour | None = None
    curve: Literal["analog", "quadratic", "cubic", "catmull_rom", "polyline"] = "analog"
    marks: bool = False


class DrawingModel(_Strict):
    """A key drawing: (x, y, kind) rows, closed strokes by index, styles by stroke."""

    points: list[Row] = Field(description="[x, y, kind] rows; kind is start/smooth/corner/end")
    closed: list[int] = Field(default_factory=list, description="indices of closed strokes")
    style: str | None = Field(None, description="name of the style for every stroke")
    stroke_styles: dict[str, str] = Field(
        default_factory=dict, description="stroke index (as a string) -> style name"
    )


class PathModel(_Strict):
    """A motion path: a one-stroke drawing of typed points."""

    points: list[Row]


TimingSpec = (
    Literal["linear", "read_points"]
    | Annotated[
        dict[str, Any],
        Field(
            description='{"ease": "in"|"out"|"in_out", "family": "sine"|"cubic"|"back"|…} '
            'or {"spacing": [0, …, 1]}'
        ),
    ]
)
PathRef = str | list[str]
PointRef = int | tuple[float, float]


class PartModel(_Strict):
    """A moving part: a range of points with its representative points and their paths."""

    first: int
    last: int
    tip: PointRef
    base: PointRef
    tip_path: PathRef = Field(description="path name, or one per transition of chained keys")
    base_path: PathRef
    timing: TimingSpec | None = None
    parent: int | None = Field(None, description="index of an enclosing part (nested motion)")


class HoldShot(_Strict):
    """A drawing held still for some frames."""

    kind: Literal["hold"]
    drawing: str
    frames: int = Field(ge=1, le=100000)


class Type1Shot(_Strict):
    """Type I inbetweens between chained keys (a -> b -> c …)."""

    kind: Literal["type1"]
    keys: list[str] = Field(min_length=2)
    frames: int | list[int] = Field(description="frames per transition, both keys included")
    parts: list[PartModel] = Field(default_factory=list)
    method: Literal["similarity", "linear"] = "similarity"
    timing: TimingSpec | None = None


class Type2Shot(_Strict):
    """Type II: one drawing carried along paths."""

    kind: Literal["type2"]
    drawing: str
    frames: int = Field(ge=2, le=100000)
    parts: list[PartModel] = Field(min_length=1)
    timing: TimingSpec | None = None


class TrackModel(_Strict):
    """Keyframed values of one potentiometer: [frame, value] keys (frames count from 0)."""

    keys: list[tuple[int, float]] = Field(min_length=1)
    timing: TimingSpec | None = None


class PlaceModel(_Strict):
    """Where a figure stands on the canvas: its origin in pixels and pixels per unit."""

    x: float
    y: float
    scale: float = Field(gt=0)


class AnalogShot(_Strict):
    """The analog computer method: a figure of equations whose pots follow tracks."""

    kind: Literal["analog"]
    figure: str | dict[str, Any] = Field(description="a bundled figure's name or a figure")
    frames: int = Field(ge=1, le=100000)
    tracks: dict[str, TrackModel] = Field(default_factory=dict)
    place: PlaceModel | None = None
    out_of_range: Literal["clamp", "refuse"] | None = Field(
        None, description="pot values outside their range: clamp them, or refuse the scene"
    )


class ViewModel(_Strict):
    """Where a turning head is seen from: centre (pixels), scale (pixels per model unit),
    the projection, and the camera distance (model units) for perspective."""

    x: float = 320.0
    y: float = 240.0
    scale: float = Field(150.0, gt=0)
    projection: Literal["orthographic", "perspective"] = "orthographic"
    distance: float = Field(6.0, gt=1.0)


class TurnShot(_Strict):
    """3D from a clay model: frontal features lifted onto a surface and turned."""

    kind: Literal["turn"]
    surface: str | dict[str, Any] = Field(
        description='"head", "sphere", {"ellipsoid": [a, b, c]}, {"expression": "z of x, y", '
        '"extent": [w, h]} or {"samples": [[x, y, z], ...]} measured on a clay model'
    )
    features: str = Field(description="the frontal drawing's name (canvas pixels)")
    frames: int = Field(ge=1, le=100000)
    view: ViewModel = Field(default_factory=lambda: ViewModel())
    tracks: dict[str, TrackModel] = Field(
        default_factory=dict, description="yaw, pitch and roll in degrees over the frames"
    )
    outline: bool = True
    wireframe: bool = False
    outline_style: str | None = None
    grid_style: str | None = None


Shot = Annotated[
    HoldShot | Type1Shot | Type2Shot | AnalogShot | TurnShot, Field(discriminator="kind")
]


class SceneModel(_Strict):
    """An inbetweener scene: canvas, styles, drawings, paths and shots in order."""

    model_config = ConfigDict(
        extra="forbid",
        frozen=True,
        json_schema_extra={"$id": "https://inbetweener.example/scene-1.schema.json"},
    )

    format: Literal["inbetweener/scene"] = "inbetweener/scene"
    version: Literal[1] = 1
    canvas: CanvasModel = Field(default_factory=lambda: CanvasModel())
    styles: dict[str, StyleModel] = Field(default_factory=dict)
    drawings: dict[str, DrawingModel]
    paths: dict[str, PathModel] = Field(default_factory=dict)
    shots: list[Shot] = Field(min_length=1)


SHOT_KINDS = ("hold", "type1", "type2", "analog", "turn")


def scene_json_schema() -> dict[str, Any]:
    """The JSON Schema of scene files (shipped as ``data/scene.schema.json``)."""
    schema = SceneModel.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "inbetweener scene, version 1"
    return schema
