"""Issue 23, scale: one PNG of a 10^6-point drawing, the whole ``render`` process.

Run:  python benchmarks/bench_big_drawing.py [--points 1000000] [--repeat 1] [--src DIR ...]

The drawing is 1,000 open spirals (``--points`` in all), with a corner every 37 points, in
a 1920x1080 scene of one frame. Each ``--src`` is a source folder (``.../src``) put first on
``PYTHONPATH`` for the child process, so two versions (before and after a change) are timed
in the same run; without it, the installed one.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
from pathlib import Path

import numpy as np

from common import ORIGINAL_ENV, QUICK, Runs, inbetweener_command, report, run_process


def scene_doc(points: int, strokes: int = 1000) -> dict[str, object]:
    rng = np.random.default_rng(0)
    each = max(points // strokes, 2)
    rows: list[list[object]] = []
    for _ in range(strokes):
        cx, cy = rng.uniform(0, 4000, 2)
        t = np.linspace(0, 6 * np.pi, each)
        r = 20 + 200 * t / (6 * np.pi) + rng.normal(0, 2, each)
        kinds = np.array(["smooth"] * each, dtype=object)
        kinds[5::37] = "corner"
        kinds[0], kinds[-1] = "start", "end"
        x, y = (cx + r * np.cos(t)).tolist(), (cy + r * np.sin(t)).tolist()
        rows += [[a, b, k] for a, b, k in zip(x, y, kinds.tolist(), strict=True)]
    return {
        "version": 2,
        "canvas": {"width": 1920, "height": 1080, "fps": 12},
        "drawings": {"a": {"points": rows}},
        "layers": [{"name": "l", "shots": [{"kind": "hold", "drawing": "a", "frames": 1}]}],
    }


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--points", type=int, default=20_000 if QUICK else 1_000_000)
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--src", action="append", default=[])
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        scene = Path(tmp) / "big.json"
        scene.write_text(json.dumps(scene_doc(args.points)))
        results = []
        for src in args.src or [""]:
            runs = Runs(src or "installed")
            env = dict(ORIGINAL_ENV)
            if src:
                env["PYTHONPATH"] = os.pathsep.join([src, env.get("PYTHONPATH", "")])
            for _ in range(1 if QUICK else args.repeat):
                out = Path(tmp) / "one.png"
                cmd = [*inbetweener_command(), "render", str(scene), "-o", str(out), "-q"]
                run_process(cmd, runs, env=env)
                assert out.stat().st_size > 1000
            results.append(runs)
        rows = [(r.name, value, unit) for r in results
                for value, unit in ((r.best, "s wall (best)"), (min(r.cpu), "s CPU"))]  # fmt: skip
        report(f"one PNG of a {args.points:,}-point drawing, 1920x1080", rows)


if __name__ == "__main__":
    main()
