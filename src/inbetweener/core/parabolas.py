"""The parabola through each three points of a smooth run (SPEC section 2, the paper's
Figure 8): its two tangent meets as offsets from the segments' midpoints, whether it may be
used, and the hairpin fade (the rules of :mod:`.tangents`). Computed block by block in
reused buffers (:class:`_Work`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._types import BoolArray, ComplexArray, FloatArray

__all__ = ["HAIRPIN_BAND", "REACH", "as_complex"]


# A middle point whose projection falls within this fraction of a chord end (or outside the
# chord) makes its parabola degenerate: one tangent meet is at infinity (on the end) or the
# parabola visits the points out of order (beyond it).
_EDGE = 1e-9
# How far from its segment's midpoint, in segment lengths, a parabola's tangent meet counts
# fully (it fades out up to twice as far). A circular arc of angle θ drawn as one segment of
# length L has its tangents meet (L/2)·tan(θ/2) from the midpoint: 1.5 lengths is an arc of
# 2·atan(3) ≈ 143°, more than a smooth run turns between two read points (the coarsest
# segment of the bundled examples reaches 1.03). The paper's parabolas go past it when a
# middle point projects near an end of its chord, where the parabola becomes a narrow spike
# and its meet runs off to infinity (thousands of lengths for nearly collinear points).
REACH = 1.5
# A parabola counts fully while its middle point projects at least this share of the chord
# away from both ends, and fades linearly to nothing at an end (the hairpin rule, above).
# Below _TAME_LO, so the fast path of two tame parabolas is untouched.
HAIRPIN_BAND = 0.1
# Middle points projecting inside this part of the chord give both meets within REACH
# (|off| ≤ (ρ/2)·|segment| for L -> M and ≤ |segment|/(2ρ) for M -> R, ρ = s/(1 − s)): the
# fast path needs no distances there.
_TAME_LO = 1.0 / (1.0 + 2.0 * REACH)
_TAME_HI = 2.0 * REACH / (1.0 + 2.0 * REACH)
assert _TAME_HI == 1.0 - _TAME_LO  # the band is symmetric (used in _parabolas)
# Points per block: a block's temporaries (a few hundred kB) stay in the cache.
_BLOCK = 8192


def as_complex(points: FloatArray) -> ComplexArray:
    """An (n, 2) float64 array seen as n complex numbers x + iy (a copy only if needed)."""
    return np.ascontiguousarray(points, dtype=np.float64).view(np.complex128)[:, 0]


class _ParabolaArrays(NamedTuple):
    """Per middle point: the offsets of its parabola's two meets, and the flags."""

    off_in: ComplexArray
    off_out: ComplexArray
    ok: BoolArray
    tame: BoolArray
    edge: FloatArray  # the hairpin fade: 1 inside the chord, 0 at and beyond its ends

    def part(self, lo: int, hi: int) -> _ParabolaArrays:
        """Views of the entries lo..hi-1."""
        return _ParabolaArrays(
            self.off_in[lo:hi],
            self.off_out[lo:hi],
            self.ok[lo:hi],
            self.tame[lo:hi],
            self.edge[lo:hi],
        )


class _Work:
    """Scratch buffers for one block of ``size`` points, reused by every block of a call.

    At 100,000 points, fresh temporaries for each step cost page faults that took longer
    than the arithmetic (the system time of a call was most of its time).
    """

    def __init__(self, size: int, *, points: bool = False) -> None:
        c, f, b = np.complex128, np.float64, np.bool_
        self.chord, self.w, self.k = (np.empty(size, c) for _ in range(3))
        self.oms, self.ratio, self.wf = (np.empty(size, f) for _ in range(3))
        # The mend runs after the parabolas: it reuses their temporaries' memory, so that
        # a block's buffers stay in the cache.
        self.half, self.pull, self.term = self.chord, self.w, self.k
        self.reach, self.wb = self.oms, self.ratio
        self.flag, self.both, self.full = (np.empty(size, b) for _ in range(3))
        # With ``points``: the parabolas of a block's points (one more than its segments).
        m = size + 1 if points else 0
        self.usable = np.empty(m, b)
        self.par = _ParabolaArrays(
            np.empty(m, c), np.empty(m, c), np.empty(m, b), np.empty(m, b), np.empty(m, f)
        )


def _parabolas(
    z_l: ComplexArray,
    z_m: ComplexArray,
    z_r: ComplexArray,
    usable: BoolArray,
    *,
    out: _ParabolaArrays | None = None,
    work: _Work | None = None,
) -> _ParabolaArrays:
    """The parabola through L, M, R (axis perpendicular to LR) for each middle point M.

    It serves two segments (SPEC section 2): it is the forward parabola of L -> M and the
    backward parabola of M -> R. In the chord's frame (L at 0, R at 1) M sits at
    w = (M − L)/(R − L) = s + ih and the parabola is v = a·u·(u − 1), a = h/(s(s − 1)).
    Its tangents at u1 and u2 meet at u = (u1 + u2)/2, v = a(u1·u2 − (u1 + u2)/2); hence

    - tangents at L and M (for L -> M):  u + iv = s/2 + i·h/(2(1 − s)),
    - tangents at M and R (for M -> R):  u + iv = (s + 1)/2 + i·h/(2s).

    Since M = L + (R − L)(s + ih), these points are the segments' midpoints plus
    k·ρ and k/ρ, with k = i·h·(R − L)/2 and ρ = s/(1 − s). The two offsets are returned
    (``off_in`` for L -> M, ``off_out`` for M -> R), with ``ok`` False where the parabola may
    not be used or is degenerate:

    - L = R: there is no chord;
    - M projects onto a chord end (s = 0 or 1, within ``_EDGE``): one of the two meets is
      at infinity (the parabola is a vertical line there);
    - M projects beyond a chord end (s < 0 or s > 1, a hairpin): both meets are finite,
      but the parabola visits the points out of order along its axis (L, R, M for s > 1:
      it passes R before reaching M), so the arc it gives L -> M runs through R and swings
      across the chord LR. Our rule, not the paper's: such a parabola is not used.

    Close to a chord end (s → 0 or 1) one meet runs off towards infinity: the parabola is a
    narrow spike. :func:`_combine` bounds that (``REACH``). ``tame`` marks the usable
    parabolas whose two meets are certainly within ``REACH`` (``_TAME_LO ≤ s ≤ _TAME_HI``).
    Results go into ``out`` when given, the temporaries into ``work``'s buffers.
    """
    n = len(z_m)
    if out is None:
        out = _ParabolaArrays(
            np.empty(n, np.complex128),
            np.empty(n, np.complex128),
            np.empty(n, bool),
            np.empty(n, bool),
            np.empty(n, np.float64),
        )
    off_in, off_out, ok, tame, edge = out
    w_ = _Work(n) if work is None else work
    chord, w, k = w_.chord[:n], w_.w[:n], w_.k[:n]
    one_minus_s, ratio, flag = w_.oms[:n], w_.ratio[:n], w_.flag[:n]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # Written with out= into buffers reused block after block: at 100,000 points,
        # fresh temporaries (page faults) cost as much as the arithmetic.
        np.subtract(z_r, z_l, out=chord)
        np.subtract(z_m, z_l, out=w)
        np.divide(w, chord, out=w)
        s, h = w.real, w.imag
        np.subtract(1.0, s, out=one_minus_s)
        np.multiply(h, 0.5j, out=k)  # k = i·h·(R − L)/2
        np.multiply(k, chord, out=k)
        np.multiply(k, np.divide(s, one_minus_s, out=ratio), out=off_in)
        np.multiply(k, np.divide(one_minus_s, s, out=ratio), out=off_out)
        # min(s, 1 − s): 1 − s is exact for s in [1/2, 1], so s ≤ _TAME_HI = 1 − _TAME_LO
        # is 1 − s ≥ _TAME_LO here. NaN (L = R) fails every comparison.
        np.minimum(s, one_minus_s, out=edge)
        np.greater(edge, _EDGE, out=ok)
        ok &= usable
        # Finite inputs and s inside the chord give finite offsets; only overflow (points
        # near the float range's end) is left to catch. Both ratios are finite here
        # (s and 1 − s within (_EDGE, 1)).
        ok &= np.isfinite(k, out=flag)
        np.greater_equal(edge, _TAME_LO, out=tame)
        tame &= ok
        # The hairpin fade: fmax first (a NaN s gives 0), then min(10·m, 1) where usable and
        # min(10·m, 0) = 0 elsewhere; no masked writes (slow on rough drawings).
        np.fmax(edge, 0.0, out=edge)
        edge *= 1.0 / HAIRPIN_BAND
        np.minimum(edge, ok, out=edge)
    return out
