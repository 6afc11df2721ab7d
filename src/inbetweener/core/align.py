"""Making two keys correspond point by point (SPEC section 4, "one-to-one by index").

Type I needs S_i and e_i for the same i. When two keys were drawn with different numbers
of points, :func:`align` resamples them stroke by stroke along arc length, keeping every
corner, stroke end and the points named in ``keep`` (the representative points) as anchors
that correspond one to one. It is an explicit step: the user sees the new drawings.
"""

from __future__ import annotations

import itertools
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from .drawing import CORNER, END, SMOOTH, START, Drawing, DrawingError
from .smooth import smooth

__all__ = ["Alignment", "align"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


class Alignment(NamedTuple):
    """The two resampled keys, and where each original point went (-1: not kept)."""

    start: Drawing
    end: Drawing
    start_index: IntArray
    end_index: IntArray


def _anchors(d: Drawing, stroke: range, keep: set[int]) -> list[int]:
    return [
        i for i in stroke
        if i in (stroke.start, stroke[-1]) or d.codes[i] == CORNER or i in keep
    ]  # fmt: skip


def _resample(line: FloatArray, count: int) -> FloatArray:
    """``count`` points evenly spaced by arc length along ``line`` (ends included)."""
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(line, axis=0).T))])
    if arc[-1] == 0:
        return np.repeat(line[:1], count, axis=0)
    s = np.linspace(0.0, arc[-1], count)
    return np.stack([np.interp(s, arc, line[:, 0]), np.interp(s, arc, line[:, 1])], axis=1)


def _section_lines(d: Drawing, stroke: range, anchors: list[int], tol: float) -> list[FloatArray]:
    """The smoothed curve of a stroke cut at its anchors (closing part appended if closed)."""
    line = smooth(d, tolerance=tol)[list(d.strokes).index(stroke)]
    at = [int(np.flatnonzero((line == d.points[i]).all(axis=1))[0]) for i in anchors]
    cuts = [*at, len(line) - 1] if d.closed[list(d.strokes).index(stroke)] else at
    return [line[a : b + 1] for a, b in itertools.pairwise(cuts)]


def align(
    a: Drawing, b: Drawing, *, keep: tuple[int, ...] | list[int] = (), tolerance: float = 0.05
) -> Alignment:
    """Resample ``a`` and ``b`` so that they correspond point by point.

    Each stroke is cut at its anchors (its ends, its corners and the ``keep`` indices, which
    are in both drawings' own numbering); the k-th section of ``a`` is matched with the k-th
    section of ``b`` and both get the larger of their point counts, evenly spaced along the
    smoothed curve. The strokes and their anchors must match in number.
    """
    if len(a.strokes) != len(b.strokes):
        raise DrawingError(
            f"cannot align: the first drawing has {len(a.strokes)} strokes, "
            f"the second {len(b.strokes)}"
        )
    keep_set = {int(k) for k in keep}
    pts_a: list[FloatArray] = []
    pts_b: list[FloatArray] = []
    codes: list[int] = []
    idx_a = np.full(len(a), -1, dtype=np.int64)
    idx_b = np.full(len(b), -1, dtype=np.int64)
    for s, (ra, rb) in enumerate(zip(a.strokes, b.strokes, strict=True)):
        if a.closed[s] != b.closed[s]:
            raise DrawingError(f"cannot align: stroke {s} is closed in one drawing only")
        anc_a, anc_b = _anchors(a, ra, keep_set), _anchors(b, rb, keep_set)
        if len(anc_a) != len(anc_b):
            raise DrawingError(
                f"cannot align stroke {s}: it has {len(anc_a)} anchors (ends, corners, kept "
                f"points) in the first drawing and {len(anc_b)} in the second"
            )
        sec_a = _section_lines(a, ra, anc_a, tolerance)
        sec_b = _section_lines(b, rb, anc_b, tolerance)
        pos_a, pos_b = np.searchsorted(list(ra), anc_a), np.searchsorted(list(rb), anc_b)
        offset = len(codes)
        n_out = 0
        for k, (la, lb) in enumerate(zip(sec_a, sec_b, strict=True)):
            if k < len(anc_a) - 1:
                count = max(int(pos_a[k + 1] - pos_a[k]), int(pos_b[k + 1] - pos_b[k])) + 1
            else:  # closing section of a closed stroke: back to the start, exclusive
                count = max(len(ra) - int(pos_a[k]), len(rb) - int(pos_b[k])) + 1
            ra_pts, rb_pts = _resample(la, count), _resample(lb, count)
            # Anchors land exactly on the original points.
            ra_pts[0], rb_pts[0] = a.points[anc_a[k]], b.points[anc_b[k]]
            idx_a[anc_a[k]] = offset + n_out
            idx_b[anc_b[k]] = offset + n_out
            pts_a.append(ra_pts[:-1])
            pts_b.append(rb_pts[:-1])
            kinds = [CORNER if a.codes[anc_a[k]] == CORNER else SMOOTH] + [SMOOTH] * (count - 2)
            codes.extend(kinds)
            n_out += count - 1
        if not a.closed[s]:
            pts_a.append(a.points[anc_a[-1]][None, :])
            pts_b.append(b.points[anc_b[-1]][None, :])
            idx_a[anc_a[-1]] = offset + n_out
            idx_b[anc_b[-1]] = offset + n_out
            codes.append(END)
        else:
            codes[-1] = END
        codes[offset] = START
    closed = [s for s in range(len(a.strokes)) if a.closed[s]]
    start = Drawing.from_arrays(np.concatenate(pts_a), np.array(codes, np.int8), closed=closed)
    end = Drawing.from_arrays(np.concatenate(pts_b), np.array(codes, np.int8), closed=closed)
    return Alignment(start, end, idx_a, idx_b)
