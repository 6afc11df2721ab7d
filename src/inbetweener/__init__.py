"""inbetweener: computer-assisted cartoon animation after Miura, Iwata and Tsuda (1967).

The core API (numpy only):

- :class:`Drawing`, :class:`PointKind`, :class:`DrawingError`: key drawings as series of
  typed points (SPEC section 1);
- :func:`tangent_controls`: tangents by parabolic approximation (SPEC section 2);
- :func:`analog_curve`, :func:`simulate_analog_circuit`, :func:`smooth`: the paper's analog
  curve generator and its modern alternatives (SPEC section 3);
- :func:`type1`, :func:`type2`, :func:`inbetween`, :class:`Part`, :class:`MotionPath` and
  the timings (:class:`Linear`, :class:`Ease`, :class:`SpacingChart`, :class:`ReadPoints`):
  inbetween frames (SPEC section 4); :func:`align` makes two keys correspond;
- :func:`load_drawing`, :func:`save_drawing`, :func:`load_scene`: the file formats;
  :func:`import_svg`, :func:`svg_scene`, :func:`write_import`: drawings from SVG files (the
  SVG parser, svgelements, is imported only when a file is read).

Names are imported when first used, so ``import inbetweener`` (and the command line's
start-up) costs almost nothing. Under IPython (a Jupyter notebook), importing the package
also registers the rich displays of :mod:`inbetweener.notebook` (drawings as SVG, inbetweens
and scenes as inline videos), still without importing numpy.
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING

from ._lazy import lazy_names

__version__ = "0.2.0"

_WHERE = {
    "Alignment": "core.align",
    "align": "core.align",
    "analog_curve": "core.curves",
    "analog_weights": "core.curves",
    "simulate_analog_circuit": "core.curves",
    "Drawing": "core.drawing",
    "DrawingError": "core.drawing",
    "PointKind": "core.drawing",
    "Frames": "core.inbetween",
    "Part": "core.inbetween",
    "inbetween": "core.inbetween",
    "type1": "core.inbetween",
    "type2": "core.inbetween",
    "MotionPath": "core.paths",
    "METHODS": "core.smooth",
    "smooth": "core.smooth",
    "closing_controls": "core.tangents",
    "tangent_controls": "core.tangents",
    "Ease": "core.timing",
    "Linear": "core.timing",
    "ReadPoints": "core.timing",
    "SpacingChart": "core.timing",
    "Timing": "core.timing",
    "TimingError": "core.timing",
    "InbetweenerError": "errors",
    "load_drawing": "formats.drawing_json",
    "save_drawing": "formats.drawing_json",
    "FormatError": "formats.jsonio",
    "load_scene": "scene",
    "Scene": "scene",
    "ImportSummary": "formats.svg_import",
    "SvgImport": "formats.svg_import",
    "import_svg": "formats.svg_import",
    "svg_scene": "formats.svg_import",
    "write_import": "formats.svg_import",
}

__all__ = [
    "METHODS",
    "Alignment",
    "Drawing",
    "DrawingError",
    "Ease",
    "FormatError",
    "Frames",
    "ImportSummary",
    "InbetweenerError",
    "Linear",
    "MotionPath",
    "Part",
    "PointKind",
    "ReadPoints",
    "Scene",
    "SpacingChart",
    "SvgImport",
    "Timing",
    "TimingError",
    "align",
    "analog_curve",
    "analog_weights",
    "closing_controls",
    "import_svg",
    "inbetween",
    "load_drawing",
    "load_scene",
    "save_drawing",
    "simulate_analog_circuit",
    "smooth",
    "svg_scene",
    "tangent_controls",
    "type1",
    "type2",
    "write_import",
]


__getattr__, __dir__ = lazy_names(__name__, _WHERE)


def _register_in_ipython() -> None:
    """Attach the notebook displays if IPython is running (it is then already imported)."""
    ipython = sys.modules.get("IPython")
    get = getattr(ipython, "get_ipython", None)
    shell = get() if get is not None else None
    if shell is not None and hasattr(shell, "display_formatter"):
        from .notebook import register

        register(shell)


_register_in_ipython()

if TYPE_CHECKING:
    from .core.align import Alignment, align
    from .core.curves import analog_curve, analog_weights, simulate_analog_circuit
    from .core.drawing import Drawing, DrawingError, PointKind
    from .core.inbetween import Frames, Part, inbetween, type1, type2
    from .core.paths import MotionPath
    from .core.smooth import METHODS, smooth
    from .core.tangents import closing_controls, tangent_controls
    from .core.timing import Ease, Linear, ReadPoints, SpacingChart, Timing, TimingError
    from .errors import InbetweenerError
    from .formats.drawing_json import load_drawing, save_drawing
    from .formats.jsonio import FormatError
    from .formats.svg_import import ImportSummary, SvgImport, import_svg, svg_scene, write_import
    from .scene import Scene, load_scene
