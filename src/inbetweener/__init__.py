"""inbetweener: computer-assisted cartoon animation after Miura, Iwata and Tsuda (1967).

The core API (numpy only):

- :class:`Drawing`, :class:`PointKind`, :class:`DrawingError`: key drawings as series of
  typed points (SPEC section 1);
- :func:`tangent_controls`: tangents by parabolic approximation (SPEC section 2);
- :func:`analog_curve`, :func:`simulate_analog_circuit`, :func:`smooth`: the paper's analog
  curve generator and its modern alternatives (SPEC section 3);
- :func:`load_drawing`, :func:`save_drawing`: the drawing file format.
"""

from .core.curves import analog_curve, analog_weights, simulate_analog_circuit
from .core.drawing import Drawing, DrawingError, PointKind
from .core.smooth import METHODS, smooth
from .core.tangents import closing_controls, tangent_controls
from .formats.drawing_json import load_drawing, save_drawing
from .formats.jsonio import FormatError

__version__ = "0.1.0"

__all__ = [
    "METHODS",
    "Drawing",
    "DrawingError",
    "FormatError",
    "PointKind",
    "analog_curve",
    "analog_weights",
    "closing_controls",
    "load_drawing",
    "save_drawing",
    "simulate_analog_circuit",
    "smooth",
    "tangent_controls",
]
