"""Figures from their file format: validated by the one model (:mod:`.model`), then built.

Every check of a figure's shape (its kinds, parameters, transformations, styles, sample
counts, pots) is :class:`~.model.FigureModel`'s; what is left here is the expressions, compiled
against the figure's pots (a name no pot has is refused, naming the figure, curve and text).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ..expr import compile_expr
from ..formats.jsonio import where as json_where
from ..style import Style, parse_colour
from .figure import Curve, Figure
from .pots import FigureError, Pot
from .primitives import PRIMITIVES

if TYPE_CHECKING:
    from .model import FigureModel

__all__ = ["TIME_NAMES", "figure_from_json", "figure_from_model"]

TIME_NAMES = frozenset({"t", "f"})


def figure_from_json(obj: Any, *, where: str = "figure") -> Figure:
    """Build a Figure from its JSON description: validated by :class:`~.model.FigureModel`
    (errors name ``where`` and the JSON path), then :func:`figure_from_model`."""
    from pydantic import ValidationError

    from ..formats.located import message
    from .model import FigureModel

    try:
        model = FigureModel.model_validate(obj)
    except ValidationError as exc:
        loc, text = message(obj, exc)
        raise FigureError(f"{where}: {json_where(loc) + ': ' if loc else ''}{text}") from None
    except RecursionError:
        raise FigureError(f"{where}: the figure is nested too deeply") from None
    return figure_from_model(model)


def figure_from_model(model: FigureModel) -> Figure:
    """The Figure of a validated model; errors in its expressions name the figure, curve and
    text."""
    here = f"figure {model.name!r}"
    pots = []
    for name, pot in model.pots.items():
        low, high = pot.range
        pots.append(Pot(name, low, high, low if pot.default is None else pot.default))
    names = frozenset(model.pots) | TIME_NAMES
    styles = {
        k: Style(
            width=s.width,
            color=parse_colour(s.color),
            fill=parse_colour(s.fill) if s.fill else None,
            curve="polyline",
        )
        for k, s in model.styles.items()
    }
    curves = []
    for k, spec in enumerate(model.curves):
        cname = spec.name if spec.name is not None else f"curve {k}"
        cw = f"{here}, curve {cname!r}"
        raw = spec.params.model_dump()
        params = {p: compile_expr(v, names=names, where=f"{cw}, {p}") for p, v in raw.items()}
        transforms = tuple(
            (
                step[0],
                tuple(compile_expr(c, names=names, where=f"{cw}, {step[0]}") for c in step[1:]),
            )
            for step in spec.transforms
        )
        sweep = raw.get("sweep", 0)
        closed = (
            PRIMITIVES[spec.kind].closable
            and isinstance(sweep, (int, float))
            and abs(float(sweep)) >= 360
        )
        style = styles[spec.style] if spec.style else Style()
        curves.append(Curve(cname, spec.kind, params, transforms, style, spec.samples, closed))
    place = model.place
    return Figure(
        model.name,
        tuple(pots),
        tuple(curves),
        clamp=model.out_of_range == "clamp",
        origin=(0.0, 0.0) if place is None else (place.x, place.y),
        scale=1.0 if place is None else place.scale,
        description=model.description,
    )
