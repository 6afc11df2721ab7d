"""Field types shared by every file model (scenes, figures): strict models, coordinates,
colours, names, and where a figure stands on the canvas.

Every number that enters from a file is range-checked where it enters: coordinates within
1e6 of the origin, finite, never a boolean or a string.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, Strict

from .jsonio import COORD_LIMIT

__all__ = ["Colour", "Coord", "Name", "PlaceModel", "Positive", "Strict_"]


class Strict_(BaseModel):
    """Unknown fields are errors, and models are immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True)


Coord = Annotated[
    float,
    Strict(),
    Field(ge=-COORD_LIMIT, le=COORD_LIMIT, allow_inf_nan=False),
]
Positive = Annotated[float, Strict(), Field(gt=0, le=COORD_LIMIT, allow_inf_nan=False)]
Colour = Annotated[
    str,
    Field(
        pattern=r"^#([0-9a-fA-F]{3}|[0-9a-fA-F]{6}|[0-9a-fA-F]{8})$",
        description="#rgb, #rrggbb or #rrggbbaa",
    ),
]
Name = Annotated[str, Field(min_length=1, max_length=100)]


class PlaceModel(Strict_):
    """Where a figure stands on the canvas: its origin in pixels and pixels per unit."""

    x: Coord
    y: Coord
    scale: Positive
