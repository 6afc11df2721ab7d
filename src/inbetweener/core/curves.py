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

from .._types import FloatArray
from .ode import rk4_samples

__all__ = [
    "analog_curve",
    "analog_tail_parameter",
    "analog_weights",
    "landed_weights",
    "landing",
    "simulate_analog_circuit",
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
# LANDING_WEIGHT, then a parabola tangent to it there lands on P2 along QP2. Measured over
# every example (benchmarks/bench_kinks.py), 0.5 halves the visible turn of 0.2, whose
# parabola is too short: it turns the response's remaining 11° within the last 0.2 of the
# triangle, a hook again; later switches give the parabola ever more of the segment.
LANDING_WEIGHT = 0.5


class Landing(NamedTuple):
    """Where the landed response leaves the paper's: at ``t_switch``, with weights ``a``,
    ``b`` of P1, Q there, and the parabola's control ``P2 + gamma·(Q − P2)``."""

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


def landed_weights(t: ArrayLike, *, land: Landing | None = None) -> tuple[FloatArray, FloatArray]:
    """The weights a, b of P1 − P2 and Q − P2 of ``"analog_landed"`` at t in [0, t* + 1].

    Ours, beyond the paper (SPEC section 3 allows other generators on the same Q). Up to
    t* it is the paper's response; on [t*, t* + 1], with u = t − t*, the quadratic Bézier
    (1 − u)²·B(t*) + 2u(1 − u)·C + u²·P2, tangent to the response at B(t*) and to QP2 at P2.
    The response alone reaches P2 only as t → ∞, its direction settling like 6/t², so it
    ends every segment in a hook of unbounded curvature; the parabola lands at t* + 1 with
    a bounded one, and the curve still leaves P1 along P1Q and arrives along QP2."""
    w = land or landing()
    tt = np.asarray(t, dtype=np.float64)
    a, b, _ = analog_weights(np.minimum(tt, w.t_switch))
    u = np.clip(tt - w.t_switch, 0.0, 1.0)
    late = tt > w.t_switch
    r = 1.0 - u
    a = np.where(late, r * r * w.a, a)
    b = np.where(late, r * r * w.b + 2.0 * u * r * w.gamma, b)
    return a, b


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
