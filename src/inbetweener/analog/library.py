"""The bundled figures (the paper's Figures 4 and 5), stored as JSON in data/figures/."""

from __future__ import annotations

import json
from importlib import resources

from .figure import Figure
from .load import figure_from_json
from .pots import FigureError

__all__ = ["builtin", "builtin_names"]


def builtin_names() -> tuple[str, ...]:
    folder = resources.files("inbetweener").joinpath("data/figures")
    return tuple(sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".json")))


def builtin(name: str) -> Figure:
    """A bundled figure: ``"obaq"`` (Oba-Q) or ``"rabbit_car"`` (a rabbit driving a car)."""
    if name not in builtin_names():
        raise FigureError(f"no bundled figure {name!r}; there are {', '.join(builtin_names())}")
    text = resources.files("inbetweener").joinpath(f"data/figures/{name}.json").read_text("utf-8")
    return figure_from_json(json.loads(text), where=f"bundled figure {name!r}")
