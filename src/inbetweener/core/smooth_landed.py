"""``"analog_landed"``: the response of :mod:`.smooth_analog` until its remaining weight falls
to :data:`~inbetweener.core.curves.LANDING_WEIGHT`, then a quintic that lands on P2 along
QP2 with the curvature the next segment leaves with (:func:`landed_bends`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._types import BoolArray, ComplexArray, FloatArray, IntArray
from .curves import landed_weights, landing, landing_bend, landing_derivatives, start_curvature
from .sampling import Rows, _dist_to_segment
from .smooth_analog import _ANALOG_BREAKS, _analog_bend, _analog_bend_flat, _analog_bounds, _warp
from .tangents import Segments, Triangles, unit_vectors

__all__ = ["landed_bends", "rows_landed"]


# "analog_landed": each triangle is two rows, its response on [0, t*] and its landing
# parabola on [t*, t* + 1] (u = t − t*, sampled evenly in u: warp 2).
_LAND = landing()


# (Sorted, not np.unique: its first call imports numpy.ma, a start-up cost; the switch and
# its end fall between the analog breaks.)
_LANDED_BREAKS = np.sort(np.concatenate([_ANALOG_BREAKS, [_LAND.t_switch, _LAND.t_switch + 1.0]]))


_LANDED_WARPS = np.stack(
    [
        _warp(_analog_bend, _LANDED_BREAKS),
        _warp(_analog_bend_flat, _LANDED_BREAKS),
        np.interp(_LANDED_BREAKS, [_LAND.t_switch, _LAND.t_switch + 1.0], [1e-9, 1.0])
        + 1e-12 * _LANDED_BREAKS,
    ]
)


def rows_landed(seg: Segments, tri: Triangles, tol: float) -> Rows:
    """Each triangle's response up to t*, then its landing parabola (:func:`_landed_rows`)."""
    p1, q, p2, last_in_stroke = tri
    e1_own = p1 - p2
    bend_own = landed_bends(p1, q, p2, last_in_stroke)
    p1, q, p2, last_in_stroke, bound, straight, choice, t_end, of = _landed_rows(
        p1, q, p2, last_in_stroke, tol, bend_own
    )
    e1 = e1_own[of]  # the triangles' own P1 − P2, row by row

    def weights(t: FloatArray) -> list[FloatArray]:
        wa, wb, wk = landed_weights(t, land=_LAND)
        return [wa, wb, wk]

    # The curve ends on P2: no share of the tolerance for a tail.
    return Rows(
        p1=p1,
        p2=p2,
        last=last_in_stroke,
        triangle=of,
        warp_t=_LANDED_BREAKS,
        warp_phi=_LANDED_WARPS,
        choice=choice,
        t_end=t_end,
        bound=bound,
        straight=straight,
        base=p2,
        offsets=[e1, q - p2, (bend_own[of] - 1.0) * e1],
        weights=weights,
        chord_tol=tol,
    )


# Where the tangents arriving at and leaving a joint differ by more than this (radians),
# the landing keeps its parabola's end curvature; it matches the next segment's fully where
# they agree, fading linearly in between (a hairpin's faded shared direction, a corner).
_G2_ANGLE = 0.01


# Where the landing's bending is sampled to bound it (its derivatives are polynomials in s).
_LANDING_GRID = np.linspace(0.0, 1.0, 9)


_LANDING_D1, _LANDING_D2 = landing_derivatives(_LAND, _LANDING_GRID)


def _cross_c(u: ComplexArray, v: ComplexArray) -> FloatArray:
    return np.asarray(u.real * v.imag - u.imag * v.real, dtype=np.float64)


def landed_bends(
    p1: ComplexArray, q: ComplexArray, p2: ComplexArray, last: BoolArray
) -> FloatArray:
    """How curved each triangle lands on P2, relative to its parabola (:func:`landing_bend`):
    with the curvature the next triangle leaves P2 with, where the two meet smoothly (the
    next triangle in drawing order, or a closed stroke's first); else as its parabola."""
    n = len(p1)
    if n == 0:
        return np.ones(0)
    nxt = np.arange(1, n + 1)
    ends = np.flatnonzero(last)
    firsts = np.concatenate([[0], ends[:-1] + 1])
    nxt[ends] = firsts
    # A stroke's end meets its first segment only if it returns there (a closed stroke).
    arrive = unit_vectors(p2 - q)
    leave = unit_vectors(q[nxt] - p1[nxt])
    joined = (p2 == p1[nxt]) & (arrive != 0) & (leave != 0)
    joined[ends] &= p2[ends] == p1[firsts]
    fit = np.where(joined, np.clip(1.0 - np.abs(arrive - leave) / _G2_ANGLE, 0.0, 1.0), 0.0)
    wanted = landing_bend(p1, q, p2, start_curvature(p1[nxt], q[nxt], p2[nxt]), land=_LAND)
    return 1.0 + fit * (wanted - 1.0)


def _landed_rows(
    p1: ComplexArray,
    q: ComplexArray,
    p2: ComplexArray,
    last: BoolArray,
    tol: float,
    bend: FloatArray,
) -> tuple[
    ComplexArray,
    ComplexArray,
    ComplexArray,
    BoolArray,
    FloatArray,
    BoolArray,
    IntArray,
    FloatArray,
    IntArray,
]:
    """``"analog_landed"``'s rows: each triangle's response up to t* (warp 0 or 1, whichever
    needs fewer samples), then its landing quintic B(t*) → P2 (warp 2), ``bend`` times as
    curved at P2 as its parabola. Each row keeps its triangle's P1, Q, P2 (the weights are
    the triangle's, by t), and starts at its own first sample: P1, then B(t*). A straight
    triangle is one row, its chord. Returns the rows' P1 (the first samples), Q, P2, last
    in stroke, bound, straight, warp choice, t_end and the triangle of each row."""
    n = len(p1)
    e1, e2 = p1 - p2, q - p2
    sigma, flat = _analog_bounds(p1, q, p2)
    t_switch = np.full(n, _LAND.t_switch)
    need = np.sqrt(np.stack([sigma, flat])) * np.stack(
        [np.interp(t_switch, _LANDED_BREAKS, w) for w in _LANDED_WARPS[:2]]
    )
    choice_r = np.argmin(need, axis=0)
    # The landing's normal acceleration |X' × X''| / |X'| in s, at most its largest on a grid
    # 1/8 apart, with a margin. X' = (a' + m·k')·e1 + b'·e2 with m = bend − 1 (likewise X''),
    # so X' × X'' = (e1 × e2)·(g0 + m·g1), g0 = a'b'' − b'a'' and g1 = k'b'' − b'k'.
    (da, db, dk), (dda, ddb, ddk) = _LANDING_D1, _LANDING_D2
    m = (bend - 1.0)[:, None]
    along = da + m * dk  # (n, grid)
    dot = (e1.conjugate() * e2).real[:, None]
    speed2 = along * along * (np.abs(e1) ** 2)[:, None] + db * db * (np.abs(e2) ** 2)[:, None]
    speed2 += 2.0 * along * db * dot
    cross = np.abs(_cross_c(e1, e2)[:, None] * ((da * ddb - db * dda) + m * (dk * ddb - db * ddk)))
    with np.errstate(divide="ignore", invalid="ignore"):
        normal = cross / np.sqrt(speed2)
    bend_p = 1.25 * np.where(np.isfinite(normal), normal, 0.0).max(axis=1, initial=0.0)
    b_star = p2 + _LAND.a * e1 + _LAND.b * e2
    straight = _dist_to_segment(q, p1, p2) <= tol

    keep = np.stack([np.ones(n, dtype=bool), ~straight], axis=1).ravel()

    def pair(first: NDArray[Any], second: NDArray[Any]) -> NDArray[Any]:
        out: NDArray[Any] = np.stack([first, second], axis=1).ravel()[keep]
        return out

    return (
        pair(p1, b_star),
        pair(q, q),
        pair(p2, p2),
        pair(last & straight, last),
        pair(np.where(choice_r == 0, sigma, flat), bend_p),
        pair(straight, straight),
        pair(choice_r, np.full(n, 2)),
        pair(t_switch, t_switch + 1.0),
        pair(np.arange(n), np.arange(n)),
    )
