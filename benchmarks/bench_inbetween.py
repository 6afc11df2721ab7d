"""Benchmark of inbetweening (issue 3): Type I on 10,000 points for 240 frames.

Run:  python benchmarks/bench_inbetween.py

Compared with a per-frame Python loop (one vectorised frame at a time) in the same run.
"""

from __future__ import annotations

import numpy as np

import common  # noqa: F401  (one thread before numpy loads)
from common import best_time, report, size, wiggly_drawing
from inbetweener import Drawing, type1


def per_frame_loop(
    s: Drawing, e: Drawing, tip: int, base: int, tp: np.ndarray, bp: np.ndarray
) -> np.ndarray:
    """SPEC section 4 frame by frame: each frame is computed with numpy over the points."""
    zs = s.points[:, 0] + 1j * s.points[:, 1]
    ze = e.points[:, 0] + 1j * e.points[:, 1]
    p = tp[:, 0] + 1j * tp[:, 1]
    q = bp[:, 0] + 1j * bp[:, 1]
    m = len(p) - 1
    out = np.empty((m + 1, len(zs)), dtype=np.complex128)
    for j in range(m + 1):
        a_s = (p[j] - q[j]) / (zs[tip] - zs[base]) * (zs - zs[base]) + q[j]
        a_e = (p[j] - q[j]) / (ze[tip] - ze[base]) * (ze - ze[base]) + q[j]
        out[j] = ((m - j) * a_s + j * a_e) / m
    return out


def main() -> None:
    n, frames = size(10_000, 500), size(240, 24)
    s = wiggly_drawing(n, seed=3)
    angle = 0.8
    rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    e = s.with_points(s.points @ rot.T * 1.2 + [300.0, -40.0])
    tip, base = 0, n - 1
    u = np.linspace(0, 1, frames)[:, None]
    tp = (1 - u) * s.points[tip] + u * e.points[tip] + np.sin(np.pi * u) * [0, 80]
    bp = (1 - u) * s.points[base] + u * e.points[base]

    fast = type1(s, e, tip=tip, base=base, tip_path=tp, base_path=bp)
    slow = per_frame_loop(s, e, tip, base, tp, bp)
    np.testing.assert_allclose(fast.complex, slow, rtol=1e-9, atol=1e-6)

    t_fast = best_time(
        lambda: type1(s, e, tip=tip, base=base, tip_path=tp, base_path=bp), repeat=15
    )
    t_loop = best_time(lambda: per_frame_loop(s, e, tip, base, tp, bp), repeat=5)
    pf = n * frames
    report(
        f"type1, {n:,} points x {frames} frames (one core)",
        [
            ("vectorised (one broadcast)", pf / t_fast / 1e6, "million point-frames/s"),
            ("per-frame Python loop", pf / t_loop / 1e6, "million point-frames/s"),
            ("ratio", t_loop / t_fast, "x"),
        ],
    )


if __name__ == "__main__":
    main()
