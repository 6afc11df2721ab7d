"""Smooth polylines through a drawing's points (SPEC section 3), sampled adaptively.

Every method draws each segment P1 -> P2 on the tangent control Q of SPEC section 2. Each
has one record in :data:`inbetweener.records.CURVES` (its name, its ``rows_*`` function
here, whether it shares tangents and what it fades, its SPEC reference), which the dispatch
below reads; the command line's choices, the scene files' curve names and the studio's
list come from the same records:

- ``"analog"``: the paper's circuit response (:func:`inbetweener.core.curves.analog_curve`);
- ``"analog_smooth"`` (ours): the same response on control triangles that share one tangent
  direction at every smooth joint
  (:func:`inbetweener.core.joints.shared_tangent_triangles`), so the curve does not turn
  at a smooth point; a segment that one triangle cannot draw so (an S-shape, a near U-turn)
  is drawn as two;
- ``"analog_landed"`` (ours, the default): the triangles of ``"analog_smooth"``, each drawn
  by the paper's response until its remaining weight a + b falls to
  :data:`~inbetweener.core.curves.LANDING_WEIGHT`, then by a quintic that takes over with
  the response's curvature and lands on P2 along QP2 with the curvature the next segment
  leaves with (:func:`inbetweener.core.curves.landed_weights`, :func:`landed_bends`): the
  response alone settles into P2 like 6/t², a hook of unbounded curvature at every point;
- ``"quadratic"``: the parabola itself, a quadratic Bézier P1 Q P2;
- ``"cubic"``: a cubic Hermite curve on the same Q whose tangent at each smooth point is the
  mean of the two segments' tangents there, so the curve is tangent-continuous (G1);
- ``"catmull_rom"``: a uniform Catmull-Rom spline through the points of each smooth run.

Sampling is by flatness in output units: each segment's parameter range is cut into a few
intervals, and each interval gets just enough uniform steps h that h²/8 · max|B''| (which
bounds the distance between the curve and its chords) stays below the tolerance. Straight
segments get no inner samples; segments land exactly on every point.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from functools import cache
from typing import Any, Literal, NamedTuple, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._types import BoolArray, ComplexArray, FloatArray, IntArray
from ..errors import OptionError
from ..records import CURVE_NAMES, DEFAULT_CURVE, curve_generator, resolve
from .curves import (
    analog_tail_parameter,
    landed_weights,
    landing,
    landing_bend,
    landing_derivatives,
    start_curvature,
)
from .drawing import Drawing
from .joints import HAIRPIN_SUM, shared_triangles
from .tangents import Segments, Triangles, drawn_segments, unit_vectors

__all__ = [
    "DEFAULT_METHOD",
    "METHODS",
    "Method",
    "Rows",
    "analog_parameters",
    "landed_bends",
    "smooth",
    "smooth_segments",
]

Method = Literal[
    "analog", "analog_smooth", "analog_landed", "quadratic", "cubic", "catmull_rom", "polyline"
]
# The names of records.CURVES, written out for mypy (a test ties the two); "polyline"
# (straight lines between the points, for drawings that are already dense samples of a
# curve, like analog figures and turned heads) is accepted but not offered.
METHODS = cast(tuple[Method, ...], CURVE_NAMES)
DEFAULT_METHOD = cast(Method, DEFAULT_CURVE)

# The most samples one call may give (16 bytes each): a tolerance asking for more is refused.
MAX_SAMPLES = 20_000_000
# Coordinates beyond this are brought down by a power of two before smoothing.
_HUGE = 1e70  # (a fourth power of it stays finite)
# Share of the tolerance for the chords; the rest is for stopping the analog response early.
_CHORD_SHARE = 0.75
# Samples evaluated per block (a few hundred kB of temporaries, cache-resident).
_BLOCK = 8192
# The chord bounds are local estimates (curvature at the step, not over it): keep a margin.
_SAFETY = 1.0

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
_UNIT = np.array([0.0, 1.0])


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


def _dist_to_segment(p: ComplexArray, a: ComplexArray, b: ComplexArray) -> FloatArray:
    """Distance of each p from the segment a-b."""
    ab = b - a
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.clip(((p - a) / ab).real, 0.0, 1.0)
    u = np.where(ab != 0, u, 0.0)
    return np.abs(p - a - u * ab)


def _catmull_rom_controls(seg: Segments) -> tuple[ComplexArray, ComplexArray]:
    """Inner Bézier controls (C1, C2) of each segment of a uniform Catmull-Rom spline."""
    p1, p2 = seg.p1, seg.p2
    # Outside a smooth run the missing neighbour is mirrored, which ends the run gently.
    p0 = np.where(seg.back_ok, seg.prev, 2 * p1 - p2)
    p3 = np.where(seg.fwd_ok, seg.next, 2 * p2 - p1)
    return p1 + (p2 - p0) / 6.0, p2 - (p3 - p1) / 6.0


def _hermite_controls(seg: Segments) -> tuple[ComplexArray, ComplexArray]:
    """Inner Bézier controls (C1, C2) of each segment of the cubic Hermite curve on Q."""
    p1, p2, q = seg.p1, seg.p2, seg.q
    # Cubic Hermite on Q: at each smooth joint the unit tangents of the segments arriving and
    # leaving are averaged, so both segments share one tangent there (G1 continuity).
    leave = unit_vectors(q - p1)
    arrive = unit_vectors(p2 - q)
    n = len(p1)
    prev_seg = np.roll(np.arange(n), 1)
    next_seg = np.roll(np.arange(n), -1)
    # A smooth joint at P1 is shared with the segment before (the previous one in drawing
    # order, or for a closed stroke's first segment its closing segment).
    last = np.flatnonzero(seg.last_in_stroke)
    first = np.concatenate([[0], last[:-1] + 1])
    prev_seg[first] = last
    next_seg[last] = first
    # A joint whose two unit tangents (nearly) cancel is a hairpin: each segment keeps its
    # own direction there, the shared one fading in as their sum grows to HAIRPIN_SUM (as in
    # joints.py: no jump when a point is dragged through the rule). The sum is of unit
    # vectors, so the rule does not depend on scale.
    sum1, sum2 = leave + arrive[prev_seg], arrive + leave[next_seg]
    w1 = np.where(seg.back_ok, np.clip(np.abs(sum1) / HAIRPIN_SUM, 0.0, 1.0), 0.0)
    w2 = np.where(seg.fwd_ok, np.clip(np.abs(sum2) / HAIRPIN_SUM, 0.0, 1.0), 0.0)
    d1 = unit_vectors(w1 * unit_vectors(sum1) + (1.0 - w1) * leave)
    d2 = unit_vectors(w2 * unit_vectors(sum2) + (1.0 - w2) * arrive)
    return p1 + d1 * (np.abs(q - p1) * (2.0 / 3.0)), p2 - d2 * (np.abs(p2 - q) * (2.0 / 3.0))


def smooth_segments(
    drawing: Drawing, *, method: Method = DEFAULT_METHOD, tolerance: float = 0.05
) -> tuple[FloatArray, IntArray]:
    """All strokes' samples as one (N, 2) array and the start offset of each stroke.

    This is :func:`smooth` without the split into per-stroke arrays; renderers use it to
    draw a whole frame from one buffer.
    """
    generator = curve_generator(method)
    if generator.rows is None:
        return _polylines(drawing)
    tol = float(tolerance)
    if not (np.isfinite(tol) and tol > 0):
        raise OptionError(f"tolerance: must be a positive number, got {tolerance!r}")
    span = float(np.abs(drawing.points).max())
    if span > _HUGE:
        # Coordinates near the float range's end: squares of their differences overflow. The
        # same curves are drawn at a scale where they do not, then scaled back (exactly for
        # powers of two).
        k = 2.0 ** -int(np.ceil(np.log2(span / _HUGE)))
        small, starts = smooth_segments(
            drawing.with_points(drawing.points * k), method=method, tolerance=tol * k
        )
        return small / k, starts
    seg = drawn_segments(drawing)
    rows = _rows_function(generator.name)
    if not generator.shares_tangents:
        tri = Triangles(seg.p1, seg.q, seg.p2, seg.last_in_stroke)
        return _finish(_draw(rows(seg, tri, tol)))
    # A generator may ask more of the meet than joints.py's own least distance.
    front = {"front": float(resolve(generator.front))} if generator.front else {}
    split = shared_triangles(drawing, segments=seg, band="split", **front)
    drawn = _draw(rows(seg, split.triangles, tol))
    band = np.flatnonzero((split.weight > 0.0) & (split.weight < 1.0))
    if len(band) == 0:
        return _finish(drawn)
    # Segments between one triangle and two are drawn both ways and blended (joints.py).
    direct = shared_triangles(drawing, segments=seg, band="direct", **front)
    alt = _draw(rows(seg, direct.triangles, tol))
    return _blend_bands(drawn, split.segment, alt, direct.segment, split.weight, band, seg)


@cache
def _rows_function(name: str) -> Callable[[Segments, Triangles, float], Rows]:
    """The function of the generator ``name``'s record that lays out its rows."""
    ref = curve_generator(name).rows
    assert ref is not None
    function: Callable[[Segments, Triangles, float], Rows] = resolve(ref)
    return function


class _Drawn(NamedTuple):
    """Samples row by row: each row's start and count, the triangle of each row, and
    which rows end a stroke."""

    samples: ComplexArray
    starts: IntArray
    counts: IntArray
    triangle: IntArray
    last: BoolArray


def _finish(drawn: _Drawn) -> tuple[FloatArray, IntArray]:
    first = np.flatnonzero(np.concatenate([[True], drawn.last[:-1]]))
    return _as_xy(drawn.samples), drawn.starts[first]


def _blend_bands(
    main: _Drawn,
    main_segment: IntArray,
    alt: _Drawn,
    alt_segment: IntArray,
    weight: FloatArray,
    band: IntArray,
    seg: Segments,
) -> tuple[FloatArray, IntArray]:
    """``main`` (band segments as two triangles) with each band segment's samples replaced
    by its blend with ``alt`` (as one): both resampled evenly along their arc, weighted by
    how fully the segment is one triangle, so the curve moves continuously through the rule.

    All band segments at once (issue 23: a loop over them took most of a 10^6-point
    drawing's time); each segment's numbers are the ones a loop over segments gives.
    """

    def ranges(d: _Drawn, of: IntArray) -> tuple[IntArray, IntArray]:
        segment_of_row = of[d.triangle]
        n = len(seg.p1)
        lo = np.full(n, np.iinfo(np.int64).max)
        hi = np.zeros(n, dtype=np.int64)
        np.minimum.at(lo, segment_of_row, d.starts)
        np.maximum.at(hi, segment_of_row, d.starts + d.counts)
        return lo, hi

    def pieces(d: _Drawn, lo: IntArray, hi: IntArray) -> tuple[ComplexArray, IntArray]:
        # Each band segment's samples and then its P2 (a stroke's last sample is P2 already).
        own = hi[band] - lo[band]
        counts = own + (~ends).astype(np.int64)
        z = seg.p2[np.repeat(band, counts)]
        local = np.arange(int(own.sum())) - np.repeat(np.cumsum(own) - own, own)
        z[np.repeat(np.cumsum(counts) - counts, own) + local] = d.samples[
            np.repeat(lo[band], own) + local
        ]
        return z, counts

    lo_m, hi_m = ranges(main, main_segment)
    lo_a, hi_a = ranges(alt, alt_segment)
    ends = seg.last_in_stroke[band]
    a, count_a = pieces(main, lo_m, hi_m)
    b, count_b = pieces(alt, lo_a, hi_a)
    m = np.maximum(count_a, count_b)
    w = np.repeat(weight[band], m)
    mixed = (1.0 - w) * _along(a, count_a, m) + w * _along(b, count_b, m)
    # On the points exactly, not within round-off.
    out_first = np.cumsum(m) - m
    a_first = np.cumsum(count_a) - count_a
    mixed[out_first] = a[a_first]
    mixed[out_first + m - 1] = a[a_first + count_a - 1]
    # A segment that does not end its stroke leaves its P2 to the next one.
    kept = m - (~ends).astype(np.int64)
    keep = np.ones(len(mixed), dtype=bool)
    keep[(out_first + m - 1)[~ends]] = False
    mixed = mixed[keep]
    grown = np.zeros(len(seg.p1), dtype=np.int64)  # samples a band segment gained
    grown[band] = kept - (hi_m[band] - lo_m[band])
    # Every sample outside the band segments stays, moved by what the bands before it gained.
    inside = np.zeros(len(main.samples) + 1, dtype=np.int64)
    np.add.at(inside, lo_m[band], 1)
    np.add.at(inside, hi_m[band], -1)
    outside = np.flatnonzero(np.cumsum(inside[:-1]) == 0)
    gained = np.concatenate([[0], np.cumsum(grown[band])])
    before = np.searchsorted(hi_m[band], outside, side="right")
    samples = np.empty(len(main.samples) + int(gained[-1]), dtype=np.complex128)
    samples[outside + gained[before]] = main.samples[outside]
    dest = np.repeat(lo_m[band] + gained[:-1] - (np.cumsum(kept) - kept), kept)
    samples[dest + np.arange(len(mixed))] = mixed
    first = np.flatnonzero(np.concatenate([[True], seg.last_in_stroke[:-1]]))
    shift = np.concatenate([[0], np.cumsum(grown)[:-1]])
    return _as_xy(samples), lo_m[first] + shift[first]


def _along(z: ComplexArray, counts: IntArray, m: IntArray) -> ComplexArray:
    """For each polyline of ``z`` (``counts`` points each, one after another), ``m`` points
    evenly spaced by arc length along it (its ends kept), all polylines' one after another.

    The numbers are those of ``np.interp`` on each polyline's own cumulative arc length and
    ``np.linspace`` (the arc lengths summed in the same order), without a loop over
    polylines but over the points of the longest.
    """
    n = len(counts)
    first = np.cumsum(counts) - counts
    step = np.abs(np.diff(z, prepend=z[:1]))
    # Each polyline's arc length from its own start, added point by point as np.cumsum does.
    s = np.zeros(len(z))
    order = np.argsort(-counts, kind="stable")
    longest = counts[order]
    for j in range(1, int(longest[0]) if n else 0):
        active = first[order[: int(np.searchsorted(-longest, -j, side="left"))]] + j
        s[active] = s[active - 1] + step[active]
    total = s[first + counts - 1]
    # np.linspace(0, total, m): k * (total / (m - 1)), the last exactly total.
    group = np.repeat(np.arange(n), m)
    k = np.arange(int(m.sum())) - np.repeat(np.cumsum(m) - m, m)
    div = np.maximum(m - 1, 1).astype(np.float64)
    step_u = total / div
    tiny = step_u == 0  # (np.linspace's way with denormal steps)
    u = np.where(tiny[group], k / div[group] * total[group], k * step_u[group])
    last = np.cumsum(m) - 1
    u[last] = total
    # np.interp: the last arc point at or below u in its own polyline (complex keys sort by
    # the polyline first, then the arc length).
    keys_s = np.repeat(np.arange(n), counts) + 1j * s
    j = np.searchsorted(keys_s, group + 1j * u, side="right") - 1
    end = (first + counts - 1)[group]
    j = np.minimum(j, end)
    nxt = np.minimum(j + 1, end)
    x0, x1 = s[j], s[nxt]
    at_point = (j == end) | (x0 == u)
    parts = []
    with np.errstate(divide="ignore", invalid="ignore"):
        for values in (z.real, z.imag):
            y0, y1 = values[j], values[nxt]
            slope = (y1 - y0) / (x1 - x0)
            res = slope * (u - x0) + y0
            bad = np.isnan(res)
            res[bad] = (slope * (u - x1) + y1)[bad]
            still = bad & np.isnan(res) & (y0 == y1)
            res[still] = y0[still]
            res[at_point] = y0[at_point]
            parts.append(res)
    out: ComplexArray = parts[0] + 1j * parts[1]  # (as the loop made it, signed zeros too)
    flat = (total <= 0)[group]
    out[flat] = z[first[group[flat]]]
    return out


class Rows(NamedTuple):
    """What a generator gives the sampler (see :data:`inbetweener.records.CURVES`): one row
    per drawn piece (its P1 and P2, whether it ends a stroke, its triangle), where its
    parameter runs (``warp_t``, the flatness warps ``warp_phi`` and each row's ``choice`` of
    them, ``t_end``), its curvature ``bound`` and whether it is ``straight``, and the curve
    as ``base + Σ weights(t)_k · offsets_k``, sampled within ``chord_tol``."""

    p1: ComplexArray
    p2: ComplexArray
    last: BoolArray
    triangle: IntArray
    warp_t: FloatArray
    warp_phi: FloatArray
    choice: IntArray
    t_end: FloatArray
    bound: FloatArray
    straight: BoolArray
    base: ComplexArray
    offsets: list[ComplexArray]
    weights: Callable[[FloatArray], list[FloatArray]]
    chord_tol: float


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


def rows_quadratic(seg: Segments, tri: Triangles, tol: float) -> Rows:
    """The parabola P1 Q P2 of each triangle."""
    p1, q, p2, _ = tri

    def weights(t: FloatArray) -> list[FloatArray]:
        return [2.0 * t * (1.0 - t), t * t]

    return _polynomial_rows(
        tri,
        tol,
        bound=2.0 * np.abs(p1 - 2.0 * q + p2),
        straight=_dist_to_segment(q, p1, p2) <= tol,
        base=p1,
        offsets=[q - p1, p2 - p1],
        weights=weights,
    )


def _polynomial_rows(
    tri: Triangles,
    tol: float,
    *,
    bound: FloatArray,
    straight: BoolArray,
    base: ComplexArray,
    offsets: list[ComplexArray],
    weights: Callable[[FloatArray], list[FloatArray]],
) -> Rows:
    """One row per triangle of a polynomial curve: its parameter runs evenly over [0, 1]."""
    p1, _, p2, last_in_stroke = tri
    return Rows(
        p1=p1,
        p2=p2,
        last=last_in_stroke,
        triangle=np.arange(len(p1)),
        warp_t=_UNIT,
        warp_phi=_UNIT[None, :],
        choice=np.zeros(len(p1), dtype=np.int64),
        t_end=np.ones(len(p1)),
        bound=bound,
        straight=straight,
        base=base,
        offsets=offsets,
        weights=weights,
        chord_tol=_CHORD_SHARE * tol,
    )


def _cubic_rows(tri: Triangles, tol: float, controls: tuple[ComplexArray, ComplexArray]) -> Rows:
    """The cubic Bézier P1 C1 C2 P2 of each triangle, given its inner controls."""
    p1, _, p2, _ = tri
    c1, c2 = controls

    def weights(t: FloatArray) -> list[FloatArray]:
        r = 1.0 - t
        return [3.0 * r * r * t, 3.0 * r * t * t, t * t * t]

    return _polynomial_rows(
        tri,
        tol,
        bound=6.0 * np.maximum(np.abs(p1 - 2 * c1 + c2), np.abs(c1 - 2 * c2 + p2)),
        straight=np.maximum(_dist_to_segment(c1, p1, p2), _dist_to_segment(c2, p1, p2)) <= tol,
        base=p1,
        offsets=[c1 - p1, c2 - p1, p2 - p1],
        weights=weights,
    )


def rows_cubic(seg: Segments, tri: Triangles, tol: float) -> Rows:
    """The cubic Hermite curve on Q (:func:`_hermite_controls`)."""
    return _cubic_rows(tri, tol, _hermite_controls(seg))


def rows_catmull_rom(seg: Segments, tri: Triangles, tol: float) -> Rows:
    """The uniform Catmull-Rom spline (:func:`_catmull_rom_controls`)."""
    return _cubic_rows(tri, tol, _catmull_rom_controls(seg))


def _draw(rows: Rows) -> _Drawn:
    """Sample every row (see :func:`smooth_segments`)."""
    p1, p2, last_in_stroke, row_triangle = rows.p1, rows.p2, rows.last, rows.triangle
    base, offsets, weights = rows.base, rows.offsets, rows.weights
    rate = np.sqrt(_SAFETY * rows.bound / (8.0 * rows.chord_tol))
    rate[rows.straight] = 0.0
    t, seg_of, seg_counts = _equidistribute(
        rows.warp_t, rows.warp_phi, rows.choice, rows.t_end, rate, last_in_stroke
    )
    samples = np.empty(len(t), dtype=np.complex128)
    # Evaluated in blocks that stay in the cache: whole-length temporaries would each cost
    # fresh memory (page faults) as much as the arithmetic itself.
    for lo in range(0, len(t), _BLOCK):
        block = slice(lo, lo + _BLOCK)
        idx = seg_of[block]
        out = samples[block]
        np.take(base, idx, out=out, mode="clip")
        for w, off in zip(weights(t[block]), offsets, strict=True):
            term = off.take(idx)
            term *= w
            out += term
    seg_start = np.cumsum(seg_counts) - seg_counts
    # Land exactly on every point: each segment's first sample is P1, a stroke's last is P2.
    samples[seg_start] = p1
    ends = np.flatnonzero(last_in_stroke)
    samples[seg_start[ends] + seg_counts[ends] - 1] = p2[ends]
    return _Drawn(samples, seg_start, seg_counts, row_triangle, last_in_stroke)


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


def _polylines(drawing: Drawing) -> tuple[FloatArray, IntArray]:
    """The points themselves, stroke by stroke (closed strokes back to their start)."""
    closed = np.array(drawing.closed)
    if not closed.any():
        return drawing.points, drawing.stroke_bounds[:, 0].copy()
    firsts = drawing.stroke_bounds[closed, 0]
    at = drawing.stroke_bounds[closed, 1] + 1
    pts = np.insert(drawing.points, at, drawing.points[firsts], axis=0)
    shift = np.concatenate([[0], np.cumsum(closed)[:-1]])
    return pts, drawing.stroke_bounds[:, 0] + shift


def _as_xy(values: ComplexArray) -> FloatArray:
    return np.ascontiguousarray(values).view(np.float64).reshape(-1, 2)


def _equidistribute(
    warp_t: FloatArray,
    warp_phi: FloatArray,
    choice: IntArray,
    t_end: FloatArray,
    rate: FloatArray,
    last_in_stroke: NDArray[np.bool_],
) -> tuple[FloatArray, IntArray, IntArray]:
    """Parameters at which to sample every segment so that no chord strays from its curve.

    A step h is safe where h²/8 · |curvature bound| ≤ tol, i.e. at a density of
    sqrt(bound/(8·tol)) samples per unit parameter. For every method that density factors
    into a per-segment ``rate`` times a shape φ'(t) common to all segments (one of a few,
    picked per segment by ``choice``), whose integral φ is tabulated piecewise linearly by
    ``warp_t`` and the rows of ``warp_phi``. A segment needs N = ceil(rate·φ(t_end)) steps,
    spread evenly in φ, so every step is at most the safe one: dense where the curve bends,
    sparse where it is straight. Returns the parameters, segment by segment (each from its P1
    at t = 0, plus one for P2 at a stroke's end), the segment of each sample, and the number
    of samples of each segment.
    """
    # Lay the warps end to end in one increasing table, each shifted past the one before.
    shift = np.concatenate([[0.0], np.cumsum(warp_phi[:-1, -1] + 1.0)])
    table_phi = (warp_phi + shift[:, None]).ravel()
    table_t = np.tile(warp_t, len(warp_phi))
    phi_end = (
        np.interp(t_end, warp_t, warp_phi[0])
        if len(warp_phi) == 1
        else np.choose(choice, [np.interp(t_end, warp_t, w) for w in warp_phi])
    )
    with np.errstate(over="ignore", invalid="ignore"):
        n_steps = np.maximum(np.ceil(rate * phi_end), 1.0)
    total = float(np.sum(n_steps))
    if not np.isfinite(total) or total > MAX_SAMPLES:
        much = "more than 10^300" if not np.isfinite(total) else f"{total:,.0f}"
        raise OptionError(
            f"tolerance: the curves would take {much} samples (at most {MAX_SAMPLES:,}); "
            "choose a coarser tolerance"
        )
    seg_counts = n_steps.astype(np.int64) + last_in_stroke
    seg_start = np.cumsum(seg_counts) - seg_counts
    seg_of = np.repeat(np.arange(len(seg_counts)), seg_counts)
    # Sample k overall is sample j = k − start of its segment: φ = j·step + shift, written
    # as k·step + (shift − start·step) so that it takes two gathers, not three.
    step = phi_end / n_steps
    offset = -seg_start * step
    if len(warp_phi) > 1:
        offset += shift[choice]
    phi = np.arange(int(seg_counts.sum()), dtype=np.float64)
    phi *= step.take(seg_of)
    phi += offset.take(seg_of)
    return np.interp(phi, table_phi, table_t), seg_of, seg_counts


def smooth(
    drawing: Drawing, *, method: Method = DEFAULT_METHOD, tolerance: float = 0.05
) -> list[FloatArray]:
    """One polyline per stroke, through every point, within ``tolerance`` of the exact curve.

    SPEC section 3. Each polyline is an (N, 2) array that starts on the stroke's first point,
    passes exactly through every point and ends on its last point (closed strokes end on
    their first point again). ``tolerance`` is in the drawing's own units.
    """
    samples, offsets = smooth_segments(drawing, method=method, tolerance=tolerance)
    return np.split(samples, offsets[1:])
