"""Making two keys correspond point by point (SPEC section 4, "one-to-one by index").

Type I needs S_i and e_i for the same i. When two keys were drawn with different numbers
of points, :func:`align` resamples them stroke by stroke along arc length, keeping every
corner, stroke end, the points named in ``keep`` and the named correspondences ``pairs``
(representative points) as anchors that correspond one to one. With ``auto`` it first finds
which strokes correspond (:mod:`inbetweener.core.correspond`): keys drawn separately, with
strokes in another order, loops started elsewhere or running the other way. It is an
explicit step: the user sees the new drawings and where every original point went.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from .._types import FloatArray, IntArray
from ..limits import MAX_ALIGN_AUTO_STROKES
from .drawing import CORNER, END, SMOOTH, START, Drawing, DrawingError, point_index
from .smooth import smooth

__all__ = ["Alignment", "align"]


@dataclass(frozen=True, eq=False)
class Alignment:
    """The two resampled keys, and where each original point went (-1: not kept).

    ``start_index[i]`` is the new index of point i of the first drawing, ``end_index[i]``
    that of point i of the second, both in each input's own numbering. The first drawing's
    strokes keep their order; the second's follow them: stroke s of the result comes from
    stroke ``end_strokes[s]`` of the second drawing, run backwards if ``end_reversed[s]``
    (without ``auto``, stroke s and not reversed). With ``auto``, ``turn`` and ``scale``
    are those of the similarity found from the first key to the second (degrees, and a
    ratio), and ``rivals`` the other turns that fit nearly as well (a symmetric figure),
    each with its cost; an animator who meant one of them passes it as ``turn=``.
    """

    start: Drawing
    end: Drawing
    start_index: IntArray
    end_index: IntArray
    end_strokes: tuple[int, ...] = ()
    end_reversed: tuple[bool, ...] = ()
    turn: float | None = None
    scale: float | None = None
    rivals: tuple[tuple[float, float], ...] = ()


def _anchors(d: Drawing, s: int, stroke: range, keep: set[int]) -> list[int]:
    """Stroke ``s``'s anchors: its ends, its corners and the points in ``keep``.

    A loop's end point is no anchor (the loop is cut at its start only), unless it repeats
    the start point (a loop with a corner at its start), which it then must keep doing.
    """
    last = stroke[-1]
    if d.closed[s] and not np.array_equal(d.points[last], d.points[stroke.start]):
        last = stroke.start
    inner = np.flatnonzero(d.codes[stroke.start : stroke.stop] == CORNER) + stroke.start
    ends = {stroke.start, last}
    return sorted(ends | {int(i) for i in inner} | {i for i in keep if i in stroke})


def _section_points(d: Drawing, stroke: range, lo: int, hi: int | None) -> FloatArray:
    """The drawing's own points from anchor ``lo`` to ``hi`` (None: round to the start)."""
    if hi is not None:
        return d.points[lo : hi + 1].copy()
    return np.concatenate([d.points[lo : stroke.stop], d.points[stroke.start : stroke.start + 1]])


def _resample(line: FloatArray, count: int) -> FloatArray:
    """``count`` points evenly spaced by arc length along ``line`` (ends included)."""
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(line, axis=0).T))])
    if arc[-1] == 0:
        return np.repeat(line[:1], count, axis=0)
    s = np.linspace(0.0, arc[-1], count)
    return np.stack([np.interp(s, arc, line[:, 0]), np.interp(s, arc, line[:, 1])], axis=1)


def _section_factors(
    d: Drawing, stroke: range, lo: int, hi: int | None, line: FloatArray, count: int, same: bool
) -> FloatArray:
    """The width factors of a section's ``count`` new points: the drawing's own where the
    section keeps its points, else its own points' factors interpolated by arc length along
    the section's curve ``line`` (evenly resampled, as :func:`_resample`), between where the
    curve passes them."""
    f = d.width_factors
    own = np.arange(lo, hi + 1) if hi is not None else np.r_[lo : stroke.stop, stroke.start]
    if same:
        return f[own].copy()
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(line, axis=0).T))])
    at = [0]
    for i in own[1:]:
        at.append(_find_from(line, at[-1], d.points[i]))
    return np.interp(np.linspace(0.0, arc[-1], count), arc[at], f[own])


def _section_lines(d: Drawing, s: int, line: FloatArray, anchors: list[int]) -> list[FloatArray]:
    """The smoothed curve ``line`` of stroke ``s`` cut at its anchors (closing part appended
    if closed)."""
    # Each anchor is looked for after the one before: a loop that repeats its start point
    # as its end has that point twice on its line.
    at: list[int] = []
    for i in anchors:
        at.append(_find_from(line, at[-1] + 1 if at else 0, d.points[i]))
    cuts = [*at, len(line) - 1] if d.closed[s] else at
    return [line[a : b + 1] for a, b in itertools.pairwise(cuts)]


def _find_from(line: FloatArray, after: int, point: FloatArray) -> int:
    """The first row of ``line`` from ``after`` on equal to ``point``, looked for in windows
    that double, so that finding every anchor of a long stroke costs its length, not its
    length times the anchors."""
    size = 64
    while True:
        hit = np.flatnonzero((line[after : after + size] == point).all(axis=1))
        if hit.size:
            return after + int(hit[0])
        if after + size >= len(line):
            raise ValueError("an anchor is not on its stroke's curve")  # pragma: no cover
        after += size
        size *= 2


def _stroke_of(d: Drawing, i: int) -> int:
    return int(np.searchsorted(d.stroke_bounds[:, 1], i))


def _check_pairs(a: Drawing, b: Drawing, pairs: list[tuple[int, int]]) -> None:
    """Pairs must join corresponding strokes, in the same order along them."""
    for k, (ia, ib) in enumerate(pairs):
        sa, sb = _stroke_of(a, ia), _stroke_of(b, ib)
        if sa != sb:
            raise DrawingError(
                f"pairs[{k}]: point {ia} is in stroke {sa} of the first drawing but its pair, "
                f"point {ib}, is in stroke {sb} of the second"
            )


def align(
    a: Drawing,
    b: Drawing,
    *,
    keep: Iterable[int] = (),
    pairs: Iterable[tuple[int, int]] = (),
    auto: bool = False,
    tolerance: float = 0.05,
    turn: float | None = None,
) -> Alignment:
    """Resample ``a`` and ``b`` so that they correspond point by point.

    Each stroke is cut at its anchors: its ends, its corners, the ``keep`` indices (in both
    drawings' own numbering) and the named correspondences ``pairs`` — (i_a, i_b) with i_a a
    point of ``a`` and i_b one of ``b``, each in its own drawing's numbering — which both
    land on the same new index. The k-th section of ``a`` is matched with the k-th section of
    ``b``, and both get the larger of their point counts, evenly spaced along the smoothed
    curve; sections with equal counts already correspond and keep their points, so aligning
    two keys that correspond changes neither (with ``auto``, keys drawn separately, only
    when their points are spaced alike along the section, within 2% of its length: two fits
    of one curve made separately agree in count by chance). The strokes and their anchors
    must match in number.

    With ``auto``, the strokes of ``b`` are first paired with those of ``a`` up to a
    similarity (a turned, moved or scaled key still pairs right), reordered, reversed and
    (loops) restarted to match (see :mod:`inbetweener.core.correspond`); ``keep`` and
    ``pairs`` stay in the original numbering, and the result says where each stroke went.
    Different stroke counts raise a DrawingError naming the strokes left unmatched. A
    symmetric figure (a star, a flower) fits itself turned several ways about equally well:
    of those, the smallest turn is taken, or the one nearest ``turn`` (degrees, from ``a``
    to ``b``; it implies ``auto``); the result says which, and the others.
    """
    auto = auto or turn is not None
    if auto:
        _check_auto_size(a, b)
    keep_list = [point_index(k, min(len(a), len(b)), what="keep") for k in keep]
    pair_list = [
        (
            point_index(ia, len(a), what=f"pairs[{k}] (first drawing)"),
            point_index(ib, len(b), what=f"pairs[{k}] (second drawing)"),
        )
        for k, (ia, ib) in enumerate(pairs)
    ]
    n_b = len(b)
    origin = np.arange(n_b)
    strokes = tuple(range(len(b.strokes)))
    reversed_ = (False,) * len(b.strokes)
    keep_b = list(keep_list)
    if auto:
        from .correspond import match_strokes, reorder

        match = match_strokes(a, b, tolerance=tolerance, turn=turn)
        b_drawn = b
        b, origin = reorder(b, match, a)
        # A loop of b restarted to match a loop of a with a corner at its start repeats its
        # start whatever it was: whether that start was a corner as b was drawn.
        drawn_strokes = b_drawn.strokes
        b_corner_start = [
            b.closed[s] and _drawn_corner(b_drawn, int(origin[r.start]), drawn_strokes)
            for s, r in enumerate(b.strokes)
        ]
        strokes, reversed_ = match.partner, match.reverse
        first_at = {int(o): j for j, o in reversed(list(enumerate(origin.tolist()))) if o >= 0}
        keep_b = [first_at[k] for k in keep_list]
        pair_list = [(ia, first_at[ib]) for ia, ib in pair_list]
    _check_pairs(a, b, pair_list)
    keep_a = list(keep_list)
    a_at = np.arange(len(a), dtype=np.int64)  # each point of a: its index in the a aligned
    if auto:
        a, b, a_at, b_at = _reconcile_corners(
            a,
            b,
            {*keep_list, *(i for i, _ in pair_list)},
            {*keep_b, *(j for _, j in pair_list)},
            b_corner_start,
        )
        # A dropped repeated end maps onto its loop's start: the first point at each new
        # index is the one kept.
        origin = origin[np.unique(b_at, return_index=True)[1]]
        keep_a = [int(a_at[i]) for i in keep_list]
        keep_b = [int(b_at[j]) for j in keep_b]
        pair_list = [(int(a_at[i]), int(b_at[j])) for i, j in pair_list]
    al = _align_by_index(
        a,
        b,
        keep_a=set(keep_a) | {ia for ia, _ in pair_list},
        keep_b=set(keep_b) | {ib for _, ib in pair_list},
        tolerance=tolerance,
        separate=auto,
    )
    for k, (ia, ib) in enumerate(pair_list):
        if al.start_index[ia] != al.end_index[ib]:
            raise DrawingError(
                f"pairs[{k}]: point {ia} of the first drawing and its pair in the second come "
                "in a different order along their stroke than the other anchors (ends, "
                "corners, kept and paired points); pairs must keep the order of the strokes"
            )
    end_index = np.full(n_b, -1, dtype=np.int64)
    for j in range(len(origin) - 1, -1, -1):  # the first copy of a repeated point wins
        if al.end_index[j] >= 0 and origin[j] >= 0:
            end_index[origin[j]] = al.end_index[j]
    start_index = al.start_index[a_at]
    if not auto:
        return Alignment(al.start, al.end, start_index, end_index, strokes, reversed_)
    return Alignment(
        al.start,
        al.end,
        start_index,
        end_index,
        strokes,
        reversed_,
        match.turn,
        match.scale,
        match.rivals,
    )


def _check_auto_size(a: Drawing, b: Drawing) -> None:
    """Refuse, before any work, keys with more strokes than matching them can take."""
    more = max(len(a.strokes), len(b.strokes))
    if more > MAX_ALIGN_AUTO_STROKES:
        raise DrawingError(
            f"auto: matching strokes measures every stroke of one key against every stroke "
            f"of the other, and the keys have {len(a.strokes):,} and {len(b.strokes):,}; at "
            f"most {MAX_ALIGN_AUTO_STROKES} each. Draw the keys with strokes in the same "
            "order and align them without auto (which takes any number), or split them"
        )


def _arc_fractions(d: Drawing, s: int, stroke: range) -> FloatArray:
    """How far along stroke ``s`` each point is (by the polygon of its points), 0 to 1."""
    pts = d.points[stroke.start : stroke.stop]
    if d.closed[s]:
        pts = np.concatenate([pts, pts[:1]])
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
    return arc[: len(stroke)] / arc[-1] if arc[-1] > 0 else np.linspace(0, 1, len(stroke))


def _pair_in_order(pa: FloatArray, pb: FloatArray) -> list[tuple[int, int]]:
    """The order-keeping pairing of min(len) items of ``pa`` with ``pb`` whose positions
    differ least in total (dynamic programming; corners are few)."""
    m, n = len(pa), len(pb)
    if m > n:
        return [(i, j) for j, i in _pair_in_order(pb, pa)]
    inf = float("inf")
    cost = np.full((m + 1, n + 1), inf)
    cost[0, :] = 0.0
    for i in range(1, m + 1):
        for j in range(i, n + 1):
            cost[i, j] = min(cost[i, j - 1], cost[i - 1, j - 1] + abs(pa[i - 1] - pb[j - 1]))
    out, i, j = [], m, n
    while i > 0:
        if cost[i, j] == cost[i, j - 1] and j > i:
            j -= 1
        else:
            out.append((i - 1, j - 1))
            i, j = i - 1, j - 1
    return out[::-1]


def _drop_repeated_start(d: Drawing, loops: list[int]) -> tuple[Drawing, IntArray]:
    """``d`` without the repeated end point of the given loops (their start turns smooth),
    and for each point of ``d`` its index in the result (a dropped end: its loop's start)."""
    keep = np.ones(len(d), dtype=bool)
    codes = d.codes.copy()
    strokes = d.strokes
    for s in loops:
        r = strokes[s]
        keep[r[-1]] = False
        codes[r[-2]] = END
    new_at = np.cumsum(keep) - 1
    for s in loops:
        r = strokes[s]
        new_at[r[-1]] = new_at[r.start]
    widths = None if d.widths is None else d.widths[keep]
    out = Drawing.from_arrays(d.points[keep], codes[keep], closed=d.closed, widths=widths)
    return out, new_at.astype(np.int64)


def _drawn_corner(d: Drawing, i: int, strokes: tuple[range, ...]) -> bool:
    """Whether point ``i`` of ``d`` (-1: a point added on a curve) is a corner as drawn: a
    corner, or the start (or repeated end) of a loop that repeats its start."""
    if i < 0:
        return False
    if d.codes[i] == CORNER:
        return True
    s = _stroke_of(d, i)
    r = strokes[s]
    return bool(d.closed[s]) and i in (r.start, r[-1]) and _repeats_start(d, r)


def _reconcile_corners(
    a: Drawing,
    b: Drawing,
    keep_a: set[int],
    keep_b: set[int],
    b_corner_start: list[bool] | None = None,
) -> tuple[Drawing, Drawing, IntArray, IntArray]:
    """Keys drawn separately rarely break at the same number of places: where a stroke has
    more corners in one key than in the other, each corner of the fewer is paired with the
    corner of the more that lies nearest along the stroke (in order), and the corners left
    over become smooth points (ours: a corner drawn in one key only cannot correspond).

    A loop's start corresponds to its partner's (the loops were restarted to match): unless
    both were drawn with a corner there (``b_corner_start``: whether each loop of ``b`` was;
    default, whether it repeats its start), a loop that repeats its start as its end is
    made smooth at its start, its repeated end dropped. Returns the two drawings and, for
    each point of ``a`` and of ``b``, its index in the new one.
    """
    codes_a, codes_b = a.codes.copy(), b.codes.copy()
    for s, (ra, rb) in enumerate(zip(a.strokes, b.strokes, strict=False)):
        ca = [i for i in ra if a.codes[i] == CORNER and i not in keep_a]
        cb = [i for i in rb if b.codes[i] == CORNER and i not in keep_b]
        if len(ca) == len(cb):
            continue
        fa, fb = _arc_fractions(a, s, ra), _arc_fractions(b, s, rb)
        # Index arrays in the stroke's own numbering (an empty list must stay integer).
        at_a = np.array(ca, dtype=np.int64) - ra.start
        at_b = np.array(cb, dtype=np.int64) - rb.start
        pairs = _pair_in_order(fa[at_a], fb[at_b])
        used_a, used_b = {ca[i] for i, _ in pairs}, {cb[j] for _, j in pairs}
        for i in ca:
            if i not in used_a:
                codes_a[i] = SMOOTH
        for j in cb:
            if j not in used_b:
                codes_b[j] = SMOOTH
    same_a, same_b = np.arange(len(a), dtype=np.int64), np.arange(len(b), dtype=np.int64)
    if not (np.array_equal(codes_a, a.codes) and np.array_equal(codes_b, b.codes)):
        a = Drawing.from_arrays(a.points, codes_a, closed=a.closed, widths=a.widths)
        b = Drawing.from_arrays(b.points, codes_b, closed=b.closed, widths=b.widths)
    drop_a: list[int] = []
    drop_b: list[int] = []
    for s, (ra, rb) in enumerate(zip(a.strokes, b.strokes, strict=False)):
        if not (a.closed[s] and b.closed[s]):
            continue
        rep_a, rep_b = _repeats_start(a, ra), _repeats_start(b, rb)
        drawn_b = b_corner_start[s] if b_corner_start is not None else rep_b
        if rep_a and drawn_b:
            continue  # a corner at the start of both
        if rep_a:
            drop_a.append(s)
        if rep_b:
            drop_b.append(s)
    if drop_a:
        a, same_a = _drop_repeated_start(a, drop_a)
    if drop_b:
        b, same_b = _drop_repeated_start(b, drop_b)
    return a, b, same_a, same_b


def _repeats_start(d: Drawing, r: range) -> bool:
    """A loop whose end repeats its start (a corner at its start; three points at least)."""
    return len(r) >= 3 and bool(np.array_equal(d.points[r.start], d.points[r[-1]]))


# Sections of keys drawn separately keep their points when their points' spacing along
# the section (chord lengths, as shares of the whole) agrees within this.
_SPACING_AGREES = 0.02


def _spaced_alike(pa: FloatArray, pb: FloatArray) -> bool:
    """Whether two sections' points (the same count) sit at the same shares of their
    lengths: a key and its turned, scaled or moved copy do; two fits made separately of
    one curve (``import --scene``'s keys) mostly do not, though their counts agree."""
    fa, fb = (np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(p, axis=0).T))]) for p in (pa, pb))
    if fa[-1] == 0 or fb[-1] == 0:
        return True
    return bool(np.abs(fa / fa[-1] - fb / fb[-1]).max() <= _SPACING_AGREES)


def _align_by_index(
    a: Drawing,
    b: Drawing,
    *,
    keep_a: set[int],
    keep_b: set[int],
    tolerance: float,
    separate: bool = False,
) -> Alignment:
    """:func:`align` for strokes that already correspond by index; ``separate``: keys
    drawn separately, whose sections of equal counts keep their points only when they are
    spaced alike."""
    if len(a.strokes) != len(b.strokes):
        raise DrawingError(
            f"cannot align: the first drawing has {len(a.strokes)} strokes, "
            f"the second {len(b.strokes)}"
        )
    pts_a: list[FloatArray] = []
    pts_b: list[FloatArray] = []
    weighted = a.widths is not None or b.widths is not None  # line weights carried along
    wid_a: list[FloatArray] = []
    wid_b: list[FloatArray] = []
    codes: list[int] = []
    idx_a = np.full(len(a), -1, dtype=np.int64)
    idx_b = np.full(len(b), -1, dtype=np.int64)
    # Each drawing is smoothed once, all its strokes together (a stroke's curve depends on
    # that stroke alone), so the work grows with the points, not their square.
    lines_a, lines_b = smooth(a, tolerance=tolerance), smooth(b, tolerance=tolerance)
    for s, (ra, rb) in enumerate(zip(a.strokes, b.strokes, strict=True)):
        if a.closed[s] != b.closed[s]:
            raise DrawingError(f"cannot align: stroke {s} is closed in one drawing only")
        anc_a, anc_b = _anchors(a, s, ra, keep_a), _anchors(b, s, rb, keep_b)
        if len(anc_a) != len(anc_b):
            raise DrawingError(
                f"cannot align stroke {s}: it has {len(anc_a)} anchors (ends, corners, kept "
                f"and paired points) in the first drawing and {len(anc_b)} in the second"
            )
        sec_a = _section_lines(a, s, lines_a[s], anc_a)
        sec_b = _section_lines(b, s, lines_b[s], anc_b)
        pos_a = np.asarray(anc_a, dtype=np.int64) - ra.start
        pos_b = np.asarray(anc_b, dtype=np.int64) - rb.start
        offset = len(codes)
        n_out = 0
        for k, (la, lb) in enumerate(zip(sec_a, sec_b, strict=True)):
            inner = k < len(anc_a) - 1
            if inner:
                na = int(pos_a[k + 1] - pos_a[k]) + 1
                nb = int(pos_b[k + 1] - pos_b[k]) + 1
            else:  # closing section of a closed stroke: back to the start, exclusive
                na, nb = len(ra) - int(pos_a[k]) + 1, len(rb) - int(pos_b[k]) + 1
            count = max(na, nb)
            hi_a = anc_a[k + 1] if inner else None
            hi_b = anc_b[k + 1] if inner else None
            own_a = _section_points(a, ra, anc_a[k], hi_a)
            own_b = _section_points(b, rb, anc_b[k], hi_b)
            # sections that already correspond keep their points
            same = na == nb and (not separate or _spaced_alike(own_a, own_b))
            ra_pts = own_a if same else _resample(la, count)
            rb_pts = own_b if same else _resample(lb, count)
            # Anchors land exactly on the original points.
            ra_pts[0], rb_pts[0] = a.points[anc_a[k]], b.points[anc_b[k]]
            idx_a[anc_a[k]] = offset + n_out
            idx_b[anc_b[k]] = offset + n_out
            if same:  # kept points keep their indices too
                idx_a[anc_a[k] : anc_a[k] + count - 1] = offset + n_out + np.arange(count - 1)
                idx_b[anc_b[k] : anc_b[k] + count - 1] = offset + n_out + np.arange(count - 1)
            pts_a.append(ra_pts[:-1])
            pts_b.append(rb_pts[:-1])
            if weighted:
                fa = _section_factors(a, ra, anc_a[k], hi_a, la, count, same)
                fb = _section_factors(b, rb, anc_b[k], hi_b, lb, count, same)
                wid_a.append(fa[:-1])
                wid_b.append(fb[:-1])
            # Inner points of a section are smooth: corners are anchors.
            kinds = [CORNER if a.codes[anc_a[k]] == CORNER else SMOOTH] + [SMOOTH] * (count - 2)
            codes.extend(kinds)
            n_out += count - 1
        if not a.closed[s]:
            pts_a.append(a.points[anc_a[-1]][None, :])
            pts_b.append(b.points[anc_b[-1]][None, :])
            if weighted:
                wid_a.append(a.width_factors[anc_a[-1] : anc_a[-1] + 1])
                wid_b.append(b.width_factors[anc_b[-1] : anc_b[-1] + 1])
            idx_a[anc_a[-1]] = offset + n_out
            idx_b[anc_b[-1]] = offset + n_out
            codes.append(END)
        else:
            codes[-1] = END
        codes[offset] = START
    closed = [s for s in range(len(a.strokes)) if a.closed[s]]
    start = Drawing.from_arrays(
        np.concatenate(pts_a),
        np.array(codes, np.int8),
        closed=closed,
        widths=np.concatenate(wid_a) if weighted else None,
    )
    end = Drawing.from_arrays(
        np.concatenate(pts_b),
        np.array(codes, np.int8),
        closed=closed,
        widths=np.concatenate(wid_b) if weighted else None,
    )
    return Alignment(start, end, idx_a, idx_b)
