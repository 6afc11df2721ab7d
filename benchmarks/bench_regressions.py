"""Issue 22's two regressions since commit 17cfee0, measured against an older tree in one run.

Run:  python benchmarks/bench_regressions.py [--repeat 5] [--against OLD/src]

- Type I on 10,000 points x 241 frames with given tip and base paths (the shot of
  bench_inbetween.py), in million point-frames per second;
- ``tangent_controls`` on 100,000 points of a random walk (its own seed: many nearly
  collinear and doubled-back triples, where the bounded meet and the hairpin rule act), in
  million points per second.

Each measure runs in a fresh process (``PYTHONPATH`` set to the tree's ``src``), best of a
few calls there. With ``--against OLD/src`` (another checkout: ``git worktree add OLD
17cfee0``) the processes of this tree and the other alternate, round by round, so both see
the same minutes of a noisy machine; the ratios printed are this tree's rate over the
other's (above 1: this tree is faster).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

import common
from common import ORIGINAL_ENV, QUICK, Runs, load, report, run_process, size
from inbetweener import Drawing, tangent_controls, type1

HERE_SRC = Path(__file__).resolve().parent.parent / "src"
MEASURES = ("type1", "tangents")
WALK_SEED = 2217


TYPE1_POINTS, TYPE1_FRAMES, WALK_POINTS = size(10_000, 500), size(241, 25), size(100_000, 5_000)


def random_walk(n: int) -> Drawing:
    """n points of a Gaussian random walk, one smooth stroke: many near-degenerate triples."""
    rng = np.random.default_rng(WALK_SEED)
    pts = np.cumsum(rng.normal(0.0, 4.0, (n, 2)), axis=0)
    codes = np.ones(n, dtype=np.int8)
    codes[0], codes[-1] = 0, 3
    return Drawing.from_arrays(pts, codes)


def _best(fn: Callable[[], object], calls: int) -> tuple[float, float]:
    """The best wall and best CPU (this thread's) seconds of ``calls`` calls."""
    wall = cpu = float("inf")
    for _ in range(1 if QUICK else calls):
        w0, c0 = time.perf_counter(), time.thread_time()
        fn()
        cpu = min(cpu, time.thread_time() - c0)
        wall = min(wall, time.perf_counter() - w0)
    return wall, cpu


def child(measure: str, calls: int) -> None:
    """Time one measure in this process (the tree on PYTHONPATH); print the rates as JSON."""
    fn: Callable[[], object]
    if measure == "type1":
        n, frames = TYPE1_POINTS, TYPE1_FRAMES
        s = common.wiggly_drawing(n, seed=3)
        angle = 0.8
        rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
        e = s.with_points(s.points @ rot.T * 1.2 + [300.0, -40.0])
        u = np.linspace(0, 1, frames)[:, None]
        tp = (1 - u) * s.points[0] + u * e.points[0] + np.sin(np.pi * u) * [0, 80]
        bp = (1 - u) * s.points[-1] + u * e.points[-1]
        work = n * frames
        fn = lambda: type1(s, e, tip=0, base=n - 1, tip_path=tp, base_path=bp)  # noqa: E731
    else:
        d = random_walk(WALK_POINTS)
        work = WALK_POINTS
        fn = lambda: tangent_controls(d)  # noqa: E731
    fn()  # warm: lazy imports, first allocations
    wall, cpu = _best(fn, calls)
    src = os.path.dirname(sys.modules["inbetweener"].__file__ or "")
    print(json.dumps({"rate": work / wall / 1e6, "cpu_rate": work / cpu / 1e6, "src": src}))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="processes per tree and measure")
    parser.add_argument("--calls", type=int, default=15, help="calls timed in each process")
    parser.add_argument("--against", type=Path, help="another checkout's src folder")
    parser.add_argument("--child", choices=MEASURES, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        child(args.child, args.calls)
        return
    trees = {"this tree": HERE_SRC.resolve()}
    if args.against:
        trees["the other tree"] = args.against.resolve()
    started = load()
    rates: dict[tuple[str, str], list[float]] = {(t, m): [] for t in trees for m in MEASURES}
    cpu_rates: dict[tuple[str, str], list[float]] = {k: [] for k in rates}
    for _ in range(1 if QUICK else args.repeat):
        for measure in MEASURES:
            for tree, src in trees.items():
                env = {**ORIGINAL_ENV, "PYTHONPATH": str(src)}
                env.setdefault("OMP_NUM_THREADS", "1")
                env.setdefault("OPENBLAS_NUM_THREADS", "1")
                cmd = [sys.executable, __file__, "--child", measure, "--calls", str(args.calls)]
                done = run_process(cmd, Runs(measure), env=env)
                result = json.loads(done.stdout.strip().splitlines()[-1])
                if not Path(result["src"]).resolve().is_relative_to(src):
                    raise SystemExit(f"{tree}: imported {result['src']}, not from {src}")
                rates[tree, measure].append(result["rate"])
                cpu_rates[tree, measure].append(result["cpu_rate"])
    units = {"type1": "M point-frames/s", "tangents": "M points/s"}
    names = {
        "type1": f"type1 {TYPE1_POINTS:,} x {TYPE1_FRAMES}",
        "tangents": f"tangent_controls, random walk {WALK_POINTS:,}",
    }
    rows = []
    for measure in MEASURES:
        for tree in trees:
            r, c = rates[tree, measure], cpu_rates[tree, measure]
            rows.append(
                (
                    f"{names[measure]}, {tree}",
                    max(r),
                    f"{units[measure]} best wall, {statistics.median(r):.1f} median; "
                    f"CPU: {max(c):.1f} best, {statistics.median(c):.1f} median",
                )
            )
        if args.against:
            for label, rr in (("wall", rates), ("CPU", cpu_rates)):
                a, b = rr["this tree", measure], rr["the other tree", measure]
                rows.append(
                    (f"{names[measure]}: this / other, {label}", max(a) / max(b), "x (best)")
                )
    report(f"issue 22 regressions ({started}; after: {load()})", rows)


if __name__ == "__main__":
    main()
