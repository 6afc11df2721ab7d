"""Shared tangents at smooth joints: the control triangles of ``"analog_smooth"``.

Ours, beyond the paper (SPEC section 2: "a variant with one shared tangent direction per
smooth point, on the same analog response, is ours"). The paper's rule sets each segment's
Q on its own (:mod:`inbetweener.core.tangents`), so the curve may turn at a smooth point.
Here the segments meeting at a smooth joint share one tangent direction, and each segment
gets a control triangle (or two) on those directions; the curve itself is still the paper's
analog response on each triangle (SPEC section 3), sampled by the same machinery.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._types import ComplexArray, FloatArray, IntArray
from .drawing import Drawing
from .tangents import REACH, Segments, Triangles, drawn_segments, unit_vectors

__all__ = [
    "HAIRPIN_SUM",
    "LANDED_FRONT",
    "SharedTriangles",
    "direct_weights",
    "shared_directions",
    "shared_tangent_triangles",
    "shared_triangles",
]


# A shared-tangent meet must lie at least this many segment lengths in front of each end: one
# closer to an end bends the curve sharply there (at the limit, a tangent line through the
# other end puts the meet on it, and the curve leaves that end along its chord).
_FRONT = 0.1
# ``"analog_landed"`` asks more: a meet within 0.3 segment lengths of an end makes a thin
# triangle whose curve folds round the point within a pixel or two (Pip's elbow in
# examples/wave.json: Q 1.6 px past the point on a 15 px segment); two triangles round it.
LANDED_FRONT = 0.3


def _cross(u: ComplexArray, v: ComplexArray) -> FloatArray:
    """u × v for complex numbers seen as 2D vectors."""
    return np.asarray(u.real * v.imag - u.imag * v.real, dtype=np.float64)


# Where the two unit tangents at a joint nearly cancel (a hairpin), the shared direction is
# undefined: it counts fully while their sum is at least this long, and fades linearly to
# nothing (each segment's own tangent) as the sum shrinks to zero, so a point dragged
# through the rule moves the curve a little, not by a jump.
HAIRPIN_SUM = 0.2


def shared_directions(seg: Segments, n: int) -> tuple[ComplexArray, FloatArray]:
    """One unit tangent direction per point, shared by the segments arriving and leaving.

    At a smooth joint it is the bisector of the paper's two tangents there (SPEC section 2):
    the unit direction P − Q of the segment arriving plus the unit direction Q' − P of the
    segment leaving. Where the two (nearly) cancel (a hairpin: the curve turns back on
    itself) or the point is no smooth joint (a corner, a stroke end), the second result (how
    much the shared direction counts, 0 to 1) is 0 and each segment keeps its own tangent
    there; it fades in as the two tangents' sum grows to ``HAIRPIN_SUM``. Where one of the
    two segments has no length, the other's direction serves.
    """
    arriving = np.zeros(n, dtype=np.complex128)
    leaving = np.zeros(n, dtype=np.complex128)
    arriving[seg.b] = unit_vectors(seg.p2 - seg.q)
    leaving[seg.a] = unit_vectors(seg.q - seg.p1)
    joint = np.zeros(n, dtype=bool)
    joint[seg.a] = seg.back_ok
    joint[seg.b] |= seg.fwd_ok
    total = arriving + leaving
    # The threshold is on a sum of unit vectors: it does not depend on the drawing's scale.
    weight = np.where(joint, np.clip(np.abs(total) / HAIRPIN_SUM, 0.0, 1.0), 0.0)
    return np.where(weight > 0, unit_vectors(total), 0.0), weight


def direct_weights(
    alpha: FloatArray,
    beta: FloatArray,
    meet: ComplexArray,
    mid: ComplexArray,
    length: FloatArray,
    front: float,
) -> FloatArray:
    """How fully a segment may be drawn as one triangle on its meet (1) rather than as two
    (0): the meet at least 1.5·``front`` segment lengths in front of both ends and within
    0.75·``REACH`` of the midpoint counts fully; it fades linearly to 0 at ``front`` lengths
    and at ``REACH``. Ours: a rule that switched at once made a curve jump when a point was
    dragged through it (0.117 units for a 5e-10 degree turn of a neighbour)."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        wa = np.clip((alpha / length - front) / (0.5 * front), 0.0, 1.0)
        wb = np.clip((beta / length - front) / (0.5 * front), 0.0, 1.0)
        wn = np.clip((REACH - np.abs(meet - mid) / length) / (0.25 * REACH), 0.0, 1.0)
        w = wa * wb * wn
    return np.where(np.isfinite(w) & np.isfinite(meet) & (length > 0), w, 0.0)  # fmt: skip


class SharedTriangles(NamedTuple):
    """:func:`shared_tangent_triangles` with, per row, its segment, and per segment how
    fully it is drawn as one triangle (its band: 0 < weight < 1)."""

    triangles: Triangles
    segment: IntArray
    weight: FloatArray


def shared_tangent_triangles(
    drawing: Drawing,
    *,
    segments: Segments | None = None,
    front: float = _FRONT,
    band: str = "split",
) -> Triangles:
    """The control triangles of ``"analog_smooth"`` (see :func:`shared_triangles`)."""
    return shared_triangles(drawing, segments=segments, front=front, band=band).triangles


def shared_triangles(
    drawing: Drawing,
    *,
    segments: Segments | None = None,
    front: float = _FRONT,
    band: str = "split",
) -> SharedTriangles:
    """Control triangles with one tangent direction shared at every smooth joint.

    The ``"analog_smooth"`` generator (ours, beyond the paper; SPEC section 2 allows "a
    variant with one shared tangent direction per smooth point, on the same analog
    response"). The paper sets each segment's Q on its own, so the curve arriving at a
    smooth point and the curve leaving it may differ in direction (about 6° at every point
    of a regular octagon). Here every smooth joint (a ``smooth`` point, or the start and end
    of a closed stroke) gets the direction of :func:`shared_directions`; corners and stroke
    ends keep the paper's tangent (P1 -> Q and Q -> P2 of the segment's own Q). Then each
    segment with a shared direction at either end is drawn so that it leaves P1 along d1
    and arrives at P2 along d2:

    1. One triangle, where the tangent lines P1 + α·d1 and P2 − β·d2 meet in front of
       both ends (α, β ≥ 1.5·``front`` segment lengths, ``front`` 0.1 by default) within
       0.75·``REACH`` segment lengths of the segment's midpoint: Q is the meet. Where the
       paper's own tangents already agree, this is the paper's Q.
    2. Otherwise (the lines are parallel, meet behind an end, as for an S-shaped segment
       whose tangents point to the same side of its chord, or meet too far away, for a
       segment that turns by nearly 180°) the segment is drawn as two analog triangles
       sharing a joint J, as a biarc is: Q_a = P1 + λ·d1, Q_b = P2 − λ·d2 and J their
       midpoint. Both halves arrive at and leave J along Q_a -> Q_b, so J is smooth too,
       whatever λ > 0. λ is the equal-tangent length of circular biarcs, the positive root
       of |Q_b − Q_a| = 2λ, capped at ``REACH`` segment lengths (also when there is no
       positive root, as when both directions point back along the chord).

    Between the two (:func:`direct_weights` between 0 and 1) a segment is in its band: drawn
    as one triangle where ``band`` is "direct", as two where it is "split"; the drawn curve
    blends the two (:func:`inbetweener.core.smooth.smooth_segments`).

    So the turn at every smooth joint is zero, save hairpins and repeated points (where
    there is no shared direction). Segments with no smooth joint keep the paper's Q. The
    triangles come in drawing order, the two halves of a split segment one after the other.
    ``segments``, when given, are the drawing's :func:`drawn_segments` (computed once).
    """
    seg = drawn_segments(drawing) if segments is None else segments
    d, weight = shared_directions(seg, len(drawing))
    p1, p2, q = seg.p1, seg.p2, seg.q.copy()
    c = p2 - p1
    length = np.abs(c)
    with np.errstate(invalid="ignore"):
        chord_dir = np.where(length > 0, c / np.where(length > 0, length, 1.0), 0.0)
    own1, own2 = unit_vectors(q - p1), unit_vectors(p2 - q)
    # A segment whose own control sits on an end (no direction there) runs along its chord.
    own1 = np.where(own1 != 0, own1, chord_dir)
    own2 = np.where(own2 != 0, own2, chord_dir)
    w1, w2 = weight[seg.a], weight[seg.b]
    s1, s2 = w1 > 0, w2 > 0
    # Own and shared directions are within 90° of each other (the shared one bisects the
    # own one and its neighbour's): their blend never cancels.
    t1 = unit_vectors(w1 * d[seg.a] + (1.0 - w1) * own1)
    t2 = unit_vectors(w2 * d[seg.b] + (1.0 - w2) * own2)
    bent = (s1 | s2) & (length > 0)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        den = _cross(t1, t2)
        alpha = _cross(c, t2) / den
        beta = _cross(t1, c) / den
        meet = p1 + alpha * t1
    fully = np.where(bent, direct_weights(alpha, beta, meet, 0.5 * (p1 + p2), length, front), 0.0)
    direct = bent & ((fully >= 1.0) | ((fully > 0.0) & (band == "direct")))
    # Both directions along the chord: a straight segment.
    straight = bent & (np.abs(t1 - chord_dir) <= 1e-12) & (np.abs(t2 - chord_dir) <= 1e-12)
    fully = np.where(straight, 1.0, fully)
    q = np.where(direct, meet, q)
    q = np.where(straight, 0.5 * (p1 + p2), q)
    split = np.flatnonzero(bent & ~direct & ~straight)
    last = seg.last_in_stroke
    weight = np.where(bent, fully, 1.0)
    if len(split) == 0:
        return SharedTriangles(Triangles(p1, q, p2, last), np.arange(len(p1)), weight)
    qa, j, qb = _biarc(p1[split], t1[split], p2[split], t2[split])
    # Each split segment becomes two rows: P1 Q_a J, then J Q_b P2.
    at = split + 1
    q[split] = qa
    p2_new = p2.copy()
    p2_new[split] = j
    last_new = last.copy()
    last_new[split] = False
    return SharedTriangles(
        Triangles(
            np.insert(p1, at, j),
            np.insert(q, at, qb),
            np.insert(p2_new, at, p2[split]),
            np.insert(last_new, at, last[split]),
        ),
        np.insert(np.arange(len(p1)), at, split),
        weight,
    )


def _biarc(
    p1: ComplexArray, t1: ComplexArray, p2: ComplexArray, t2: ComplexArray
) -> tuple[ComplexArray, ComplexArray, ComplexArray]:
    """Q_a, J, Q_b of two triangles from P1 (along unit t1) to P2 (along unit t2), smooth at J.

    |Q_b − Q_a| = 2λ with Q_a = P1 + λ·t1, Q_b = P2 − λ·t2 reads
    (4 − |t1 + t2|²)·λ² + 2λ·Re(c̄·(t1 + t2)) − |c|² = 0 (c = P2 − P1), whose positive root
    λ = |c|² / (Re(c̄·(t1 + t2)) + sqrt(Re(…)² + (4 − |t1 + t2|²)·|c|²)) is taken where it
    exists; λ is capped at ``REACH``·|c|.
    """
    c = p2 - p1
    cc = (c.real * c.real) + (c.imag * c.imag)
    tsum = t1 + t2
    lead = np.maximum(4.0 - np.abs(tsum) ** 2, 0.0)
    lin = (c.conjugate() * tsum).real
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = lin + np.sqrt(lin * lin + lead * cc)
        lam = np.where(denom > 0, cc / denom, np.inf)
    lam = np.minimum(lam, REACH * np.sqrt(cc))
    qa = p1 + lam * t1
    qb = p2 - lam * t2
    return qa, 0.5 * (qa + qb), qb
