"""Automatic correspondence, measured: Type I inbetweens of keys drawn "separately".

For several random shufflings of the face in tests/align_scenario.py (strokes shuffled, open
strokes reversed, loops restarted and reversed, other point counts), under a known motion
(turned 40°, scaled 1.25, moved, with the mouth bending), the keys are aligned with
``align(a, b, auto=True)`` and inbetweened with ``type1`` along the true paths of the tip
and base. Each frame is compared with the true shape (chamfer distance between smoothed
polylines, as a share of the figure's size in that frame), and so is a linear blend.

    PYTHONPATH=src python3 benchmarks/bench_align.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Literal

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from inbetweener import align, type1

from align_scenario import Motion, chamfer, dense, keys


def measure(seed: int, motion: Motion, m: int = 12) -> tuple[float, float, float, float]:
    """Worst mean and max chamfer distance over the frames (share of the figure's size),
    for the similarity inbetweens and for a linear blend; and the alignment time."""
    a, b, _ = keys(motion, np.random.default_rng(seed))
    t0 = time.perf_counter()
    al = align(a, b, auto=True)
    seconds = time.perf_counter() - t0
    start, end = al.start, al.end
    tip = int(np.argmax(np.hypot(*(start.points - start.points[0]).T)))
    lams = np.arange(m + 1) / m
    tip_path = np.array([motion(start.points[[tip]], lam)[0] for lam in lams])
    base_path = np.array([motion(start.points[[0]], lam)[0] for lam in lams])
    worst = [0.0, 0.0, 0.0]
    methods: tuple[tuple[Literal["similarity", "linear"], int], ...] = (
        ("similarity", 0),
        ("linear", 2),
    )
    for method, slot in methods:
        frames = type1(
            start, end, tip=tip, base=0, tip_path=tip_path, base_path=base_path, method=method
        )
        for j, lam in enumerate(lams):
            size = 200.0 * motion.scale**lam
            truth = dense(start.with_points(motion(start.points, lam)))
            mean, most = chamfer(dense(frames[j]), truth)
            worst[slot] = max(worst[slot], mean / size)
            if slot == 0:
                worst[1] = max(worst[1], most / size)
    return worst[0], worst[1], worst[2], seconds


def main() -> None:
    motion = Motion()
    rows = [measure(seed, motion) for seed in range(20)]
    arr = np.array(rows)
    print(f"20 shufflings, motion {motion}")
    print(
        f"  Type I (auto-aligned): worst frame chamfer mean {100 * arr[:, 0].max():.3f}% "
        f"(median over shufflings {100 * np.median(arr[:, 0]):.3f}%), "
        f"worst max distance {100 * arr[:, 1].max():.2f}% of the figure's size"
    )
    print(
        f"  linear blend (same alignment): worst frame chamfer mean "
        f"{100 * arr[:, 2].max():.2f}% (median {100 * np.median(arr[:, 2]):.2f}%)"
    )
    print(f"  align(auto=True): median {1000 * np.median(arr[:, 3]):.0f} ms per pair of keys")


if __name__ == "__main__":
    main()
