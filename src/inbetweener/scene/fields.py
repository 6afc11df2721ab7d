"""Field types shared by the scene models: numbers with sane ranges, colours, names, timings.

Every number that enters from a file is range-checked here, where it enters (SPEC: bad input
gets a clear error naming the field): coordinates within 1e6 of the origin, finite, never a
boolean or a string. Timings are a tagged union, so the JSON Schema describes each form.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    Discriminator,
    Field,
    GetCoreSchemaHandler,
    GetJsonSchemaHandler,
    Strict,
    Tag,
)
from pydantic.json_schema import JsonSchemaValue
from pydantic_core import CoreSchema, core_schema

from ..core.smooth import METHODS
from ..core.timing import EASE_FAMILIES
from ..formats.fields import Colour, Coord, Name, PlaceModel, Positive, Strict_
from ..formats.jsonio import COORD_LIMIT

__all__ = [
    "COORD_LIMIT",
    "MAX_FRAMES",
    "Colour",
    "Coord",
    "Count",
    "CurveName",
    "LazyModel",
    "Name",
    "PathRow",
    "PlaceModel",
    "Positive",
    "Row",
    "Strict_",
    "TimingSpec",
    "TrackModel",
    "WidthFactor",
]

MAX_FRAMES = 100_000  # per shot: over two hours at 12 frames per second


Finite = Annotated[float, Strict(), Field(allow_inf_nan=False, ge=-1e9, le=1e9)]
Count = Annotated[int, Strict(), Field(ge=1, le=MAX_FRAMES)]
CurveName = Literal[(*METHODS, "polyline")]  # type: ignore[valid-type]
Kind = Literal["start", "smooth", "corner", "end"]
# The line weight at a point, as a multiple of its stroke's style width (core.drawing).
WidthFactor = Annotated[float, Strict(), Field(ge=0, le=100, allow_inf_nan=False)]
# [x, y, kind], or [x, y, kind, width factor] for a stroke of varying line weight.
# (left to right: most rows have three elements, and are taken by the first try)
Row = Annotated[
    tuple[Coord, Coord, Kind] | tuple[Coord, Coord, Kind, WidthFactor],
    Field(union_mode="left_to_right"),
]
PathRow = tuple[Coord, Coord, Kind]


class EaseModel(Strict_):
    """Slow in, slow out, or both."""

    ease: Literal["in", "out", "in_out"]
    family: Literal[tuple(EASE_FAMILIES)] = "sine"  # type: ignore[valid-type]


class SpacingModel(Strict_):
    """An animator's spacing chart: the fraction of the move reached at each frame."""

    spacing: list[Annotated[float, Strict(), Field(ge=-10, le=10, allow_inf_nan=False)]] = Field(
        min_length=2, max_length=MAX_FRAMES + 1
    )


def _timing_tag(value: Any) -> str | None:
    if isinstance(value, str):
        return value if value in ("linear", "read_points") else None
    if isinstance(value, dict):
        if "ease" in value:
            return "ease"
        if "spacing" in value:
            return "spacing"
        return None
    if isinstance(value, (EaseModel, SpacingModel)):
        return "ease" if isinstance(value, EaseModel) else "spacing"
    return None


TimingSpec = Annotated[
    Annotated[Literal["linear"], Tag("linear")]
    | Annotated[Literal["read_points"], Tag("read_points")]
    | Annotated[EaseModel, Tag("ease")]
    | Annotated[SpacingModel, Tag("spacing")],
    Discriminator(
        _timing_tag,
        custom_error_type="timing",
        custom_error_message='expected "linear", "read_points", {"ease": "in"|"out"|"in_out", '
        '"family": …} or {"spacing": [0, …, 1]}',
    ),
]

TrackKey = tuple[Annotated[int, Strict(), Field(ge=0, le=MAX_FRAMES)], Finite]


class TrackModel(Strict_):
    """Keyframed values: [frame, value] keys (frames count from 0 within the shot)."""

    keys: list[TrackKey] = Field(min_length=1, max_length=10_000)
    timing: TimingSpec | None = None


@dataclass(frozen=True)
class LazyModel:
    """A nested model whose module is imported only when a file has a value for it.

    Used as ``Annotated[Any, LazyModel(module, name)]``: building a model's classes is
    pydantic's largest start-up cost, and most scenes have no figures. The value is validated
    by the model itself, so its errors keep their JSON paths below the field's; the JSON
    Schema is the model's own.
    """

    module: str
    name: str

    def model(self) -> type[BaseModel]:
        model: type[BaseModel] = getattr(importlib.import_module(self.module), self.name)
        return model

    def __get_pydantic_core_schema__(
        self, source: Any, handler: GetCoreSchemaHandler
    ) -> CoreSchema:
        def validate(value: Any) -> BaseModel:
            model = self.model()
            return value if isinstance(value, model) else model.model_validate(value)

        return core_schema.no_info_plain_validator_function(
            validate,
            serialization=core_schema.plain_serializer_function_ser_schema(_dump, info_arg=True),
        )

    def __get_pydantic_json_schema__(
        self, schema: CoreSchema, handler: GetJsonSchemaHandler
    ) -> JsonSchemaValue:
        return handler(self.model().__pydantic_core_schema__)


def _dump(value: BaseModel, info: core_schema.SerializationInfo) -> Any:
    return value.model_dump(
        mode=info.mode,
        exclude_none=info.exclude_none,
        exclude_defaults=info.exclude_defaults,
        by_alias=bool(info.by_alias),
    )
