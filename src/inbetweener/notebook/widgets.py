"""The paper's knobs in a notebook: live sliders (ipywidgets) that redraw a figure or a head.

The analog computer method turned potentiometers by hand and watched the figure move on the
CRT (SPEC section 5): :func:`interact_figure` (``figure.interact()``) gives one slider per
pot and redraws the figure as they move. :func:`interact_head` does the same for a head on
its clay-model surface (SPEC section 6) with yaw, pitch and roll. The picture keeps one box
for every setting, so a hop or a turn moves the drawing instead of re-centring it. ipywidgets
is an optional extra: ``pip install "inbetweener[notebook]"``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from ..errors import OptionError
from ..frame import Layer
from ..style import Style
from . import NotebookError
from .pictures import SIZE, Box, layers_box, picture_svg

__all__ = ["interact_figure", "interact_head"]

INSTALL = 'pip install "inbetweener[notebook]"'


def _ipywidgets() -> Any:
    try:
        import ipywidgets
    except ImportError:
        raise NotebookError(
            f"live sliders need ipywidgets, which is not installed: {INSTALL}"
        ) from None
    return ipywidgets


def _union(boxes: Sequence[Box]) -> Box:
    b = np.array(boxes)
    return float(b[:, 0].min()), float(b[:, 1].min()), float(b[:, 2].max()), float(b[:, 3].max())


def _panel(sliders: list[Any], draw: Callable[[dict[str, float]], str], *, title: str) -> Any:
    """The picture beside its sliders, redrawn whenever one of them moves; and a reset."""
    w = _ipywidgets()
    defaults = {s.description: s.value for s in sliders}
    picture = w.HTML(value=draw(defaults))

    def redraw(_: Any = None) -> None:
        picture.value = draw({s.description: float(s.value) for s in sliders})

    for s in sliders:
        s.observe(redraw, names="value")
    reset = w.Button(description="reset", tooltip="every slider back to its default")

    def on_reset(_: Any) -> None:
        for s in sliders:
            s.value = defaults[s.description]

    reset.on_click(on_reset)
    heading = w.HTML(value=f"<b>{title}</b>")
    column = w.VBox([heading, *sliders, reset], layout=w.Layout(margin="0 0 0 12px"))
    return w.HBox([picture, column], layout=w.Layout(align_items="center"))


def interact_figure(
    figure: Any, *, size: tuple[float, float] = SIZE, box: Box | None = None
) -> Any:
    """One slider per potentiometer of an analog ``figure`` (its range, from its default),
    redrawing the figure as they move. Returns the ipywidgets panel: the picture (an
    ``HTML`` widget holding SVG) beside a column of a title, the sliders and a reset button.

    ``box`` (x0, y0, x1, y1, canvas units) fixes what is shown; by default it holds the
    figure at its defaults and with each pot at either end of its range.
    """
    w = _ipywidgets()
    if box is None:
        settings: list[dict[str, float]] = [{}]
        for pot in figure.pots:
            settings += [{pot.name: pot.low}, {pot.name: pot.high}]
        boxes = []
        for values in settings:
            drawn = figure.draw(values)
            boxes.append(layers_box([Layer(drawn.drawing, drawn.styles)]))
        box = _union(boxes)
    sliders = [
        w.FloatSlider(
            value=pot.default,
            min=pot.low,
            max=pot.high,
            step=(pot.high - pot.low) / 100 or 0.01,
            description=pot.name,
            continuous_update=True,
            readout_format=".2f",
        )
        for pot in figure.pots
    ]

    def draw(values: dict[str, float]) -> str:
        drawn = figure.draw(values)
        return picture_svg([Layer(drawn.drawing, drawn.styles)], size=size, box=box).svg

    return _panel(sliders, draw, title=f"{figure.name}: potentiometers")


def interact_head(
    features: Any,
    surface: Any = None,
    view: Any = None,
    *,
    styles: Style | Sequence[Style] | None = None,
    outline_style: Style | None = None,
    grid_style: Style | None = None,
    outline: bool = True,
    wireframe: bool = False,
    size: tuple[float, float] = SIZE,
) -> Any:
    """Yaw, pitch and roll sliders turning a head (SPEC section 6), redrawn as they move.

    ``features`` is the frontal drawing of the eyes and mouth (canvas pixels), ``surface``
    the clay model (default :meth:`Surface.head`), ``view`` where the head sits and how it
    is seen (default :class:`View`; its yaw, pitch and roll are where the sliders start).
    ``styles`` inks the features (one style, or one per stroke); the outline takes
    ``outline_style`` (default the first feature's) and the ``wireframe`` ``grid_style``, as
    a ``turn`` shot of a scene does. Returns the ipywidgets panel, as :func:`interact_figure`.
    """
    from ..scene.shots_figures import turned_layer
    from ..style import GRID_STYLE
    from ..surface import Surface, View, project_features

    w = _ipywidgets()
    surface = surface if surface is not None else Surface.head()
    view = view if view is not None else View()
    n = len(features.strokes)
    if styles is None:
        per_stroke: tuple[Style, ...] = (Style(width=3.0),) * n
    elif isinstance(styles, Style):
        per_stroke = (styles,) * n
    else:
        per_stroke = tuple(styles)
        if len(per_stroke) != n:
            raise OptionError(f"styles: {len(per_stroke)} given for {n} strokes of features")
    frontal = View(view.centre, view.scale)
    # Every view of the body stays within the radius of its bounding box about the centre.
    radius = float(np.linalg.norm(surface.box[:, 1]))
    if view.projection == "perspective":
        radius *= view.distance / (view.distance - radius)
    reach = radius * view.scale * 1.02
    cx, cy = view.centre
    box: Box = (cx - reach, cy - reach, cx + reach, cy + reach)
    ranges = {"yaw": (-90.0, 90.0), "pitch": (-60.0, 60.0), "roll": (-60.0, 60.0)}
    sliders = [
        w.FloatSlider(
            value=float(np.clip(getattr(view, name), low, high)),
            min=low,
            max=high,
            step=1.0,
            description=name,
            continuous_update=True,
            readout_format=".0f",
        )
        for name, (low, high) in ranges.items()
    ]

    def draw(angles: dict[str, float]) -> str:
        turned = dataclasses.replace(view, **angles)
        proj = project_features(
            features, surface, turned, frontal=frontal, outline=outline, wireframe=wireframe
        )
        layer = turned_layer(
            proj,
            per_stroke,
            outline_style=outline_style or per_stroke[0],
            grid_style=grid_style or GRID_STYLE,
        )
        return picture_svg([layer] if layer is not None else [], size=size, box=box).svg

    return _panel(sliders, draw, title=f"{surface.name}: yaw, pitch, roll")
