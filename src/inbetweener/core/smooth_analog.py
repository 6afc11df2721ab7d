"""The paper's curve generator (SPEC section 3): each segment the analog circuit's response
on its control triangle, sampled by its curvature bounds along the flatness warp
(``"analog"``, and on the shared triangles ``"analog_smooth"``).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from .._types import ComplexArray, FloatArray, IntArray
from .curves import analog_tail_parameter
from .sampling import _CHORD_SHARE, Rows, _dist_to_segment
from .tangents import Segments, Triangles

__all__ = ["analog_parameters", "rows_analog"]


# Interval breaks for the analog parameter t, clipped to each segment's stopping time; the
# response changes fast near t = 0 and slowly in its exponential tail.
_ANALOG_BREAKS = np.array(
    [0, 0.5, 1, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10, 13, 17, 22, 30, 45, 70, 120, 800],
    dtype=np.float64,
)


def _analog_bend(t: FloatArray) -> FloatArray:
    """|γ' × γ''| / |γ'| of the canonical analog curve γ(t) = (a(t), b(t)).

    The curve is B = P2 + M·γ(t) with M = [e1, e2] = [P1 − P2, Q − P2]. Since
    a'b'' − b'a'' = (t³/3)e^{-2t} ≥ 0 the curve never inflects, B' × B'' = det(M)·(t³/3)e^{-2t},
    and the sagitta of a chord over a step h is h²/8 · |B' × B''| / |B'|, which is at most
    h²/8 · σ_max(M) · this function.
    """
    e = np.exp(-t)
    speed = np.hypot(t * e, (t - t**3 / 6.0) * e)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(speed > 0, (t**3 / 3.0) * e * e / speed, 0.0)


def _analog_bend_flat(t: FloatArray) -> FloatArray:
    """The second bound's shape, (t²/3)e^{-t}, good for flat control triangles.

    B' = t·e^{-t}·(τ·e2 − e1) with τ = 1 − t²/6 ≤ 1, so |B'| ≥ t·e^{-t}·min_{τ≤1}|τ·e2 − e1| and
    |B' × B''| / |B'| ≤ |det M| / min|τ·e2 − e1| · (t²/3)e^{-t}. The minimum is |Q − P1| when
    Q projects inside the chord direction (e1·e2 > |e2|²), else |det M| / |e2|; for a nearly
    straight segment this bound is proportional to the height of Q above the chord.
    """
    return (t * t / 3.0) * np.exp(-t)


def _max_on_intervals(f: Callable[[FloatArray], FloatArray], breaks: FloatArray) -> FloatArray:
    fine = [np.linspace(lo, hi, 513) for lo, hi in itertools.pairwise(breaks)]
    # The 5% margin covers the maxima between the fine samples (f is smooth).
    return np.array([np.abs(f(g)).max() * 1.05 for g in fine])


def _warp(f: Callable[[FloatArray], FloatArray], breaks: FloatArray = _ANALOG_BREAKS) -> FloatArray:
    """The integral of sqrt(max of f) over the intervals, tabulated at the breaks.

    (A floor keeps the table strictly increasing where the tail underflows.)
    """
    density = np.maximum(np.sqrt(_max_on_intervals(f, breaks)), 1e-12)
    return np.concatenate([[0.0], np.cumsum(density * np.diff(breaks))])


_ANALOG_WARPS = np.stack([_warp(_analog_bend), _warp(_analog_bend_flat)])


def _analog_bound(
    p1: ComplexArray, q: ComplexArray, p2: ComplexArray, t_end: FloatArray
) -> tuple[IntArray, FloatArray]:
    """Per analog segment, which of the two curvature bounds needs fewer samples up to
    ``t_end`` (0: σ_max(M) with :func:`_analog_bend`, 1: the flat one with
    :func:`_analog_bend_flat`; both valid), and that bound's factor."""
    sigma, flat = _analog_bounds(p1, q, p2)
    # Each segment takes whichever of the two valid bounds needs fewer samples.
    need = np.sqrt(np.stack([sigma, flat])) * np.stack(
        [np.interp(t_end, _ANALOG_BREAKS, w) for w in _ANALOG_WARPS]
    )
    choice = np.argmin(need, axis=0)
    return choice, np.where(choice == 0, sigma, flat)


def analog_parameters(
    p1: ArrayLike, q: ArrayLike, p2: ArrayLike, t_end: ArrayLike, u: ArrayLike
) -> FloatArray:
    """Where to sample analog segments with a fixed count of samples: (segments, len(u)).

    The segments' P1, Q, P2 are complex numbers (arrays of one shape) and ``t_end`` where
    each stops. Each ``u`` in [0, 1] is a fraction of the segment's flatness warp φ, the
    integral of the square root of its curvature bound that :func:`smooth` spreads its
    samples evenly in: u = 0 is t = 0 (P1), u = 1 is ``t_end``, and samples evenly spaced
    in u are dense where the response bends and sparse where it is straight, as smooth's
    are, whatever their number. (A caller that must land on P2 puts its last sample there.)
    """
    z1, zq, z2 = (np.atleast_1d(np.asarray(v, dtype=np.complex128)).ravel() for v in (p1, q, p2))
    te = np.broadcast_to(np.ravel(np.asarray(t_end, dtype=np.float64)), z1.shape)
    te = np.clip(np.nan_to_num(te, nan=0.0), 0.0, _ANALOG_BREAKS[-1])
    uu = np.clip(np.asarray(u, dtype=np.float64).ravel(), 0.0, 1.0)
    choice, _ = _analog_bound(z1, zq, z2, te)
    out = np.empty((len(z1), len(uu)), dtype=np.float64)
    for k, warp in enumerate(_ANALOG_WARPS):
        rows = choice == k
        phi = np.interp(te[rows], _ANALOG_BREAKS, warp)[:, None] * uu
        out[rows] = np.interp(phi, warp, _ANALOG_BREAKS)
    out[:, uu == 1.0] = te[:, None]
    return out


def rows_analog(seg: Segments, tri: Triangles, tol: float) -> Rows:
    """The paper's response on each triangle, stopped where its tail is within the tolerance."""
    p1, q, p2, last_in_stroke = tri
    d1, d2 = np.abs(p1 - p2), np.abs(q - p2)
    with np.errstate(divide="ignore"):
        t_end = analog_tail_parameter((1.0 - _CHORD_SHARE) * tol / np.maximum(d1, d2))
    choice, bound = _analog_bound(p1, q, p2, t_end)
    e1, e2 = p1 - p2, q - p2
    straight = _dist_to_segment(q, p1, p2) <= tol

    def weights(t: FloatArray) -> list[FloatArray]:
        # a = (1 + t)e^{-t}, b = (t²/2 + t³/6)e^{-t}, in place (no fresh temporaries)
        e = np.negative(t)
        np.exp(e, out=e)
        wa = np.add(t, 1.0)
        wa *= e
        wb = np.multiply(t, 1.0 / 6.0)
        wb += 0.5
        wb *= t
        wb *= t
        wb *= e
        return [wa, wb]

    return Rows(
        p1=p1,
        p2=p2,
        last=last_in_stroke,
        triangle=np.arange(len(p1)),
        warp_t=_ANALOG_BREAKS,
        warp_phi=_ANALOG_WARPS,
        choice=choice,
        t_end=t_end,
        bound=bound,
        straight=straight,
        base=p2,
        offsets=[e1, e2],
        weights=weights,
        chord_tol=_CHORD_SHARE * tol,
    )


def _analog_bounds(
    p1: ComplexArray, q: ComplexArray, p2: ComplexArray
) -> tuple[FloatArray, FloatArray]:
    """σ_max(M) and the flat bound of each triangle's response (see :func:`_analog_bend`
    and :func:`_analog_bend_flat`), M = [P1 − P2, Q − P2]."""
    e1, e2 = p1 - p2, q - p2
    d1, d2 = np.abs(e1), np.abs(e2)
    frob = d1 * d1 + d2 * d2
    det = (e1.conjugate() * e2).imag
    sigma = np.sqrt(0.5 * (frob + np.sqrt(np.maximum(frob * frob - 4 * det * det, 0.0))))
    dot = (e1.conjugate() * e2).real
    with np.errstate(divide="ignore", invalid="ignore"):
        flat = np.where(dot > d2 * d2, np.abs(det) / np.abs(q - p1), d2)
    return sigma, np.where(np.isfinite(flat), flat, sigma)
