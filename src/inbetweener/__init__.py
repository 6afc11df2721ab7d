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
"""

from .core.align import Alignment, align
from .core.curves import analog_curve, analog_weights, simulate_analog_circuit
from .core.drawing import Drawing, DrawingError, PointKind
from .core.inbetween import Frames, Part, inbetween, type1, type2
from .core.paths import MotionPath
from .core.smooth import METHODS, smooth
from .core.tangents import closing_controls, tangent_controls
from .core.timing import Ease, Linear, ReadPoints, SpacingChart, Timing, TimingError
from .formats.drawing_json import load_drawing, save_drawing
from .formats.jsonio import FormatError
from .formats.svg_import import ImportSummary, SvgImport, import_svg, svg_scene, write_import

__version__ = "0.1.0"


def load_scene(path: str) -> object:
    """Load and validate a scene file (see :mod:`inbetweener.formats.scene`)."""
    from .formats.scene import load_scene as _load

    return _load(path)


__all__ = [
    "METHODS",
    "Alignment",
    "Drawing",
    "DrawingError",
    "Ease",
    "FormatError",
    "Frames",
    "ImportSummary",
    "Linear",
    "MotionPath",
    "Part",
    "PointKind",
    "ReadPoints",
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
