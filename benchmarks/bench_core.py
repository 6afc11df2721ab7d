"""Benchmark of the foundation (issue 2): tangent_controls and smooth() on 100,000 points.

Run:  python benchmarks/bench_core.py

Each figure is compared with a straightforward per-segment Python loop measured in the
same run, so the ratio is meaningful on a shared, noisy machine.
"""

from __future__ import annotations

import numpy as np

import common  # noqa: F401  (sets one thread before numpy loads)
from common import best_time, report, size, wiggly_drawing
from inbetweener import Drawing, smooth, tangent_controls
from inbetweener.core.curves import analog_tail_parameter
from inbetweener.core.tangents import HAIRPIN_BAND, REACH

TOL = 0.01


def loop_tangent_controls(d: Drawing) -> np.ndarray:
    """SPEC section 2 written the plain way: one segment at a time (with our bounds: a meet
    is faded out between REACH and 2·REACH segment lengths from the midpoint, and as its
    middle point projects within HAIRPIN_BAND of the chord's ends)."""
    z = [complex(x, y) for x, y in d.points.tolist()]
    codes = d.codes.tolist()
    out = np.full((len(z) - 1, 2), np.nan)

    def parabola(left: complex, m: complex, r: complex, into: bool) -> tuple[complex, float] | None:
        chord = r - left
        if chord == 0:
            return None
        w = (m - left) / chord
        s, h = w.real, w.imag
        if not 1e-9 < s < 1 - 1e-9:
            return None
        u = complex(0.5 * s, h / (2 * (1 - s))) if into else complex(0.5 * (s + 1), h / (2 * s))
        return left + chord * u, min(max(min(s, 1 - s) / HAIRPIN_BAND, 0.0), 1.0)

    for i in range(len(z) - 1):
        if codes[i] == 3:
            continue
        mid, length = 0.5 * (z[i] + z[i + 1]), abs(z[i + 1] - z[i])
        pull, weights = 0j, 0.0
        for q in (
            parabola(z[i - 1], z[i], z[i + 1], into=False) if codes[i] == 1 else None,
            parabola(z[i], z[i + 1], z[i + 2], into=True) if codes[i + 1] == 1 else None,
        ):
            if q is not None and length > 0:
                at, edge = q
                w = min(max(2.0 - abs(at - mid) / (REACH * length), 0.0), 1.0) * edge
                pull, weights = pull + w * (at - mid), weights + w
        c = mid + pull / max(weights, 1.0)
        out[i] = c.real, c.imag
    return out


def loop_smooth(d: Drawing) -> int:
    """smooth()'s analog sampling written the plain way: one segment at a time.

    Same bounds, same warp, same samples (the count is checked against smooth()).
    """
    from inbetweener.core import sampling
    from inbetweener.core import smooth_analog as sm
    from inbetweener.core.tangents import drawn_segments

    seg = drawn_segments(d)
    total = 0
    chord_tol = 0.75 * TOL
    for p1, q, p2, last in zip(seg.p1, seg.q, seg.p2, seg.last_in_stroke, strict=True):
        e1, e2 = p1 - p2, q - p2
        d1, d2 = abs(e1), abs(e2)
        t_end = float(analog_tail_parameter(0.25 * TOL / max(d1, d2)))
        det = (e1.conjugate() * e2).imag
        frob = d1 * d1 + d2 * d2
        sigma = np.sqrt(0.5 * (frob + np.sqrt(max(frob * frob - 4 * det * det, 0.0))))
        if (e1.conjugate() * e2).real > d2 * d2 and abs(q - p1) > 0:
            flat = abs(det) / abs(q - p1)
        else:
            flat = d2
        needs = [
            np.sqrt(b) * np.interp(t_end, sm._ANALOG_BREAKS, w)
            for b, w in zip((sigma, flat), sm._ANALOG_WARPS, strict=True)
        ]
        k = int(np.argmin(needs))
        rate = np.sqrt((sigma, flat)[k] / (8 * chord_tol))
        if sampling._dist_to_segment(np.array([q]), np.array([p1]), np.array([p2]))[0] <= TOL:
            rate = 0.0
        phi_end = np.interp(t_end, sm._ANALOG_BREAKS, sm._ANALOG_WARPS[k])
        n = max(1, int(np.ceil(rate * phi_end)))
        phi = np.arange(n + int(last)) * (phi_end / n)
        t = np.interp(phi, sm._ANALOG_WARPS[k], sm._ANALOG_BREAKS)
        e = np.exp(-t)
        a_, b_ = (1 + t) * e, t * t * (0.5 + t / 6) * e
        pts = p2 + a_ * e1 + b_ * e2
        pts[0] = p1
        if last:
            pts[-1] = p2
        total += len(pts)
    return total


def main() -> None:
    d = wiggly_drawing(size(100_000, 3_000))
    n = len(d)
    t_vec = best_time(lambda: tangent_controls(d), repeat=40)
    t_loop = best_time(lambda: loop_tangent_controls(d), repeat=2)
    np.testing.assert_allclose(loop_tangent_controls(d), tangent_controls(d), rtol=1e-9, atol=1e-9)

    samples = sum(len(line) for line in smooth(d, method="analog", tolerance=TOL))
    s_vec = best_time(lambda: smooth(d, method="analog", tolerance=TOL), repeat=20)
    loop_samples = loop_smooth(d)
    assert loop_samples == samples, (loop_samples, samples)
    s_loop = best_time(lambda: loop_smooth(d), repeat=2)

    report(
        f"tangent_controls, {n:,} points (one core)",
        [
            ("vectorised", n / t_vec / 1e6, "million points/s"),
            ("per-segment Python loop", n / t_loop / 1e6, "million points/s"),
            ("ratio", t_loop / t_vec, "x"),
        ],
    )
    report(
        f"smooth(method='analog', tolerance={TOL}), {n:,} points (one core)",
        [
            ("output samples", samples, ""),
            ("vectorised", samples / s_vec / 1e6, "million samples/s"),
            ("per-segment Python loop", loop_samples / s_loop / 1e6, "million samples/s"),
            ("ratio", (samples / s_vec) / (loop_samples / s_loop), "x"),
        ],
    )
    for method in ("analog_smooth", "quadratic", "cubic", "catmull_rom"):
        m_samples = sum(len(line) for line in smooth(d, method=method, tolerance=TOL))
        m_time = best_time(lambda m=method: smooth(d, method=m, tolerance=TOL))  # type: ignore[misc]
        print(f"  {method:<13} {m_samples:>10,} samples  {m_samples / m_time / 1e6:8.2f} M/s")


if __name__ == "__main__":
    main()
