"""Motion paths: drawings of typed points that say where a representative point goes.

"The curve indicating the movement between these two frames is then read into the
computer" (SPEC section 4). A path is smoothed like any drawing; a timing then picks the
position of each frame along its arc length, or (``ReadPoints``) the read points are the
frames themselves.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .drawing import Drawing, DrawingError
from .smooth import Method, smooth
from .timing import Linear, ReadPoints, Timing, TimingError

__all__ = ["MotionPath", "path_positions"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class MotionPath:
    """A one-stroke drawing used as a path, smoothed once (``method``, ``tolerance``)."""

    drawing: Drawing
    method: Method = "analog"
    tolerance: float = 0.05
    _line: FloatArray = field(init=False, repr=False)
    _arc: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if len(self.drawing.strokes) != 1:
            raise DrawingError(
                f"a motion path is one stroke; this drawing has {len(self.drawing.strokes)}"
            )
        line = smooth(self.drawing, method=self.method, tolerance=self.tolerance)[0]
        arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(line, axis=0).T))])
        object.__setattr__(self, "_line", line)
        object.__setattr__(self, "_arc", arc)

    @property
    def length(self) -> float:
        return float(self._arc[-1])

    @property
    def line(self) -> FloatArray:
        return self._line

    def at_fractions(self, fractions: ArrayLike) -> FloatArray:
        """Points at the given fractions of arc length; beyond 0 or 1 (an overshooting
        easing) the path is continued along its end tangents."""
        f = np.asarray(fractions, dtype=np.float64)
        arc, line = self._arc, self._line
        if arc[-1] == 0:
            return np.repeat(line[:1], len(f), axis=0)
        s = f * arc[-1]
        out = np.stack([np.interp(s, arc, line[:, 0]), np.interp(s, arc, line[:, 1])], axis=1)
        for mask, end, inner, at in ((f < 0, 0, 1, 0.0), (f > 1, -1, -2, arc[-1])):
            if mask.any():
                # Find the first sample away from the end to get a direction.
                direction = _end_direction(line, end, inner)
                out[mask] = line[end] + (s[mask] - at)[:, None] * direction
        return out

    def positions(self, frames: int, timing: Timing | None = None) -> FloatArray:
        """The (frames, 2) positions of a representative point, by ``timing``."""
        timing = timing or Linear()
        if isinstance(timing, ReadPoints):
            if len(self.drawing) != frames:
                raise TimingError(
                    f"read-points timing: the path has {len(self.drawing)} points "
                    f"but the motion has {frames} frames"
                )
            return self.drawing.points.copy()
        return self.at_fractions(timing.fractions(frames - 1))


def _end_direction(line: FloatArray, end: int, inner: int) -> FloatArray:
    d = line[end] - line[inner]
    norm = float(np.hypot(*d))
    return d / norm if norm > 0 else np.zeros(2)


def path_positions(
    path: MotionPath | ArrayLike, frames: int | None, timing: Timing | None, *, name: str
) -> FloatArray:
    """Positions from a MotionPath (needs ``frames``) or an explicit (m+1, 2) array."""
    if isinstance(path, MotionPath):
        if frames is None:
            if isinstance(timing, ReadPoints):
                frames = len(path.drawing)
            else:
                raise TimingError(f"{name}: a motion path needs a frame count")
        return path.positions(frames, timing)
    arr = np.asarray(path, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 2 or len(arr) < 2:
        raise DrawingError(f"{name}: expected an (m+1, 2) array of positions, got {arr.shape}")
    if not np.isfinite(arr).all():
        j = int(np.flatnonzero(~np.isfinite(arr).all(axis=1))[0])
        raise DrawingError(f"{name}: frame {j}: position must be finite, got {arr[j].tolist()}")
    if frames is not None and len(arr) != frames:
        raise DrawingError(f"{name}: has {len(arr)} positions but the motion has {frames} frames")
    return arr
