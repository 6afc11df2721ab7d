"""Goal 5 of issue 15: the peak memory of a long film.

Run:  python benchmarks/bench_memory.py [--frames 10000] [--size 1920x1080]

A 10,000-frame MP4 (about 7 minutes at 24 fps) of the benchmark shot rendered at 1080p by the
command line in a child process, which reports its own peak resident memory (the goal: under
400 MB), against the same command rendering 100 frames in the same run: memory that grows
with the film's length shows as the difference.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from blobs import scene_doc
from common import ORIGINAL_ENV, load, report

PROBE = (
    "import resource, sys\n"
    "from inbetweener.cli import main\n"
    "try:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
    "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\n"
)


def peak(scene: Path, out: Path, frames: int, size: str) -> tuple[float, float]:
    """Peak RSS (MB) and seconds of rendering the first ``frames`` frames in a child."""
    t0 = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-c", PROBE, "render", str(scene), "-o", str(out), "-q",
         "--size", size, "--frames", f"1-{frames}"],
        check=True, capture_output=True, text=True, env=ORIGINAL_ENV,
    )  # fmt: skip
    return int(done.stdout.strip().splitlines()[-1]) / 1024, time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=10_000)
    parser.add_argument("--size", default="1920x1080")
    args = parser.parse_args()
    started = load()
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        scene = tmp / "long.json"
        scene.write_text(json.dumps(scene_doc(args.frames)))
        short_mb, _ = peak(scene, tmp / "short.mp4", 100, args.size)
        long_mb, seconds = peak(scene, tmp / "long.mp4", args.frames, args.size)
        size_mb = (tmp / "long.mp4").stat().st_size / 2**20
    report(
        f"MP4 of {args.frames:,} frames at {args.size} (child process; started at {started}, "
        f"ended at {load()})",
        [
            ("peak RSS", long_mb, "MB (goal < 400)"),
            ("peak RSS of the first 100 frames alone", short_mb, "MB"),
            ("growth over the film", long_mb - short_mb, "MB"),
            ("render speed", args.frames / seconds, "frames/s"),
            ("film size", size_mb, "MiB"),
        ],
    )


if __name__ == "__main__":
    main()
