"""Inline analog figures in scene files, as typed models (SPEC section 5).

A figure is potentiometers, styles and curves; each curve a primitive (its parameters by
kind), a chain of coordinate transformations (the paper's Figure 2) and a style. Constants
are numbers or expressions of the pots and of time, compiled later by the safe evaluator.
The bundled figures (``data/figures/*.json``) follow the same model.

The scene model refers to this module through :class:`.fields.LazyModel`: it is imported
(and its classes built, some 45 ms of pydantic's work) only when a scene has figures.
"""

from __future__ import annotations

import keyword
from typing import Annotated, Any, Literal, get_args

from pydantic import Discriminator, Field, Strict, Tag, field_validator, model_validator

from ..expr import CONSTANTS, FUNCTIONS
from ..formats.fields import Colour, Name, PlaceModel, Strict_

__all__ = ["CURVE_KINDS", "FigureModel", "default_params"]

Number = Annotated[float, Strict(), Field(allow_inf_nan=False, ge=-1e9, le=1e9)]
ExprText = Annotated[str, Field(min_length=1, max_length=400)]
Constant = Annotated[
    Annotated[Number, Tag("number")] | Annotated[ExprText, Tag("expression")],
    Discriminator(
        lambda v: "expression" if isinstance(v, str) else "number",
        custom_error_type="constant",
        custom_error_message="expected a number or an expression",
    ),
]
Width = Annotated[float, Strict(), Field(ge=0, le=1000, allow_inf_nan=False)]
RESERVED = frozenset({"t", "f"}) | frozenset(CONSTANTS) | frozenset(FUNCTIONS)


class PotModel(Strict_):
    """A potentiometer: its range and its default setting."""

    range: tuple[Number, Number] = (0.0, 1.0)
    default: Number | None = None

    @model_validator(mode="after")
    def _in_range(self) -> PotModel:
        low, high = self.range
        if not low < high:
            raise ValueError(f"range must run from low to high, got [{low:g}, {high:g}]")
        if self.default is not None and not low <= self.default <= high:
            raise ValueError(f"default {self.default:g} is outside {low:g} … {high:g}")
        return self


class FigureStyleModel(Strict_):
    width: Width = 2.0
    color: Colour = "#1a1a1a"
    fill: Colour | None = None


class CircleParams(Strict_):
    r: Constant = 1.0
    a0: Constant = 0.0
    sweep: Constant = 360.0


class EllipseParams(Strict_):
    rx: Constant = 1.0
    ry: Constant = 0.5
    a0: Constant = 0.0
    sweep: Constant = 360.0


class SpiralParams(Strict_):
    r: Constant = 1.0
    zeta: Constant = 0.02
    turns: Constant = 12.0


class ParabolaParams(Strict_):
    a: Constant = 1.0
    x0: Constant = -1.0
    x1: Constant = 1.0


class HyperbolaParams(Strict_):
    a: Constant = 1.0
    b: Constant = 1.0
    s0: Constant = -1.0
    s1: Constant = 1.0


class LineParams(Strict_):
    x0: Constant = 0.0
    y0: Constant = 0.0
    x1: Constant = 1.0
    y1: Constant = 0.0


_STEPS = ("move", "rotate", "scale", "bend_x", "bend_y", "taper_x", "taper_y")


def _step_tag(value: Any) -> str | None:
    if isinstance(value, (list, tuple)) and value and value[0] in _STEPS:
        return str(value[0])
    return None


Transform = Annotated[
    Annotated[tuple[Literal["move"], Constant, Constant], Tag("move")]
    | Annotated[tuple[Literal["rotate"], Constant], Tag("rotate")]
    | Annotated[tuple[Literal["scale"], Constant, Constant], Tag("scale")]
    | Annotated[tuple[Literal["bend_x"], Constant], Tag("bend_x")]
    | Annotated[tuple[Literal["bend_y"], Constant], Tag("bend_y")]
    | Annotated[tuple[Literal["taper_x"], Constant], Tag("taper_x")]
    | Annotated[tuple[Literal["taper_y"], Constant], Tag("taper_y")],
    Discriminator(
        _step_tag,
        custom_error_type="transformation",
        custom_error_message="expected [name, constants…] with name one of " + ", ".join(_STEPS),
    ),
]


class _Curve(Strict_):
    name: Name | None = None
    transforms: list[Transform] = Field(default_factory=list, max_length=64)
    style: Name | None = None
    samples: Annotated[int, Strict(), Field(ge=3, le=100_000)] = 256


class CircleCurve(_Curve):
    kind: Literal["circle"]
    params: CircleParams = CircleParams()


class EllipseCurve(_Curve):
    kind: Literal["ellipse"]
    params: EllipseParams = EllipseParams()


class SpiralCurve(_Curve):
    kind: Literal["spiral"]
    params: SpiralParams = SpiralParams()


class ParabolaCurve(_Curve):
    kind: Literal["parabola"]
    params: ParabolaParams = ParabolaParams()


class HyperbolaCurve(_Curve):
    kind: Literal["hyperbola"]
    params: HyperbolaParams = HyperbolaParams()


class LineCurve(_Curve):
    kind: Literal["line"]
    params: LineParams = LineParams()


class ResponseParams(Strict_):
    x1: Constant = -1.0
    y1: Constant = 0.0
    qx: Constant = 0.0
    qy: Constant = 1.0
    x2: Constant = 1.0
    y2: Constant = 0.0
    t1: Constant = 15.0


class ResponseCurve(_Curve):
    """The paper's curve generator itself: one analog segment P1 -> P2 on Q (Figure 10)."""

    kind: Literal["response"]
    params: ResponseParams = ResponseParams()


Curve = Annotated[
    CircleCurve
    | EllipseCurve
    | SpiralCurve
    | ParabolaCurve
    | HyperbolaCurve
    | LineCurve
    | ResponseCurve,
    Field(discriminator="kind"),
]


class FigureModel(Strict_):
    """A figure of equations whose constants are potentiometers (SPEC section 5)."""

    name: Name = "figure"
    description: str = Field(
        "", max_length=4000, description="what the figure is and how its pots move it"
    )
    pots: dict[Name, PotModel] = Field(default_factory=dict, max_length=100)
    styles: dict[Name, FigureStyleModel] = Field(default_factory=dict)
    curves: list[Curve] = Field(min_length=1, max_length=1000)
    place: PlaceModel | None = None
    out_of_range: Literal["clamp", "refuse"] = "clamp"

    @field_validator("pots")
    @classmethod
    def _pot_names(cls, pots: dict[str, PotModel]) -> dict[str, PotModel]:
        for name in pots:
            if not name.isidentifier() or keyword.iskeyword(name):
                raise ValueError(f"pot name {name!r} must be a plain name (letters, digits, _)")
            if name in RESERVED:
                raise ValueError(
                    f"pot name {name!r} is taken (t is time in seconds, f the frame, and "
                    f"{', '.join(sorted(RESERVED - {'t', 'f'}))} are constants and functions)"
                )
        return pots

    @model_validator(mode="after")
    def _styles_exist(self) -> FigureModel:
        for k, curve in enumerate(self.curves):
            if curve.style is not None and curve.style not in self.styles:
                known = ", ".join(sorted(self.styles)) or "none defined"
                raise ValueError(
                    f"curves[{k}].style: style {curve.style!r} does not exist (styles: {known})"
                )
        return self


def default_params(kind: str) -> dict[str, float | str]:
    """The parameters of a curve kind with their defaults, from its ``*Params`` model (the one
    place they are written; :data:`.primitives.PRIMITIVES` evaluates them)."""
    for member in get_args(get_args(Curve)[0]):
        if get_args(member.model_fields["kind"].annotation) == (kind,):
            params: dict[str, float | str] = member.model_fields["params"].default.model_dump()
            return params
    raise KeyError(kind)


CURVE_KINDS: tuple[str, ...] = tuple(
    get_args(member.model_fields["kind"].annotation)[0] for member in get_args(get_args(Curve)[0])
)
