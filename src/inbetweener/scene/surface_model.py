"""Clay-model surfaces in scene files, as typed models (SPEC section 6)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Discriminator, Field, Strict, Tag

from .fields import COORD_LIMIT, Coord, Strict_

__all__ = ["EllipsoidModel", "ExpressionSurfaceModel", "SamplesModel", "SurfaceSpec"]

ExprText = Annotated[str, Field(min_length=1, max_length=400)]
Extent = Annotated[float, Strict(), Field(gt=1e-6, le=COORD_LIMIT, allow_inf_nan=False)]


class EllipsoidModel(Strict_):
    """The front half of an ellipsoid with semi-axes a (x), b (y), c (z)."""

    ellipsoid: tuple[Extent, Extent, Extent]


class ExpressionSurfaceModel(Strict_):
    """z = f(x, y) as a safe expression of x and y, over [-w, w] × [-h, h]."""

    expression: ExprText
    extent: tuple[Extent, Extent] = (1.0, 1.0)


class SamplesModel(Strict_):
    """Heights measured on a clay model, [x, y, z] rows, fitted by a thin-plate spline."""

    samples: list[tuple[Coord, Coord, Coord]] = Field(min_length=6, max_length=5000)


def _surface_tag(value: Any) -> str | None:
    if isinstance(value, str):
        return value if value in ("head", "sphere") else None
    if isinstance(value, dict):
        for key in ("ellipsoid", "expression", "samples"):
            if key in value:
                return key
        return None
    for key, model in (
        ("ellipsoid", EllipsoidModel),
        ("expression", ExpressionSurfaceModel),
        ("samples", SamplesModel),
    ):
        if isinstance(value, model):
            return key
    return None


SurfaceSpec = Annotated[
    Annotated[Literal["head"], Tag("head")]
    | Annotated[Literal["sphere"], Tag("sphere")]
    | Annotated[EllipsoidModel, Tag("ellipsoid")]
    | Annotated[ExpressionSurfaceModel, Tag("expression")]
    | Annotated[SamplesModel, Tag("samples")],
    Discriminator(
        _surface_tag,
        custom_error_type="surface",
        custom_error_message='expected "head", "sphere", {"ellipsoid": [a, b, c]}, '
        '{"expression": "…", "extent": [w, h]} or {"samples": [[x, y, z], …]}',
    ),
]
