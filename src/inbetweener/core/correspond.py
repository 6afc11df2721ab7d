"""Finding which strokes of two keys correspond (beyond the paper; SPEC section 4 assumes it).

Two keys drawn separately rarely correspond by index: strokes come in another order, a
closed stroke starts elsewhere or runs the other way, an open one is drawn from its other
end. :func:`match_strokes` finds a similarity T (z ↦ w·z + t, complex) carrying the second
key onto the first and an assignment of strokes minimising

    cost(p, q) = mean_k |P_p(k) − T(Q_q(k))|

over each stroke's M points evenly spaced along its smoothed curve, taken in the best of the
admissible orders (open: forwards or reversed; closed: any cyclic shift, either direction).
T is searched over a ring of rotations (each key first normalised by its centroid and size,
so translation and scale do not matter) and refined by least squares on the matched points,
as in the iterative closest point method; the assignment is scipy's
``linear_sum_assignment``. :func:`reorder` then rewrites the second key so that its
strokes follow the first's, each started and directed like its partner.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .._types import ComplexArray, FloatArray, IntArray
from .drawing import CORNER, END, SMOOTH, START, Drawing, DrawingError
from .smooth import smooth

__all__ = ["StrokeMatch", "match_strokes", "reorder"]


_SEARCH_POINTS = 16
_FINE_POINTS = 48
_ROTATIONS = 72
_FINE_SEARCH_PAIRS = 64
_REFINE = 4
_CANDIDATES = 5
# Besides the best few rotations of the ring, its local minima (a figure with a symmetry of
# turns has one per turn that maps it onto itself), up to this many, are refined too.
_RIVALS = 12
# Refined turns whose total cost is within this share of the best are equally good fits
# (a symmetric figure, bent a little or redrawn with other points): the one nearest the
# preferred turn wins (default: the smallest turn).
NEAR_FIT = 0.2
# ... or within this share of the key's size per stroke (keys that are exact copies fit
# with costs near 0, the rival turns' a little above it until refined to the end).
NEAR_SIZE = 0.01
_CLOSEST = 6
# A stroke paired with one of the other kind (open with closed) costs this many sizes.
_MISMATCH = 1e3
# The most points one step of the open strokes' costs holds at once (16 bytes each).
_CHUNK = 1 << 21


@dataclass(frozen=True)
class StrokeMatch:
    """For each stroke s of the first key: its partner ``partner[s]`` in the second, whether
    that one runs the other way, and (closed strokes) where the partner must start: the
    point of its smoothed curve closest to the first key's start under ``similarity``
    (w, t; T(z) = w·z + t carries the second key onto the first). That is the point
    ``start[s]`` itself when ``insert[s]`` is None, else the position ``insert[s]`` on the
    curve just after point ``start[s]`` (in the second key's own order)."""

    partner: tuple[int, ...]
    reverse: tuple[bool, ...]
    start: tuple[int, ...]
    similarity: tuple[complex, complex]
    cost: float
    insert: tuple[tuple[float, float] | None, ...] = ()
    # The other turns (degrees, key 1 to key 2) that fit nearly as well, with their costs.
    rivals: tuple[tuple[float, float], ...] = ()

    @property
    def turn(self) -> float:
        """The turn from the first key to the second, in degrees (-180, 180]: the angle of
        the similarity carrying the first onto the second, the inverse of ``similarity``."""
        return _turn_of(self.similarity[0])

    @property
    def scale(self) -> float:
        """The scale from the first key to the second."""
        w = abs(self.similarity[0])
        return 1.0 / w if w > 0 else 1.0


def _turn_of(w: complex) -> float:
    """The turn (degrees, first key to second) of w, which carries the second onto the first."""
    deg = -float(np.degrees(np.angle(w)))
    return 180.0 if deg <= -180.0 else deg


def _turn_gap(x: float, y: float) -> float:
    """The angle between two turns, in degrees (0..180)."""
    return abs((x - y + 180.0) % 360.0 - 180.0)


def _profiles(d: Drawing, m: int, tol: float) -> ComplexArray:
    """(strokes, m) points evenly spaced by arc length along each smoothed stroke (a closed
    stroke's last one short of its start, so that cyclic shifts are meaningful)."""
    out = np.empty((len(d.strokes), m), dtype=np.complex128)
    for s, line in enumerate(smooth(d, tolerance=tol)):
        z = line[:, 0] + 1j * line[:, 1]
        arc = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(z)))])
        closed = d.closed[s]
        at = np.linspace(0.0, arc[-1], m + 1 if closed else m)[:m]
        out[s] = np.interp(at, arc, z.real) + 1j * np.interp(at, arc, z.imag)
    return out


def _costs(
    pa: ComplexArray, pb: ComplexArray, ca: NDArray[np.bool_], cb: NDArray[np.bool_]
) -> tuple[FloatArray, IntArray]:
    """cost[p, q] and the best order code of q for p: 0..m-1 forward shift, m..2m-1 reversed
    shift (open strokes: shift 0 only, so only those two orders are measured)."""
    m = pa.shape[1]
    diff = np.full((len(pa), len(pb), 2 * m), np.inf)
    open_q, closed_q = np.flatnonzero(~cb), np.flatnonzero(cb)
    if open_q.size:
        fwd, rev = pb[open_q], pb[open_q, ::-1]
        rows = max(1, _CHUNK // (len(open_q) * m))  # rows of a at a time: memory stays small
        for lo in range(0, len(pa), rows):
            block = pa[lo : lo + rows, None, :]
            diff[lo : lo + rows, open_q, 0] = np.abs(block - fwd[None]).mean(axis=2)
            diff[lo : lo + rows, open_q, m] = np.abs(block - rev[None]).mean(axis=2)
    if closed_q.size:
        idx = (np.arange(m)[None, :] + np.arange(m)[:, None]) % m  # (shift, k)
        loops = pb[closed_q]
        # (q, 2m, k): every admissible order of every loop of b
        orders = np.concatenate([loops[:, idx], loops[:, ::-1][:, idx]], axis=1)
        for p, row in enumerate(pa):
            diff[p, closed_q, :] = np.abs(orders - row[None, None, :]).mean(axis=2)
    best = np.argmin(diff, axis=2)
    cost = np.take_along_axis(diff, best[..., None], axis=2)[..., 0]
    cost = np.where(ca[:, None] == cb[None, :], cost, cost + _MISMATCH)
    return cost, best


def _fit_similarity(src: ComplexArray, dst: ComplexArray) -> tuple[complex, complex]:
    """Least-squares w, t with w·src + t ≈ dst (complex Procrustes, no reflection)."""
    ms, md = src.mean(), dst.mean()
    s0, d0 = src - ms, dst - md
    den = float(np.vdot(s0, s0).real)
    w = complex(np.vdot(s0, d0) / den) if den > 0 else 1.0 + 0j
    return w, complex(md - w * ms)


def _ordered(pb: ComplexArray, code: IntArray, m: int) -> ComplexArray:
    shift, rev = code % m, code >= m
    base = np.where(rev[:, None], pb[:, ::-1], pb)
    idx = (np.arange(m)[None, :] + shift[:, None]) % m
    out: ComplexArray = np.take_along_axis(base, idx, axis=1)
    return out


def match_strokes(
    a: Drawing, b: Drawing, *, tolerance: float = 0.05, turn: float | None = None
) -> StrokeMatch:
    """Pair the strokes of ``b`` with those of ``a`` up to a similarity (module docstring).

    A figure with a symmetry of turns (a star, a flower) fits itself turned several ways
    about equally well. Among the refined turns whose cost is within ``NEAR_FIT`` of the
    best, the one nearest ``turn`` (degrees, first key to second; default 0: the smallest
    turn) is taken; the others are listed in ``rivals``. Raises DrawingError, naming the
    strokes left over, when the counts differ.
    """
    from scipy.optimize import linear_sum_assignment

    na, nb = len(a.strokes), len(b.strokes)
    ca, cb = np.array(a.closed), np.array(b.closed)
    pa_f, pb_f = _profiles(a, _FINE_POINTS, tolerance), _profiles(b, _FINE_POINTS, tolerance)
    # Coarse profiles: every k-th fine point, symmetric under reversal (both ends kept). A
    # loop's two starts lie anywhere along it: with few strokes the search takes the fine
    # profiles, whose shifts are fine enough that the true turn always costs least.
    if na * nb <= _FINE_SEARCH_PAIRS:
        pa_s, pb_s = pa_f, pb_f
    else:
        pick = np.rint(np.linspace(0, _FINE_POINTS - 1, _SEARCH_POINTS)).astype(np.int64)
        pa_s, pb_s = pa_f[:, pick], pb_f[:, pick]
    # Normalise each key by its own centroid and size; then try a ring of rotations.
    ma, mb = pa_f.mean(), pb_f.mean()
    sa = float(np.sqrt(np.mean(np.abs(pa_f - ma) ** 2))) or 1.0
    sb = float(np.sqrt(np.mean(np.abs(pb_f - mb) ** 2))) or 1.0
    curves_a = [line[:, 0] + 1j * line[:, 1] for line in smooth(a, tolerance=tolerance)]
    curves_b = [line[:, 0] + 1j * line[:, 1] for line in smooth(b, tolerance=tolerance)]
    coarse: list[tuple[float, complex, complex]] = []
    for k in range(_ROTATIONS):
        w = (sa / sb) * np.exp(2j * np.pi * k / _ROTATIONS)
        t = ma - w * mb
        cost, _ = _costs(pa_s, w * pb_s + t, ca, cb)
        rows, cols = linear_sum_assignment(cost)
        coarse.append((float(cost[rows, cols].sum()), complex(w), complex(t)))
    # Refine the best few and the ring's local minima (a symmetric key has rival turns).
    ring = np.array([c[0] for c in coarse])
    minima = np.flatnonzero((ring <= np.roll(ring, 1)) & (ring <= np.roll(ring, -1)))
    picked = list(np.argsort(ring, kind="stable")[:_CANDIDATES])
    picked += [int(k) for k in minima[np.argsort(ring[minima], kind="stable")][:_RIVALS]]
    if turn is not None:  # the ring's rotation nearest the asked turn
        picked.append(int(np.rint(-turn / 360.0 * _ROTATIONS)) % _ROTATIONS)
    refined: list[tuple[float, complex, complex]] = []
    for k in dict.fromkeys(int(k) for k in picked):
        _, w, t = coarse[k]
        for _ in range(_REFINE):
            cost, code = _costs(pa_f, w * pb_f + t, ca, cb)
            rows, cols = linear_sum_assignment(cost)
            matched = _ordered(pb_f[cols], code[rows, cols], _FINE_POINTS)
            w, t = _fit_similarity(matched.ravel(), pa_f[rows].ravel())
        cost, _ = _costs(pa_f, w * pb_f + t, ca, cb)
        rows, cols = linear_sum_assignment(cost)
        la = [curves_a[r] for r in rows.tolist()]
        lb = [curves_b[c] for c in cols.tolist()]
        refined.append(_closest_points(pa_f[rows], pb_f[cols], la, lb, w, t))
    w, t, rivals = _choose(refined, 0.0 if turn is None else float(turn), sa, min(na, nb))
    cost, code = _costs(pa_f, w * pb_f + t, ca, cb)
    rows, cols = linear_sum_assignment(cost)
    if na != nb:
        left_a = sorted(set(range(na)) - set(rows.tolist()))
        left_b = sorted(set(range(nb)) - set(cols.tolist()))
        which = (
            f"strokes {left_a} of the first have no partner"
            if left_a
            else f"strokes {left_b} of the second have no partner"
        )
        raise DrawingError(
            f"cannot match strokes: the first drawing has {na} strokes, the second {nb}; "
            f"{which} (pairs found: "
            + ", ".join(f"{r}-{c}" for r, c in zip(rows.tolist(), cols.tolist(), strict=True))
            + ")"
        )
    for r, c in zip(rows.tolist(), cols.tolist(), strict=True):
        if ca[r] != cb[c]:
            kind = "closed" if ca[r] else "open"
            raise DrawingError(
                f"cannot match strokes: stroke {r} of the first drawing is {kind} but its "
                f"nearest partner, stroke {c} of the second, is not"
            )
    partner = [0] * na
    reverse = [False] * na
    start = [0] * na
    insert: list[tuple[float, float] | None] = [None] * na
    lines = smooth(b, tolerance=tolerance)
    for r, c in zip(rows.tolist(), cols.tolist(), strict=True):
        partner[r] = c
        reverse[r] = bool(code[r, c] >= _FINE_POINTS)
        if b.closed[c]:
            za = complex(*a.points[a.strokes[r].start])
            start[r], insert[r] = _start_on(b, c, lines[c], (za - t) / w, tolerance)
    return StrokeMatch(
        tuple(partner),
        tuple(reverse),
        tuple(start),
        (w, t),
        float(cost[rows, cols].sum()),
        tuple(insert),
        rivals,
    )


def _closest_points(
    pa: ComplexArray,
    pb: ComplexArray,
    la: list[ComplexArray],
    lb: list[ComplexArray],
    w: complex,
    t: complex,
) -> tuple[float, complex, complex]:
    """w, t refined by iterated closest points, stroke pair by stroke pair (each profile
    point of one key against the other key's whole smoothed curve), and the cost: the sum
    over pairs of their mean closest distance, both ways. Matching points by their index
    along a stroke ties a loop's turn to its profile's spacing (a star turned by a fifth of
    a turn is then not 9.6 profile steps round but 9 or 10); closest points do not."""
    total = float("inf")
    for it in range(_CLOSEST + 1):
        src: list[ComplexArray] = []
        dst: list[ComplexArray] = []
        total = 0.0
        for p, q, lp, lq in zip(pa, pb, la, lb, strict=True):
            q_t = w * q + t
            foot_b = _feet(p, w * lq + t)  # a's profile against b's curve (carried)
            foot_a = _feet(q_t, lp)  # b's profile (carried) against a's curve
            total += 0.5 * float(np.abs(p - foot_b).mean() + np.abs(q_t - foot_a).mean())
            src += [(foot_b - t) / w, q]
            dst += [p, foot_a]
        if it == _CLOSEST:
            break
        w, t = _fit_similarity(np.concatenate(src), np.concatenate(dst))
    return total, w, t


def _feet(p: ComplexArray, line: ComplexArray) -> ComplexArray:
    """For each point of ``p``, the closest point of the polyline ``line``."""
    if len(line) < 2:
        return np.full(len(p), line[0] if len(line) else 0j, dtype=np.complex128)
    s0, d = line[:-1], np.diff(line)
    den = np.where(np.abs(d) > 0, np.abs(d) ** 2, 1.0)
    u = np.clip(((p[:, None] - s0[None, :]) * np.conj(d)[None, :]).real / den, 0.0, 1.0)
    feet = s0[None, :] + u * d[None, :]
    k = np.abs(p[:, None] - feet).argmin(axis=1)
    out: ComplexArray = feet[np.arange(len(p)), k]
    return out


def _choose(
    refined: list[tuple[float, complex, complex]], prefer: float, size: float, strokes: int
) -> tuple[complex, complex, tuple[tuple[float, float], ...]]:
    """The refined candidate nearest the ``prefer`` turn among those that fit about as well
    as the best (see ``NEAR_FIT`` and ``NEAR_SIZE``; ``size``: the key's, ``strokes``: how
    many pairs the costs add up), and the other distinct turns among those."""
    best = min(c[0] for c in refined)
    near = [c for c in refined if c[0] <= best * (1.0 + NEAR_FIT) + NEAR_SIZE * size * strokes]
    near.sort(key=lambda c: (_turn_gap(_turn_of(c[1]), prefer), c[0]))
    _, w, t = near[0]
    rivals: list[tuple[float, float]] = []
    for total, wr, _ in sorted(near[1:], key=lambda c: c[0]):
        deg = _turn_of(wr)
        if all(_turn_gap(deg, d) > 2.0 for d, _ in [(_turn_of(w), 0.0), *rivals]):
            rivals.append((round(deg, 1), total))
    return w, t, tuple(rivals)


def _start_on(
    b: Drawing, c: int, line: FloatArray, target: complex, tol: float
) -> tuple[int, tuple[float, float] | None]:
    """Where loop ``c`` of ``b`` comes closest to ``target``: a point of it, or a position
    on its curve after a point. A point of the loop within a fifth of its mean spacing is
    taken (the similarity that found ``target`` is an estimate, and a new point, though on
    the curve, changes the curve a little); farther, a new point goes on the curve."""
    rng = b.strokes[c]
    z = line[:, 0] + 1j * line[:, 1]
    # The nearest position on the polyline's chords, not its nearest sample: a generator
    # that samples straight stretches sparsely leaves samples far from the target.
    ab = z[1:] - z[:-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.clip(((target - z[:-1]) * ab.conjugate()).real / np.abs(ab) ** 2, 0.0, 1.0)
    u = np.where(np.abs(ab) > 0, u, 0.0)
    feet = z[:-1] + u * ab
    k = int(np.argmin(np.abs(feet - target))) if len(ab) else 0
    foot = complex(feet[k]) if len(ab) else complex(z[0])
    pts = b.points[rng.start : rng.stop] @ np.array([1.0, 1j])
    near = np.abs(pts - foot)
    spacing = float(np.abs(np.diff(np.append(pts, pts[:1]))).mean())
    if near.min() <= max(tol, 0.2 * spacing):
        return rng.start + int(np.argmin(near)), None
    # The point before the foot along the stroke: the last point the line passed exactly.
    passed = [i for i in range(len(pts)) if np.any(z[: k + 1] == pts[i])]
    after = rng.start + (max(passed) if passed else 0)
    return after, (foot.real, foot.imag)


def _repeats(d: Drawing, rng: range) -> bool:
    """A closed stroke whose end repeats its start: a loop with a corner at its start."""
    return bool(np.array_equal(d.points[rng.start], d.points[rng[-1]]))


def reorder(b: Drawing, match: StrokeMatch, a: Drawing) -> tuple[Drawing, IntArray]:
    """``b`` with its strokes in ``a``'s order, each reversed and (closed) restarted as
    ``match`` says; returns it and, for each of its points, the index of the point of ``b``
    it is (a loop restarted at a corner repeats that point as its end, so both map there;
    a new start put on a loop's curve between two points has -1).

    A closed stroke starts at a smooth joint; one restarted at a corner, or partnered with a
    loop of ``a`` that repeats its start, repeats its start point as its end (which keeps a
    corner there). The old start of a loop that repeated it becomes a corner.
    """
    points: list[FloatArray] = []
    codes: list[IntArray] = []
    origin: list[IntArray] = []
    for s, c in enumerate(match.partner):
        rng = b.strokes[c]
        idx = np.arange(rng.start, rng.stop)
        kinds = b.codes[idx].astype(np.int64)
        if not b.closed[c]:
            if match.reverse[s]:
                idx, kinds = idx[::-1], kinds[::-1]
            kinds = kinds.copy()
            kinds[0], kinds[-1] = START, END
        else:
            start = int(match.start[s])
            if _repeats(b, rng):  # drop the repeated end: its start was a corner
                idx, kinds = idx[:-1], kinds[:-1].copy()
                kinds[0] = CORNER
                if start == rng[-1]:  # the repeated end is the start point itself
                    start = rng.start
            else:
                kinds = kinds.copy()
                kinds[0] = SMOOTH
                kinds[-1] = SMOOTH
            pts = b.points[idx]
            new_at = match.insert[s] if match.insert else None
            if new_at is not None:  # the loop starts between two of its points
                k = int(np.flatnonzero(idx == start)[0]) + 1
                idx = np.insert(idx, k, -1)
                kinds = np.insert(kinds, k, SMOOTH)
                pts = np.insert(pts, k, new_at, axis=0)
            if match.reverse[s]:
                idx, kinds, pts = idx[::-1], kinds[::-1], pts[::-1]
            first = -1 if new_at is not None else start
            at = int(np.flatnonzero(idx == first)[0]) if first in idx else 0
            idx, kinds, pts = np.roll(idx, -at), np.roll(kinds, -at), np.roll(pts, -at, axis=0)
            if kinds[0] == CORNER or _repeats(a, a.strokes[s]):
                idx, kinds = np.append(idx, idx[0]), np.append(kinds, END)
                pts = np.concatenate([pts, pts[:1]])
            kinds = kinds.copy()
            kinds[0], kinds[-1] = START, END
            points.append(pts)
            codes.append(kinds)
            origin.append(idx)
            continue
        points.append(b.points[idx])
        codes.append(kinds)
        origin.append(idx)
    out = Drawing.from_arrays(
        np.concatenate(points),
        np.concatenate(codes).astype(np.int8),
        closed=[b.closed[c] for c in match.partner],
    )
    came_from: IntArray = np.concatenate(origin)
    if b.widths is not None:
        out = out.with_widths(_carried_widths(b.widths, came_from, out))
    return out, came_from


def _carried_widths(widths: FloatArray, origin: IntArray, out: Drawing) -> FloatArray:
    """The width factors of a reordered drawing: each point's own, and for a point made
    where a loop restarts (origin −1) the mean of its stroke's nearest points either side."""
    w = widths[np.maximum(origin, 0)]
    for r in out.strokes:
        own = origin[r.start : r.stop] >= 0
        if own.all() or not own.any():
            continue
        kept = np.flatnonzero(own)
        for j in np.flatnonzero(~own):
            after = kept[np.searchsorted(kept, j) % len(kept)]
            before = kept[np.searchsorted(kept, j) - 1]
            w[r.start + j] = (w[r.start + after] + w[r.start + before]) / 2
    return w
