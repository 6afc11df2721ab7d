"""The part tree of an inbetween (SPEC section 4, "several moving parts"): parts, their
nesting, the checks of their ranges and shared points, and the similarities that carry a
part and compose a parent's motion with its child's.

:func:`inbetweener.core.inbetween.inbetween` walks the tree parent first
(:func:`parent_first_order`), each part's motion made by :mod:`.part_motion`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._types import ComplexArray
from .drawing import DrawingError, point_index
from .paths import MotionPath
from .similarity import PathsAbout
from .timing import Timing

__all__ = [
    "Part",
    "PathLike",
    "Similarity",
    "check_parts",
    "compose",
    "parent_first_order",
    "part_similarity",
    "pull_back",
    "reference_vector",
]


PathLike = MotionPath | ArrayLike


@dataclass(frozen=True)
class Part:
    """A range of point indices (``first`` … ``last``) moving with its own representative
    points and paths (SPEC section 4, "several moving parts").

    ``tip`` and ``base`` are point indices for Type I; for Type II they may also be (x, y)
    coordinates, the two ends of a reference vector. Left out, they are the range's first
    and last points, as in the paper ("the first and the last point of the range").
    ``parent`` is the index of an enclosing part (beyond the paper): this part's paths are
    then drawn relative to the parent, in the parent's position in the first key, and the
    parent's motion is composed on top. A representative point that is also a point of the
    parent may have no path (``None``): it then follows the parent exactly, so the two stay
    joined in every frame whatever their timings.

    In Type I a path may be left out everywhere (beyond the paper, SPEC section 4): the
    point then moves so that the part's reference vector turns and scales evenly between
    the keys (see :func:`.similarity.spiral_paths`), around the other representative point
    if that one has a path or follows the parent, else with its centre on a straight line.
    There a nested part's tip follows the parent only if it is the parent's tip or base;
    otherwise it turns about the base (an elbow bends evenly instead of the forearm being
    blended point by point in the parent's frame, which shrank it).
    ``turn`` (degrees) says which way and how far the vector turns, e.g. +270 for the long
    way round; by default the shorter way (the keys fix it up to whole revolutions).
    ``about``: where a part with neither path goes while its vector turns (see
    :func:`.similarity.spiral_paths`): its centre on a straight line, or every point about
    the keys' similarity's fixed point.
    """

    first: int
    last: int
    tip: int | tuple[float, float] | None = None
    base: int | tuple[float, float] | None = None
    tip_path: PathLike | None = None
    base_path: PathLike | None = None
    timing: Timing | None = None
    parent: int | None = None
    turn: float | None = None
    about: PathsAbout = "centre"

    @property
    def tip_point(self) -> int | tuple[float, float]:
        return self.first if self.tip is None else self.tip

    @property
    def base_point(self) -> int | tuple[float, float]:
        return self.last if self.base is None else self.base


Similarity = tuple[ComplexArray, ComplexArray]  # z ↦ a·z + b, one (a, b) per frame


def reference_vector(
    tip: complex, base: complex, *, key: str, part: str, tip_name: object, base_name: object
) -> complex:
    ref = tip - base
    if ref == 0:
        raise DrawingError(
            f"{part}: tip {tip_name} and base {base_name} coincide in {key} "
            f"(both at ({tip.real:g}, {tip.imag:g})): the reference vector needs a length"
        )
    return ref


def part_similarity(
    pz: ComplexArray, qz: ComplexArray, tip: complex, base: complex, *, label: str
) -> Similarity:
    """Per frame, the similarity carrying the first key's base -> tip onto q_j -> P_j."""
    ref = reference_vector(
        tip, base, key="the first key", part=label, tip_name="tip", base_name="base"
    )
    a = (pz - qz) / ref
    return a, qz - a * base


def compose(outer: Similarity, inner: Similarity) -> Similarity:
    """outer ∘ inner, frame by frame."""
    a1, b1 = outer
    a2, b2 = inner
    return a1 * a2, a1 * b2 + b1


def parent_first_order(parts: Sequence[Part]) -> list[int]:
    order: list[int] = []
    state: dict[int, int] = {}

    def visit(k: int, chain: tuple[int, ...]) -> None:
        if state.get(k) == 2:
            return
        if k in chain:
            raise DrawingError(f"part {k}: parents form a cycle ({' -> '.join(map(str, chain))})")
        parent = parts[k].parent
        if parent is not None:
            if not 0 <= parent < len(parts):
                raise DrawingError(f"part {k}: parent {parent} does not exist")
            visit(parent, (*chain, k))
        state[k] = 2
        order.append(k)

    for k in range(len(parts)):
        visit(k, ())
    return order


def check_parts(parts: Sequence[Part], n: int, type1: bool) -> NDArray[np.int64]:
    """Ranges inside the drawing; siblings overlap only at a shared representative point."""
    owner = np.full(n, -1, dtype=np.int64)
    for k, part in enumerate(parts):
        label = f"part {k}"
        first = point_index(part.first, n, what=f"{label}: first")
        last = point_index(part.last, n, what=f"{label}: last")
        if last < first:
            raise DrawingError(f"{label}: last point {last} comes before first point {first}")
        if type1:
            point_index(part.tip_point, n, what=f"{label}: tip")
            point_index(part.base_point, n, what=f"{label}: base")
        if part.parent is not None:
            if not (isinstance(part.parent, int) and 0 <= part.parent < len(parts)):
                raise DrawingError(f"{label}: parent {part.parent} does not exist")
            parent = parts[part.parent]
            if first < parent.first or last > parent.last:
                raise DrawingError(
                    f"{label}: points {first}-{last} are not inside its parent "
                    f"(part {part.parent}: points {parent.first}-{parent.last})"
                )
            continue
        for which, path in (("tip_path", part.tip_path), ("base_path", part.base_path)):
            if path is None and not type1:
                raise DrawingError(
                    f"{label}: {which} is missing (in Type II every part needs its paths; "
                    "only a nested part's points that belong to its parent may leave it out)"
                )
        clash = np.flatnonzero(owner[first : last + 1] >= 0) + first
        for i in clash.tolist():
            other = parts[int(owner[i])]
            reps_here = {part.tip_point, part.base_point}
            reps_other = {other.tip_point, other.base_point}
            if i not in reps_here or i not in reps_other:
                raise DrawingError(
                    f"{label} and part {owner[i]} overlap at point {i}; parts may share only "
                    "a point that is a representative point (tip or base) of both"
                )
            if _path_for(part, i) is None or _path_for(other, i) is None:
                raise DrawingError(
                    f"point {i} is a representative point of part {owner[i]} and {label}: "
                    "draw its path (the same in both); paths made from the keys would differ "
                    "and the picture would tear apart"
                )
            if not _same_path(_path_for(part, i), _path_for(other, i)):
                raise DrawingError(
                    f"point {i} is a representative point of part {owner[i]} and {label} "
                    "but follows a different path in each; the picture would tear apart"
                )
        owner[first : last + 1] = k
    return owner


def _path_for(part: Part, i: int) -> PathLike | None:
    return part.tip_path if part.tip_point == i else part.base_path


def _same_path(a: PathLike | None, b: PathLike | None) -> bool:
    if a is b:
        return True
    if a is None or b is None or isinstance(a, MotionPath) or isinstance(b, MotionPath):
        return False
    aa, bb = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return aa.shape == bb.shape and bool(np.array_equal(aa, bb))


def pull_back(parent: Part, s: ComplexArray, e: ComplexArray, n: int) -> ComplexArray:
    """The second key seen from the parent's first-key position (undo the parent's move)."""
    tip_i = point_index(parent.tip_point, n, what="parent: tip")
    base_i = point_index(parent.base_point, n, what="parent: base")
    ref_s = s[tip_i] - s[base_i]
    ref_e = e[tip_i] - e[base_i]
    if ref_s == 0 or ref_e == 0:
        raise DrawingError(f"parent part: tip {tip_i} and base {base_i} coincide in a key")
    pulled: ComplexArray = (e - e[base_i]) * (ref_s / ref_e) + s[base_i]
    return pulled
