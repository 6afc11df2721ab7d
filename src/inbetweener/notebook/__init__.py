"""Jupyter: drawings show themselves, inbetweens and scenes play inline, pots get sliders.

In a notebook (any IPython shell) the project's objects display themselves richly:

- a :class:`~inbetweener.Drawing` as SVG: its smoothed strokes and its read points marked
  as in the paper's figures (dots for start and end, hollow circles for smooth points,
  squares for corners); a frame, an analog figure and what ``figure.draw`` returns too;
- the :class:`~inbetweener.Frames` of ``type1``/``type2``/``inbetween`` and a loaded
  :class:`~inbetweener.Scene` as a short video that plays inline, with a frame slider;
- ``figure.interact()`` and :func:`interact_head` give one slider per potentiometer (or
  yaw, pitch and roll), redrawing as they move (``pip install "inbetweener[notebook]"``).

:func:`show` draws several drawings in one picture (with the tangents' control triangles,
if asked); :func:`preview` makes the animated preview with other options.

Why formatters registered by name, and not ``_repr_svg_`` methods on the core types: the
core (numpy only) is the ground floor and never imports a renderer, while a picture needs
the backends above it. IPython can attach a formatter to a class named by its module and
name (``for_type_by_name``) without importing it; ``import inbetweener`` calls
:func:`register` when, and only when, IPython is already running (it is then in
``sys.modules``, so nothing is imported for the check), so the floors stay one-way and
``import inbetweener`` stays cheap outside notebooks. This module imports nothing but the
standard library until a formatter is called; ``%load_ext inbetweener.notebook`` registers
the formatters by hand (in a shell started after ``import inbetweener``).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any, NamedTuple

from .._lazy import lazy_names
from ..errors import InbetweenerError

__all__ = [
    "NotebookError",
    "Picture",
    "Preview",
    "interact_figure",
    "interact_head",
    "load_ipython_extension",
    "preview",
    "register",
    "show",
]


class NotebookError(InbetweenerError):
    """A notebook feature that cannot run here (an optional package missing, say)."""


_WHERE = {
    "Picture": "pictures",
    "show": "pictures",
    "Preview": "previews",
    "preview": "previews",
    "interact_figure": "widgets",
    "interact_head": "widgets",
}


class Formatter(NamedTuple):
    """A display of a core type in a notebook: the class (by its module and name, so that
    nothing is imported before IPython asks), its mime type, and this package's function
    (``"module:function"``) that formats it."""

    mime: str
    module: str
    cls: str
    function: str


FORMATTERS: tuple[Formatter, ...] = (
    Formatter("image/svg+xml", "inbetweener.core.drawing", "Drawing", "pictures:drawing_svg"),
    Formatter("image/svg+xml", "inbetweener.frame", "Frame", "pictures:frame_svg"),
    Formatter("image/svg+xml", "inbetweener.analog.figure", "Figure", "pictures:figure_svg"),
    Formatter(
        "image/svg+xml", "inbetweener.analog.figure", "FigureDrawing", "pictures:figure_drawing_svg"
    ),
    Formatter("text/html", "inbetweener.core.inbetween", "Frames", "previews:frames_html"),
    Formatter("text/html", "inbetweener.scene.timeline", "Scene", "previews:scene_html"),
)


def _formatter(target: str) -> Any:
    """A formatter that imports its module only when IPython first calls it."""
    module, name = target.split(":")

    def format(obj: Any) -> Any:
        return getattr(importlib.import_module(f".{module}", __name__), name)(obj)

    format.__name__ = name
    return format


def register(shell: Any = None) -> None:
    """Attach the rich displays to the IPython ``shell`` (default: the running one)."""
    if shell is None:
        ipython: Any = importlib.import_module("IPython")
        shell = ipython.get_ipython()
        if shell is None:
            return
    formatters = shell.display_formatter.formatters
    for f in FORMATTERS:
        formatters[f.mime].for_type_by_name(f.module, f.cls, _formatter(f.function))


def load_ipython_extension(shell: Any) -> None:
    """``%load_ext inbetweener.notebook``."""
    register(shell)


__getattr__, __dir__ = lazy_names(__name__, _WHERE)


if TYPE_CHECKING:
    from .pictures import Picture, show
    from .previews import Preview, preview
    from .widgets import interact_figure, interact_head
