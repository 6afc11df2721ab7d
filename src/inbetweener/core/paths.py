"""Motion paths: drawings of typed points that say where a representative point goes.

"The curve indicating the movement between these two frames is then read into the
computer" (SPEC section 4). A path is smoothed like any drawing; a timing then picks the
position of each frame along its arc length, or (``ReadPoints``) the read points are the
frames themselves.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import InitVar, dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from .._types import FloatArray
from .drawing import Drawing, DrawingError
from .smooth import DEFAULT_METHOD, Method, smooth, smooth_each
from .timing import Linear, ReadPoints, Timing, TimingError

__all__ = ["Motion", "MotionPath", "motion", "motion_paths", "path_positions"]


@dataclass(frozen=True)
class MotionPath:
    """A one-stroke drawing used as a path, smoothed once (``method``, ``tolerance``;
    ``smoothed``: its polyline made already, as :func:`motion_paths` makes many at once)."""

    drawing: Drawing
    method: Method = DEFAULT_METHOD
    tolerance: float = 0.05
    smoothed: InitVar[FloatArray | None] = None
    _line: FloatArray = field(init=False, repr=False)
    _arc: FloatArray = field(init=False, repr=False)

    def __post_init__(self, smoothed: FloatArray | None) -> None:
        if len(self.drawing.strokes) != 1:
            raise DrawingError(
                f"a motion path is one stroke; this drawing has {len(self.drawing.strokes)}"
            )
        line = smoothed
        if line is None:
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
        return motion(self, frames, timing, name="path").positions

    def read_fractions(self) -> FloatArray:
        """How far along the path each read point is (by the length of the read polyline)."""
        pts = self.drawing.points
        arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
        if arc[-1] == 0:
            return np.linspace(0.0, 1.0, len(pts))
        return np.asarray(arc / arc[-1], dtype=np.float64)


def motion_paths(
    drawings: Sequence[Drawing], *, methods: Sequence[Method], tolerance: float = 0.05
) -> list[MotionPath]:
    """A :class:`MotionPath` of each one-stroke drawing with its method, smoothed in one go
    (:func:`~.smooth.smooth_each`: a scene's few-point paths took about 0.8 ms each alone,
    mostly numpy's cost per call)."""
    lines = smooth_each(drawings, methods=methods, tolerance=tolerance)
    return [
        # A drawing of more strokes or none is refused by the path itself.
        MotionPath(d, method=m, tolerance=tolerance, smoothed=line[0] if line else None)
        for d, m, line in zip(drawings, methods, lines, strict=True)
    ]


def _end_direction(line: FloatArray, end: int, inner: int) -> FloatArray:
    d = line[end] - line[inner]
    norm = float(np.hypot(*d))
    return d / norm if norm > 0 else np.zeros(2)


class Motion(NamedTuple):
    """Where a representative point is at each evaluated frame position, and how far along
    its motion that is (the fraction by which the keys' shapes blend, SPEC section 4)."""

    positions: FloatArray
    fractions: FloatArray


def _interp_rows(values: FloatArray, j: FloatArray) -> FloatArray:
    """Rows of ``values`` (one per whole frame) at real frame positions ``j``."""
    grid = np.arange(len(values), dtype=np.float64)
    if values.ndim == 1:
        return np.interp(j, grid, values)
    return np.stack([np.interp(j, grid, values[:, k]) for k in range(values.shape[1])], axis=1)


def motion(
    path: MotionPath | ArrayLike,
    frames: int | None,
    timing: Timing | None,
    *,
    name: str,
    at: ArrayLike | None = None,
) -> Motion:
    """The motion of a representative point over ``frames`` frames (m = frames − 1).

    ``path`` is a MotionPath (placed along its arc length by ``timing``, or at its own read
    points with ReadPoints) or an explicit (m+1, 2) array of positions. ``at`` are the frame
    positions to evaluate (reals in [0, m]; default every whole frame); between whole frames
    positions follow the same timing (MotionPath) or a straight line (explicit positions).
    """
    if isinstance(path, MotionPath):
        timing = timing or Linear()
        if frames is None:
            if isinstance(timing, ReadPoints):
                frames = len(path.drawing)
            else:
                raise TimingError(f"{name}: a motion path needs a frame count")
        if frames < 2:
            raise TimingError(f"{name}: a motion needs at least 2 frames, got {frames}")
        m = frames - 1
        j = _positions_to_evaluate(at, frames, name=name)
        if isinstance(timing, ReadPoints):
            if len(path.drawing) != frames:
                raise TimingError(
                    f"{name}: read-points timing: the path has {len(path.drawing)} points "
                    f"but the motion has {frames} frames"
                )
            return Motion(
                _interp_rows(path.drawing.points, j), _interp_rows(path.read_fractions(), j)
            )
        f = timing.fractions_at(j, m)
        return Motion(path.at_fractions(f), f)
    arr = np.asarray(path, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 2 or len(arr) < 2:
        raise DrawingError(f"{name}: expected an (m+1, 2) array of positions, got {arr.shape}")
    if not np.isfinite(arr).all():
        k = int(np.flatnonzero(~np.isfinite(arr).all(axis=1))[0])
        raise DrawingError(f"{name}: frame {k}: position must be finite, got {arr[k].tolist()}")
    if frames is not None and len(arr) != frames:
        raise DrawingError(f"{name}: has {len(arr)} positions but the motion has {frames} frames")
    j = _positions_to_evaluate(at, len(arr), name=name)
    return Motion(_interp_rows(arr, j), j / (len(arr) - 1))


def _positions_to_evaluate(at: ArrayLike | None, frames: int, *, name: str) -> FloatArray:
    if at is None:
        return np.arange(frames, dtype=np.float64)
    j = np.atleast_1d(np.asarray(at, dtype=np.float64))
    if j.ndim != 1 or not np.all(np.isfinite(j)) or np.any(j < 0) or np.any(j > frames - 1):
        raise TimingError(f"{name}: frame positions must lie in 0 … {frames - 1}")
    return j


def path_positions(
    path: MotionPath | ArrayLike, frames: int | None, timing: Timing | None, *, name: str
) -> FloatArray:
    """Positions from a MotionPath (needs ``frames``) or an explicit (m+1, 2) array."""
    return motion(path, frames, timing, name=name).positions
