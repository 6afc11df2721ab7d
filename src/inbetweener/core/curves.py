"""Curve generators on a control triangle P1 Q P2 (SPEC section 3, the paper's Figures 9-10).

The paper's analog circuit responds with

    B(t) = a(t)·P1 + b(t)·Q + c(t)·P2,   a = (1+t)e^{-t},  b = (t²/2 + t³/6)e^{-t},  c = 1-a-b

for t in [0, ∞). Beyond the paper, the same Q feeds a quadratic Bézier (the parabola itself);
cubic generators with tangent continuity live in :mod:`inbetweener.core.smooth`, and the
control triangles of ``"analog_smooth"`` (this response, with one tangent shared at each
smooth point) in :mod:`inbetweener.core.joints`.

The response approaches P2 only as t → ∞: B(t) − P2 ∝ (1 + t)(P1 − P2) + (t²/2 + t³/6)(Q − P2),
so its direction tends to Q -> P2 like 6/t², and its curvature grows without bound on the
way in. The curve is tangent to QP2 at P2 in the limit, but most of its last few degrees of
turning happen in the last 1% of the segment (within 1% of P2 it is still about 3° off QP2
on a regular octagon).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from .._types import ComplexArray, FloatArray
from .ode import rk4_samples

__all__ = [
    "analog_curve",
    "analog_tail_parameter",
    "analog_weights",
    "landed_weights",
    "landing",
    "landing_bend",
    "landing_derivatives",
    "simulate_analog_circuit",
    "start_curvature",
]


def analog_weights(t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The weights a, b, c of P1, Q, P2 in the analog response (all ≥ 0, summing to 1)."""
    tt = np.asarray(t, dtype=np.float64)
    e = np.exp(-tt)
    a = (1.0 + tt) * e
    b = tt * tt * (0.5 + tt / 6.0) * e
    # Round-off can push c a hair below zero for tiny t; the weights must stay convex.
    c = np.maximum(1.0 - a - b, 0.0)
    return a, b, c


def analog_curve(p1: ArrayLike, q: ArrayLike, p2: ArrayLike, t: ArrayLike) -> FloatArray:
    """The closed-form response of the paper's circuit at parameters ``t``: (len(t), 2).

    x(t) = x2 + [(x1 − x2)(1 + t) + (ξ − x2)(t²/2 + t³/6)] e^{−t}, and likewise y with η
    (SPEC section 3). B(0) = P1 exactly; B(t) → P2 as t → ∞.
    """
    p1a, qa, p2a = (np.asarray(v, dtype=np.float64).reshape(2) for v in (p1, q, p2))
    a, b, c = analog_weights(np.atleast_1d(np.asarray(t, dtype=np.float64)))
    return a[:, None] * p1a + b[:, None] * qa + c[:, None] * p2a


# ``"analog_landed"`` (ours): the response runs until its remaining weight a + b falls to
# LANDING_WEIGHT, then a quintic lands on P2 along QP2 with the curvature the next segment
# leaves with (G2). The landing must turn what the response has left to turn, within its
# end curvatures: the later it starts, the more it bends in its middle, a bump the eye sees
# a pixel before the point. Measured over every frame of every example
# (benchmarks/bench_kinks.py, the local visible turn): 4.7° at 0.5 (the response then
# draws 68% of a symmetric segment's arc), 1.7° at 0.75, 1.0° at 0.8 (44%), chosen.
LANDING_WEIGHT = 0.8
# The landing's end curvature, as a multiple of its parabola's (see :func:`landing_bend`),
# is kept within ±LANDING_BEND: the next segment's curvature is matched up to 4 times the
# parabola's, either sign; beyond, the landing would bend its last part too sharply.
LANDING_BEND = 4.0


class Landing(NamedTuple):
    """Where the landed response leaves the paper's: at ``t_switch``, with weights ``a``,
    ``b`` of P1, Q there, and the parabola's control ``P2 + gamma·(Q − P2)`` (the landing
    has the parabola's tangent lengths)."""

    t_switch: float
    a: float
    b: float
    gamma: float


def landing(weight: float = LANDING_WEIGHT) -> Landing:
    """The switch of :func:`landed_weights` for a remaining weight ``weight`` (0 < w < 1).

    The response's velocity is B'(t) = t·e^{-t}·(τ·(Q − P2) − (P1 − P2)) with τ = 1 − t²/6.
    The parabola's control C is where the tangent line at B(t*) meets the line QP2:
    B(t*) + s·B'(t*) = P2 + γ·(Q − P2); in the basis (P1 − P2, Q − P2) this reads s = a*,
    γ = b* + a*·τ*. γ does not depend on the triangle: the landing is affine invariant,
    like the response itself."""
    t = float(analog_tail_parameter(weight))
    e = math.exp(-t)
    a = (1.0 + t) * e
    b = t * t * (0.5 + t / 6.0) * e
    return Landing(t, a, b, b + a * (1.0 - t * t / 6.0))


def _quintic_basis(s: FloatArray) -> FloatArray:
    """The quintic Hermite basis on [0, 1]: value, first and second derivative at 0, then
    the same at 1; (6, len(s))."""
    s2 = s * s
    s3 = s2 * s
    s4 = s3 * s
    s5 = s4 * s
    return np.stack(
        [
            1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
            s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
            0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5),
            10.0 * s3 - 15.0 * s4 + 6.0 * s5,
            -4.0 * s3 + 7.0 * s4 - 3.0 * s5,
            0.5 * (s3 - 2.0 * s4 + s5),
        ]
    )


def _landing_data(land: Landing) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The landing's Hermite data in the weights (a, b), s = t − t* in [0, 1]: for a, for
    b (value, first, second derivative at s = 0, then at s = 1; the end curvature at its
    parabola's), and a's extra second derivative at s = 1 per unit of ``bend``.

    At s = 0 the response's own value and derivatives, the parameter scaled by
    Δ = 2a*/(t*·e^{-t*}) so that the landing leaves B(t*) with the parabola's tangent 2(C −
    B(t*)); at s = 1 the parabola's: (0, 0), velocity (0, −2γ), acceleration (2a*, 2b* − 4γ).
    """
    t, a, b, g = land
    e = math.exp(-t)
    da, db = -t * e, (t - t**3 / 6.0) * e
    dda, ddb = (t - 1.0) * e, (1.0 - t - t * t / 2.0 + t**3 / 6.0) * e
    delta = 2.0 * a / (t * e)
    va, vb = delta * da, delta * db
    # The parabola's acceleration, and the response's; only the part of their difference
    # across the tangent changes the curvature (along it, it would only bend the landing's
    # pace, a needless wiggle).
    pa, pb = 2.0 * a, 2.0 * b - 4.0 * g
    xa, xb = delta * delta * dda - pa, delta * delta * ddb - pb
    along = (xa * va + xb * vb) / (va * va + vb * vb)
    xa, xb = xa - along * va, xb - along * vb
    data_a = np.array([a, va, pa + xa, 0.0, 0.0, pa])
    data_b = np.array([b, vb, pb + xb, 0.0, -2.0 * g, pb])
    return data_a, data_b, np.array([0.0, 0.0, 0.0, 0.0, 0.0, 2.0 * a])


def landed_weights(
    t: ArrayLike, *, land: Landing | None = None
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The weights a, b of P1 − P2 and Q − P2 of ``"analog_landed"`` at t in [0, t* + 1],
    and the weight of ``(bend − 1)·(P1 − P2)``, for a landing ``bend`` times as curved at P2
    as its parabola (:func:`landing_bend`).

    Ours, beyond the paper (SPEC section 3 allows other generators on the same Q). Up to t*
    it is the paper's response; on [t*, t* + 1], with s = t − t*, the quintic that leaves
    B(t*) with the response's position, velocity and acceleration (so its curvature too)
    and lands on P2 along QP2 with the tangent of the parabola B(t*) → C → P2 and the
    curvature asked (the smoothing matches the next segment's, so the curve is
    curvature-continuous, G2, at every smooth point). The response alone reaches P2 only as
    t → ∞, its direction settling like 6/t², so it ends every segment in a hook of
    unbounded curvature; the curve still leaves P1 along P1Q and arrives along QP2."""
    w = land or landing()
    tt = np.asarray(t, dtype=np.float64)
    a, b, _ = analog_weights(np.minimum(tt, w.t_switch))
    late = tt > w.t_switch
    basis = _quintic_basis(np.clip(tt - w.t_switch, 0.0, 1.0).ravel())
    data_a, data_b, data_k = _landing_data(w)
    shape = tt.shape
    a = np.where(late, (data_a @ basis).reshape(shape), a)
    b = np.where(late, (data_b @ basis).reshape(shape), b)
    k = np.where(late, (data_k @ basis).reshape(shape), 0.0)
    return a, b, k


def landing_derivatives(land: Landing, s: FloatArray) -> tuple[FloatArray, FloatArray]:
    """d/ds and d²/ds² of the three weights of :func:`landed_weights` on the landing, at s
    in [0, 1]: two (3, len(s)) arrays (the sampler bounds the curve's bending with them)."""
    s2 = s * s
    s3 = s2 * s
    s4 = s3 * s
    first = np.stack(
        [
            -30.0 * s2 + 60.0 * s3 - 30.0 * s4,
            1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4,
            0.5 * (2.0 * s - 9.0 * s2 + 12.0 * s3 - 5.0 * s4),
            30.0 * s2 - 60.0 * s3 + 30.0 * s4,
            -12.0 * s2 + 28.0 * s3 - 15.0 * s4,
            0.5 * (3.0 * s2 - 8.0 * s3 + 5.0 * s4),
        ]
    )
    second = np.stack(
        [
            -60.0 * s + 180.0 * s2 - 120.0 * s3,
            -36.0 * s + 96.0 * s2 - 60.0 * s3,
            0.5 * (2.0 - 18.0 * s + 36.0 * s2 - 20.0 * s3),
            60.0 * s - 180.0 * s2 + 120.0 * s3,
            -24.0 * s + 84.0 * s2 - 60.0 * s3,
            0.5 * (6.0 * s - 24.0 * s2 + 20.0 * s3),
        ]
    )
    data = np.stack(_landing_data(land))
    return data @ first, data @ second


def _cross(u: ComplexArray, v: ComplexArray) -> FloatArray:
    return np.asarray(u.real * v.imag - u.imag * v.real, dtype=np.float64)


def start_curvature(p1: ComplexArray, q: ComplexArray, p2: ComplexArray) -> FloatArray:
    """The signed curvature (positive turning left) with which the response leaves P1.

    Near t = 0, B − P1 = (t²/2 − t³/3 + …)(Q − P1) + (t⁴/24 + …)(P2 − P1): with x = t²/2 the
    curve is P1 + x·(Q − P1) + (x²/6)·(P2 − P1), whose curvature at x = 0 is
    ((Q − P1) × (P2 − P1)) / (3|Q − P1|³): two thirds of the parabola's. Finite: the
    response leaves its start point smoothly, it is its arrival that hooks."""
    f = q - p1
    with np.errstate(divide="ignore", invalid="ignore"):
        k = _cross(f, p2 - p1) / (3.0 * np.abs(f) ** 3)
    return np.where(np.isfinite(k), k, 0.0)


def landing_bend(
    p1: ComplexArray,
    q: ComplexArray,
    p2: ComplexArray,
    curvature: FloatArray,
    *,
    land: Landing | None = None,
) -> FloatArray:
    """The ``bend`` of :func:`landed_weights` with which each triangle lands on P2 with the
    signed ``curvature``, within ±:data:`LANDING_BEND`.

    Near s = 1 the landing is P2 + b·(Q − P2) + β·b²·(P1 − P2) with β = bend·a*/(4γ²) (a''
    = 2a*·bend, b' = −2γ there), whose curvature at P2, travelling towards it, is
    2β·((P1 − P2) × (Q − P2)) / |Q − P2|³. A flat triangle cannot bend (the bend only
    scales a zero): there the limit keeps the drawn curve continuous."""
    w = land or landing()
    e1, e2 = p1 - p2, q - p2
    own = (w.a / (2.0 * w.gamma**2)) * _cross(e1, e2)  # × |e2|⁻³: the parabola's curvature
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        bend = curvature * np.abs(e2) ** 3 / own
    bend = np.where(np.isnan(bend), 1.0, bend)
    return np.clip(bend, -LANDING_BEND, LANDING_BEND)


def _tail(t: FloatArray) -> FloatArray:
    """a(t) + b(t) = e^{-t}(1 + t + t²/2 + t³/6): how far from P2 the response still is."""
    return np.exp(-t) * (1.0 + t + t * t * (0.5 + t / 6.0))


_TAIL_GRID = np.linspace(0.0, 800.0, 16001)
_LOG_TAIL = np.log(np.maximum(_tail(_TAIL_GRID), 1e-320))


def analog_tail_parameter(ratio: ArrayLike) -> FloatArray:
    """The t at which the response is within ``ratio`` × (triangle size) of P2.

    |B(t) − P2| ≤ (a + b)·max(|P1 − P2|, |Q − P2|), and a + b decreases monotonically, so
    solving a(t) + b(t) = ratio bounds the remaining distance (SPEC section 3: "t never
    reaches ∞: stop where the remaining distance is below the drawing tolerance").
    """
    r = np.clip(np.asarray(ratio, dtype=np.float64), 1e-300, 1.0)
    # _LOG_TAIL decreases; np.interp needs increasing x, so interpolate on its negation.
    t = np.interp(-np.log(r), -_LOG_TAIL, _TAIL_GRID)
    # One Newton step on log(a + b) sharpens the table lookup;
    # d/dt log(a + b) = -(t³/6) / (1 + t + t²/2 + t³/6).
    poly = 1.0 + t + t * t * (0.5 + t / 6.0)
    slope = -(t**3 / 6.0) / poly
    with np.errstate(divide="ignore", invalid="ignore"):
        step = np.where(slope < 0, (np.log(_tail(t)) - np.log(r)) / slope, 0.0)
    return np.maximum(t - step, 0.0)


def simulate_analog_circuit(
    p1: ArrayLike, q: ArrayLike, p2: ArrayLike, t: ArrayLike, *, step: float = 1e-3
) -> FloatArray:
    """Integrate the paper's Figure 9 circuit numerically and sample it at ``t``: (len(t), 2).

    Four cascaded unit lags 1/(s+1), per axis: s1' = u − s1, s2' = s1 − s2, s3' = s2 − s3,
    s4' = s3 − s4, output s4. Steady state before the switch: the first two stages hold ξ
    (the tangent intersection), the last two hold x1. At t = 0 the input steps to x2. The
    integration is classical fourth-order Runge-Kutta with a fixed ``step``, independent of
    the closed form it is checked against.
    """
    p1a, qa, p2a = (np.asarray(v, dtype=np.float64).reshape(2) for v in (p1, q, p2))
    times = np.atleast_1d(np.asarray(t, dtype=np.float64))
    state = np.stack([qa, qa, p1a, p1a])  # (4 stages, 2 axes)
    drive = p2a

    def deriv(s: FloatArray) -> FloatArray:
        upstream = np.concatenate([drive[None, :], s[:-1]])
        return upstream - s

    return rk4_samples(deriv, state, times, step=step)[:, 3]
