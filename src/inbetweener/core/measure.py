"""What a person sees of a line at its smooth points: the visible turn (issue 18).

A smooth point should not show as a corner. The limiting tangents on either side can agree
while the curve still hooks into the point within a pixel or two (the paper's analog
response settles into its end like 6/t², SPEC section 3), which the eye reads as a corner.
So the measure is taken at the scale of a pixel, off the drawn polyline:

- the **turn** at arc position s is the angle between the chord from C(s − r) to C(s) and
  the chord from C(s) to C(s + r), r = ``reach`` (1 unit of arc: a pixel on the canvas);
- the curve's **own bending** near the point is what the turn grows by when the chords
  reach twice as far: turn(2r) − turn(r), the bending of the curve just outside the
  point's pixel, on both sides (``bending="local"``, the default); or, as issue 18 first
  put it, the turn taken ``away`` (3 units) before and after the point, averaged
  (``bending="away"``);
- the **visible turn** at a smooth point is its turn less its own bending. A curve of
  even curvature through the point scores 0 either way; a hook or a kink concentrated
  within the pixel scores its extra degrees either way (2·turn(r) − turn(2r) is the turn
  extrapolated to chords of no length: what is left is the kink).

Why "local" is the default: 3 units away is far where the curvature changes within a few
units, on small figures. At the end of the long axis of an exact 9 × 6 ellipse (radius of
curvature 4) the "away" estimate scores 4.1° for the true curve, the local one 0.66°; on
an exact circle both score 0. (A smooth curve's turn over chords of reach r grows as
κ·r + O(r³): the local estimate is off by about κ''·r³, the "away" one by 4.5·κ''·away²·r.)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from .._types import FloatArray
from .drawing import SMOOTH, Drawing
from .smooth import DEFAULT_METHOD, Method, smooth

__all__ = ["Bending", "VisibleTurn", "visible_turns"]

Bending = Literal["local", "away"]


@dataclass(frozen=True)
class VisibleTurn:
    """The visible turn at one smooth point (degrees), its turn and the bending around it."""

    point: int
    excess: float
    turn: float
    bending: float


class _Arc:
    """A polyline read by arc length (a closed one wraps around)."""

    def __init__(self, line: FloatArray, closed: bool) -> None:
        self.z = line[:, 0] + 1j * line[:, 1]
        self.s = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(self.z)))])
        self.length = float(self.s[-1])
        self.closed = closed

    def at(self, s: float) -> complex | None:
        if self.closed and self.length > 0:
            s %= self.length
        elif not 0.0 <= s <= self.length:
            return None
        return complex(np.interp(s, self.s, self.z.real), np.interp(s, self.s, self.z.imag))

    def turn(self, s: float, reach: float) -> float | None:
        """Degrees between the chords reaching ``reach`` before and after arc position s."""
        back, here, ahead = self.at(s - reach), self.at(s), self.at(s + reach)
        if back is None or here is None or ahead is None:
            return None
        u, v = here - back, ahead - here
        if u == 0 or v == 0:
            return None
        return abs(math.degrees(np.angle(v / u)))


def _landing_positions(arc: _Arc, points: FloatArray) -> list[float]:
    """The arc position of each point on its stroke's polyline (it lands there exactly)."""
    out: list[float] = []
    k = 0
    for x, y in points:
        hits = np.flatnonzero(arc.z[k:] == complex(x, y))
        k += int(hits[0]) if len(hits) else 0
        out.append(float(arc.s[k]))
    return out


def visible_turns(
    drawing: Drawing,
    *,
    method: Method = DEFAULT_METHOD,
    reach: float = 1.0,
    away: float = 3.0,
    bending: Bending = "local",
    tolerance: float = 1e-3,
    strokes: Sequence[int] | None = None,
) -> list[VisibleTurn]:
    """The visible turn at every smooth joint of ``drawing`` drawn by ``method``.

    Smooth joints are the ``smooth`` points and the start and end of each closed stroke.
    Lengths are in drawing units (``reach`` 1 and ``away`` 3: pixels on a canvas);
    ``bending`` is how the curve's own bending is estimated (see the module's text);
    ``tolerance`` is the sampling tolerance, well below ``reach``. A point whose stroke
    has too little arc on either side (a stroke end within 2·``reach``, or ``away +
    reach`` for "away") is skipped. ``strokes`` limits the measure to those strokes
    (default: all).
    """
    lines = smooth(drawing, method=method, tolerance=tolerance)
    out: list[VisibleTurn] = []
    chosen = range(len(lines)) if strokes is None else strokes
    for k in chosen:
        first, last = (int(v) for v in drawing.stroke_bounds[k])
        closed = drawing.closed[k]
        arc = _Arc(lines[k], closed)
        where = _landing_positions(arc, drawing.points[first : last + 1])
        codes = drawing.codes[first : last + 1]
        for j, s in enumerate(where):
            if not (codes[j] == SMOOTH or (closed and j in (0, len(where) - 1))):
                continue
            here = arc.turn(s, reach)
            if bending == "local":
                wide = arc.turn(s, 2.0 * reach)
                if here is None or wide is None:
                    continue
                own = wide - here
            else:
                around = [arc.turn(s + side * away, reach) for side in (-1.0, 1.0)]
                if here is None or around[0] is None or around[1] is None:
                    continue
                own = 0.5 * (around[0] + around[1])
            out.append(VisibleTurn(first + j, here - own, here, own))
    return out
