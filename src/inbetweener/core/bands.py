"""The joints' bands (:mod:`.joints`): a segment between one control triangle and two is drawn
both ways and the two blended, resampled evenly along their arc, so that the curve moves
continuously through the rule.
"""

from __future__ import annotations

import numpy as np

from .._types import ComplexArray, FloatArray, IntArray
from .sampling import _as_xy, _Drawn
from .tangents import Segments

__all__: list[str] = []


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
