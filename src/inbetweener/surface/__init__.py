"""3D from a clay model (SPEC section 6, the paper's Figure 14): features on z = f(x, y).

A head is a surface z = f(x, y) — an expression, a built-in shape, or fitted to heights
measured on a clay model. Eyes and mouth are drawn frontally; every smoothed sample of
them is lifted to (x, y, f(x, y)), turned by a view (yaw, pitch, roll) and projected,
orthographically or in perspective. Beyond the paper, what the head itself hides is not
drawn: strokes are cut where they turn away from the viewer (the pen lifts there), and the
head's outline for the current view is drawn too. The head is taken as the closed body
between the measured front z = f(x, y) and its mirror z = −f(x, y) behind. A point is hidden
where it faces away (cut exactly at the terminator; the test checks a sphere's) or where the
ray from it to the viewer passes through the body (a nose in front of a cheek).

The outline is the body's true silhouette, for any surface, convex or not: the contour
generator (where the surface turns away from the view ray, normal · view = 0, on the front
and on the mirrored back) and the rim (where the body ends, f = 0 for a head), found by
marching squares over the (x, y) domain and refined onto the exact curves by bisection
(:mod:`.contours`); of these, the points whose view line touches the body nowhere else are
the silhouette, joined into one closed outline (:mod:`.outline`). A closed feature partly
hidden is filled over its visible part only: its visible runs, closed along the visible
contour (the outline, or the edge of a nose in front of it) between the cuts
(:mod:`.project`).

Modules: :mod:`.model` (the surface and its body), :mod:`.view` (turn and projection),
:mod:`.outline`, :mod:`.project` (features turned, cut and filled), :mod:`.contours`
(level curves on a grid).
"""

from __future__ import annotations

from .model import Surface, SurfaceError, SurfaceGrid
from .outline import Silhouette, silhouette
from .project import Projected, as_drawing, project_features
from .view import View, rotation

__all__ = [
    "Projected",
    "Silhouette",
    "Surface",
    "SurfaceError",
    "SurfaceGrid",
    "View",
    "as_drawing",
    "project_features",
    "rotation",
    "silhouette",
]
