"""Drawings as series of typed points (SPEC section 1, the paper's "Reading in the pictures").

A drawing is ONE ordered series of points, each with x, y and a kind. Strokes are the runs
``start … end``; point indices are global over the series. Closed strokes (beyond the paper)
are marked per stroke: the segment from the stroke's ``end`` back to its ``start`` is drawn
and the tangents wrap around, so the ``start`` and ``end`` of a closed stroke are smooth joins.
"""

from __future__ import annotations

import enum
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._types import CodeArray, FloatArray
from ..errors import InbetweenerError

__all__ = ["MAX_WIDTH_FACTOR", "Drawing", "DrawingError", "PointKind", "point_index"]

# The largest width factor a point may carry (the line weight of a stroke along it, as a
# multiple of its style's width).
MAX_WIDTH_FACTOR = 100.0


class DrawingError(InbetweenerError):
    """A drawing (or a pair of drawings) breaks a rule; the message names the point and the rule."""


def point_index(i: object, n: int, *, what: str) -> int:
    """``i`` as the index of one of ``n`` points, or a DrawingError naming ``what``."""
    if isinstance(i, (bool, np.bool_)) or not isinstance(i, (int, np.integer)):
        raise DrawingError(f"{what}: expected a point index, got {i!r}")
    if not 0 <= int(i) < n:
        raise DrawingError(f"{what}: point {i} does not exist; the drawing has {n} points")
    return int(i)


class PointKind(enum.StrEnum):
    """The four kinds of point the paper's curve reader distinguished (SPEC section 1)."""

    START = "start"  # initial point: a stroke begins, the pen goes down
    SMOOTH = "smooth"  # intermediate point: the curve passes through smoothly
    CORNER = "corner"  # break point: the curve passes through but bends
    END = "end"  # terminal point: the stroke ends, the pen goes up

    @property
    def code(self) -> int:
        return _CODE_OF[self]

    @classmethod
    def parse(cls, value: object, *, where: str = "") -> PointKind:
        """Turn a loose value (a PointKind, its name or its value) into a PointKind."""
        if isinstance(value, PointKind):
            return value
        if isinstance(value, str):
            text = value.strip().lower()
            for kind in cls:
                if text == kind.value:
                    return kind
        names = ", ".join(k.value for k in cls)
        prefix = f"{where}: " if where else ""
        raise DrawingError(f"{prefix}unknown point kind {value!r}; expected one of {names}")


KINDS: tuple[PointKind, ...] = (PointKind.START, PointKind.SMOOTH, PointKind.CORNER, PointKind.END)
_CODE_OF = {kind: code for code, kind in enumerate(KINDS)}
START, SMOOTH, CORNER, END = range(4)
_CODE_OF_NAME = {kind.value: code for kind, code in _CODE_OF.items()}  # exact names, quickly


def _frozen(array: NDArray[Any]) -> NDArray[Any]:
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False, repr=False)
class Drawing:
    """An immutable series of typed points.

    ``points`` is an (n, 2) float64 array, ``codes`` the n kind codes (0 start, 1 smooth,
    2 corner, 3 end) and ``closed`` one flag per stroke. Build one with :meth:`from_rows`
    or :meth:`from_arrays`; both validate the grammar of SPEC section 1 and raise
    :class:`DrawingError` naming the first point that breaks it.

    ``widths`` (beyond the paper, optional) is the line weight along the strokes: one factor
    per point (0 … :data:`MAX_WIDTH_FACTOR`) by which the stroke's style width is multiplied
    there, e.g. from a pen's pressure; between points the weight goes linearly along the
    curve. None is a factor of one everywhere (the stroke drawn as its style says).
    """

    points: FloatArray
    codes: CodeArray
    closed: tuple[bool, ...]
    widths: FloatArray | None = None
    stroke_bounds: NDArray[np.int64] = field(init=False)

    def __post_init__(self) -> None:
        bounds = _validate(self.points, self.codes)
        if self.widths is not None:
            _check_widths(self.widths, len(self.points))
        if len(self.closed) != len(bounds):
            raise DrawingError(f"closed flags: {len(self.closed)} given for {len(bounds)} strokes")
        for s, is_closed in enumerate(self.closed):
            first, last = bounds[s]
            if is_closed and last - first + 1 < 3:
                raise DrawingError(
                    f"point {first}: closed stroke {s} has {last - first + 1} points; "
                    "a closed stroke needs at least 3"
                )
        object.__setattr__(self, "stroke_bounds", _frozen(bounds))

    # -- construction -------------------------------------------------------------------
    @classmethod
    def from_arrays(
        cls,
        points: ArrayLike,
        kinds: ArrayLike | Sequence[PointKind | str],
        *,
        closed: Iterable[int] | Sequence[bool] = (),
        widths: ArrayLike | None = None,
    ) -> Drawing:
        """Build from an (n, 2) array and n kinds (PointKind, strings, or integer codes).

        ``closed`` is either the indices of the closed strokes or one bool per stroke;
        ``widths`` the optional width factor of every point (see :class:`Drawing`).
        """
        pts = np.array(points, dtype=np.float64, copy=True)
        if pts.ndim != 2 or pts.shape[1:] != (2,):
            raise DrawingError(f"points: expected an (n, 2) array, got shape {pts.shape}")
        codes = _kind_codes(kinds, len(pts))
        bounds = _validate(pts, codes)
        flags = _closed_flags(closed, len(bounds))
        return cls(_frozen(pts), _frozen(codes), flags, _widths_array(widths, len(pts)))

    @classmethod
    def from_rows(
        cls,
        rows: Iterable[Sequence[Any]],
        *,
        closed: Iterable[int] | Sequence[bool] = (),
    ) -> Drawing:
        """Build from (x, y, kind) rows, e.g. ``[(0, 0, "start"), (1, 0, "end")]``; a row may
        end with a width factor, (x, y, kind, width) (rows without one have a factor of 1).

        >>> d = Drawing.from_rows([(0, 0, "start"), (40, 30, "smooth"), (90, 20, "end")])
        >>> d.points.tolist(), len(d.strokes)
        ([[0.0, 0.0], [40.0, 30.0], [90.0, 20.0]], 1)
        """
        xy: list[tuple[float, float]] = []
        codes: list[int] = []
        weights: list[float] = []
        weighted = False
        for i, row in enumerate(rows):
            if len(row) not in (3, 4):
                raise DrawingError(f"point {i}: expected a row (x, y, kind), got {row!r}")
            x, y, kind = row[:3]
            try:
                xy.append((float(x), float(y)))
                weights.append(float(row[3]) if len(row) == 4 else 1.0)
            except (TypeError, ValueError):
                raise DrawingError(f"point {i}: coordinates must be numbers, got {row!r}") from None
            weighted = weighted or len(row) == 4
            code = _CODE_OF_NAME.get(kind) if isinstance(kind, str) else None
            if code is None:
                code = PointKind.parse(kind, where=f"point {i}").code
            codes.append(code)
        return cls.from_arrays(
            np.array(xy, dtype=np.float64).reshape(-1, 2),
            np.array(codes, np.int8),
            closed=closed,
            widths=weights if weighted else None,
        )

    @classmethod
    def from_polylines(
        cls, parts: Sequence[ArrayLike], *, closed: Iterable[int] | Sequence[bool] = ()
    ) -> Drawing:
        """One stroke per (k, 2) polyline, all points smooth: start, smooth…, end.

        For drawings that are already dense samples of curves (analog figures, turned heads).
        """
        if not parts:
            raise DrawingError("empty drawing: no polylines given")
        arrays = [np.asarray(p, dtype=np.float64).reshape(-1, 2) for p in parts]
        codes = np.full(sum(len(a) for a in arrays), SMOOTH, dtype=np.int8)
        ends = np.cumsum([len(a) for a in arrays])
        codes[np.concatenate([[0], ends[:-1]])] = START
        codes[ends - 1] = END
        return cls.from_arrays(np.concatenate(arrays), codes, closed=closed)

    def with_points(self, points: ArrayLike) -> Drawing:
        """The same kinds and strokes at new positions (used by the interpolations and the
        figures, once a frame). The kinds and strokes were checked when this drawing was made
        and stay as they are, so only the new points are checked: their shape, and that
        they are finite."""
        pts = np.array(points, dtype=np.float64, copy=True)
        if pts.shape != self.points.shape:
            raise DrawingError(f"points: expected shape {self.points.shape}, got {pts.shape}")
        _check_finite(pts)
        new = object.__new__(Drawing)
        for name, value in (
            ("points", _frozen(pts)),
            ("codes", self.codes),
            ("closed", self.closed),
            ("widths", self.widths),
            ("stroke_bounds", self.stroke_bounds),
        ):
            object.__setattr__(new, name, value)
        return new

    def with_widths(self, widths: ArrayLike | None) -> Drawing:
        """The same points with these width factors (one per point, or None for none)."""
        new = self.with_points(self.points)
        object.__setattr__(new, "widths", _widths_array(widths, len(self.points)))
        return new

    @property
    def width_factors(self) -> FloatArray:
        """The width factor of every point (ones where the drawing carries none)."""
        if self.widths is None:
            return np.ones(len(self.points), dtype=np.float64)
        return self.widths

    # -- views --------------------------------------------------------------------------
    @property
    def kinds(self) -> tuple[PointKind, ...]:
        return tuple(KINDS[c] for c in self.codes)

    @property
    def strokes(self) -> tuple[range, ...]:
        """The index range of each stroke, in order."""
        return tuple(range(int(a), int(b) + 1) for a, b in self.stroke_bounds)

    def __len__(self) -> int:
        return len(self.points)

    def rows(self) -> list[tuple[float, float, str]]:
        return [
            (float(x), float(y), KINDS[c].value)
            for (x, y), c in zip(self.points, self.codes, strict=True)
        ]

    def same_structure(self, other: Drawing) -> bool:
        return bool(
            len(self) == len(other)
            and np.array_equal(self.codes, other.codes)
            and self.closed == other.closed
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Drawing):
            return NotImplemented
        return (
            self.same_structure(other)
            and bool(np.array_equal(self.points, other.points))
            and (
                self.widths is other.widths
                or bool(np.array_equal(self.width_factors, other.width_factors))
            )
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"Drawing({len(self)} points, {len(self.stroke_bounds)} strokes)"


def _widths_array(widths: ArrayLike | None, n: int) -> FloatArray | None:
    if widths is None:
        return None
    out = np.array(widths, dtype=np.float64, copy=True)
    _check_widths(out, n)
    return _frozen(out)


def _check_widths(widths: FloatArray, n: int) -> None:
    if widths.shape != (n,):
        raise DrawingError(f"widths: {widths.size} width factors given for {n} points")
    bad = np.flatnonzero(~(np.isfinite(widths) & (widths >= 0) & (widths <= MAX_WIDTH_FACTOR)))
    if len(bad):
        i = int(bad[0])
        raise DrawingError(
            f"point {i}: width factor {float(widths[i])!r} is not a number in "
            f"0 … {MAX_WIDTH_FACTOR:g}"
        )


def _kind_codes(kinds: ArrayLike | Sequence[PointKind | str], n: int) -> CodeArray:
    if isinstance(kinds, np.ndarray) and np.issubdtype(kinds.dtype, np.integer):
        # Codes already (figures and turned heads build their drawings so): checked at once.
        if kinds.shape != (n,):
            raise DrawingError(f"kinds: {kinds.size} kinds given for {n} points")
        bad = np.flatnonzero((kinds < 0) | (kinds > 3))
        if len(bad):
            raise DrawingError(f"point {bad[0]}: kind code {kinds[bad[0]]} is not 0..3")
        return kinds.astype(np.int8)
    seq: list[Any] = kinds.tolist() if isinstance(kinds, np.ndarray) else list(kinds)  # type: ignore[arg-type]
    if len(seq) != n:
        raise DrawingError(f"kinds: {len(seq)} kinds given for {n} points")
    codes = np.empty(n, dtype=np.int8)
    for i, k in enumerate(seq):
        if isinstance(k, (int, np.integer)) and not isinstance(k, bool):
            if not 0 <= int(k) <= 3:
                raise DrawingError(f"point {i}: kind code {k} is not 0..3")
            codes[i] = int(k)
        else:
            codes[i] = PointKind.parse(k, where=f"point {i}").code
    return codes


def _closed_flags(closed: Iterable[int] | Sequence[bool], n_strokes: int) -> tuple[bool, ...]:
    items = list(closed)
    if items and all(isinstance(v, (bool, np.bool_)) for v in items):
        if len(items) != n_strokes:
            raise DrawingError(f"closed: {len(items)} flags given for {n_strokes} strokes")
        return tuple(bool(v) for v in items)
    flags = [False] * n_strokes
    for v in items:
        s = int(v)
        if not 0 <= s < n_strokes:
            raise DrawingError(f"closed: stroke {s} does not exist; the drawing has {n_strokes}")
        flags[s] = True
    return tuple(flags)


def _validate(points: FloatArray, codes: CodeArray) -> NDArray[np.int64]:
    """Check SPEC section 1's grammar; return the (k, 2) first/last index of each stroke."""
    n = len(points)
    if n == 0:
        raise DrawingError("empty drawing: at least one stroke of two points is needed")
    if points.shape != (n, 2) or codes.shape != (n,):
        raise DrawingError(f"points {points.shape} and kinds {codes.shape} do not match")
    _check_finite(points)
    is_start = codes == START
    is_end = codes == END
    markers = np.flatnonzero(is_start | is_end)
    starts = np.flatnonzero(is_start)
    ends = np.flatnonzero(is_end)
    ok = (
        len(markers) % 2 == 0
        and len(starts) == len(ends)
        and bool(np.all(codes[markers[0::2]] == START))
        and bool(np.all(codes[markers[1::2]] == END))
    )
    if ok:
        bounds = np.stack([starts, ends], axis=1).astype(np.int64)
        inside = np.zeros(n + 1, dtype=np.int64)
        np.add.at(inside, starts, 1)
        np.add.at(inside, ends + 1, -1)
        ok = bool(np.all(np.cumsum(inside)[:n] == 1))
        if ok:
            return bounds
    _raise_first_grammar_error(codes)
    raise AssertionError("unreachable")  # pragma: no cover


def _check_finite(points: FloatArray) -> None:
    if not np.isfinite(points).all():
        finite = np.isfinite(points).all(axis=1)
        i = int(np.argmin(finite))
        raise DrawingError(f"point {i}: coordinates must be finite, got {points[i].tolist()}")


def _raise_first_grammar_error(codes: CodeArray) -> None:
    open_at: int | None = None
    last_end: int | None = None
    for i, c in enumerate(codes.tolist()):
        name = KINDS[c].value
        if c == START:
            if open_at is not None:
                if i == open_at + 1:
                    raise DrawingError(
                        f"point {i}: 'start' right after the 'start' at point {open_at}: "
                        f"the stroke begun at point {open_at} has only one point "
                        "(a stroke needs at least two, ending with 'end')"
                    )
                raise DrawingError(
                    f"point {i}: 'start' while the stroke begun at point {open_at} is still "
                    "open; end it with an 'end' point first"
                )
            open_at = i
        elif open_at is None:
            after = (
                f"the stroke before ended at point {last_end}"
                if last_end is not None
                else "no stroke has begun yet"
            )
            raise DrawingError(
                f"point {i}: '{name}' outside any stroke ({after}); strokes begin with 'start'"
            )
        elif c == END:
            open_at, last_end = None, i
    if open_at is not None:
        if open_at == len(codes) - 1:
            raise DrawingError(
                f"point {open_at}: the stroke begun here has only one point "
                "(a stroke needs at least two, ending with 'end')"
            )
        raise DrawingError(
            f"point {len(codes) - 1}: the drawing ends inside the stroke begun at point "
            f"{open_at}; its last point must be 'end'"
        )
