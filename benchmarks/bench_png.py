"""Goal 1 of issue 15: a PNG sequence, whole processes, against Synfig.

Run:  python benchmarks/bench_png.py [--frames 241] [--repeat 3] [--breakdown]

The whole ``inbetweener render SCENE -o FOLDER`` process (start-up, scene loading, worker
start, every file written), in one process and with ``--workers`` as many as the cores,
against the whole ``synfig FILE.sif -t png`` process (Debian's ``synfig``; it renders with
as many threads as cores by default) on the same outlines (benchmarks/blobs.py), 1920x1080.
Each repeat runs the three one after the other; the ratios are of the best and of the
median wall times, and of the CPU times, of the same run. ``--breakdown`` adds where the time
of one process goes, stage by stage, in this process. Each repeat also measures what the
machine's cores give together: a CPU-bound Python loop run alone and as many at once as there
are cores (the throughput of the many over the one is what ``--workers`` can gain at most:
2 on two idle cores of one's own, less on shared ones). Run it from a virtual environment
(``python -m venv V && V/bin/pip install -e .``) to time what a user's installation does.
``--against OTHER/src`` also times another checkout's processes (an older commit) in the same
rounds. Every process runs with its bytecode cached, as an installed package has it (see
bench_startup.py).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from PIL import Image

from blobs import H, W, scene_doc, synfig_doc
from common import (
    Runs,
    bytecode_env,
    core_throughput,
    inbetweener_command,
    load,
    report,
    run_process,
    warm_up,
)

HERE_SRC = Path(__file__).resolve().parent.parent / "src"


def time_ours(
    scene: Path, out: Path, workers: int, runs: Runs, frames: int, *, env: dict[str, str]
) -> None:
    shutil.rmtree(out, ignore_errors=True)
    cmd = [*inbetweener_command(), "render", str(scene), "-o", str(out), "-q"]
    run_process([*cmd, "--workers", str(workers)], runs, env=env)
    assert len(list(out.glob("*.png"))) == frames


def time_synfig(exe: str, sif: Path, out: Path, runs: Runs, frames: int) -> None:
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir()
    cmd = [exe, str(sif), "-t", "png", "-o", str(out / "f.png"), "-w", str(W), "-h", str(H)]
    run_process([*cmd, "--begin-time", "0", "--end-time", f"{frames - 1}f", "-q"], runs)
    assert len(list(out.glob("*.png"))) == frames


def breakdown(scene_path: Path, frames: int) -> None:
    """Where one process's time goes, measured stage by stage in this process."""
    from inbetweener.formats.atomic import atomic_path
    from inbetweener.render.pixels import FrameRenderer, RasterOptions
    from inbetweener.render.png import png_from_rows, png_rows
    from inbetweener.scene import load_scene

    py = sys.executable
    start = Runs("start")
    for _ in range(5):
        run_process([py, "-c", "pass"], start)
    imports = Runs("imports")
    for _ in range(5):
        run_process([py, "-c", "import inbetweener.render, inbetweener.cli, skia, isal"], imports)
    t0 = time.perf_counter()
    scene = load_scene(scene_path)
    t_load = time.perf_counter() - t0
    t0 = time.perf_counter()
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(os.cpu_count() or 1) as pool:
        list(pool.map(abs, range(os.cpu_count() or 1)))
    t_pool = time.perf_counter() - t0
    r = FrameRenderer(scene, RasterOptions())
    r.pixels(0)  # first-call costs (skia's caches) belong to the start-up
    r.expect(range(frames))  # as the writers do: frames made a batch at a time
    stage = dict.fromkeys(("frame", "smooth", "draw", "filter", "deflate", "write"), 0.0)
    size = 0
    with tempfile.TemporaryDirectory() as tmp:
        for j in range(frames):
            t0 = time.perf_counter()
            frame = r.frame(j)
            t1 = time.perf_counter()
            lines = r.polylines(j)  # smoothed with the frames after it in its batch
            t2 = time.perf_counter()
            pixels = r.canvas.render(frame, lines=lines)
            t3 = time.perf_counter()
            rows = png_rows(pixels, rows=r.canvas.rows)
            t4 = time.perf_counter()
            data = png_from_rows(rows)
            t5 = time.perf_counter()
            with atomic_path(Path(tmp) / f"{j}.png") as part:
                part.write_bytes(data)
            t6 = time.perf_counter()
            size += len(data)
            stage["frame"] += t1 - t0
            stage["smooth"] += t2 - t1
            stage["draw"] += t3 - t2
            stage["filter"] += t4 - t3
            stage["deflate"] += t5 - t4
            stage["write"] += t6 - t5
    per = {k: 1e3 * v / frames for k, v in stage.items()}
    report(
        f"Where the time goes: one process, {frames} frames ({load()})",
        [
            ("interpreter start (python -c pass), best", 1e3 * start.best, "ms"),
            ("imports of the render command, best", 1e3 * (imports.best - start.best), "ms"),
            ("scene loading (JSON, validation, compiling)", 1e3 * t_load, "ms"),
            (f"worker pool start ({os.cpu_count()} processes, fork)", 1e3 * t_pool, "ms"),
            ("per frame: the frame (inbetweens, timeline; batches)", per["frame"], "ms"),
            ("per frame: smoothing (tangents, analog curves; batches)", per["smooth"], "ms"),
            ("per frame: drawing (skia, rows it drew cleared)", per["draw"], "ms"),
            ("per frame: PNG filter (Up, drawn rows only)", per["filter"], "ms"),
            ("per frame: deflate (ISA-L) and PNG chunks", per["deflate"], "ms"),
            ("per frame: file write (temporary name, rename)", per["write"], "ms"),
            ("per frame: PNG size", size / frames / 1024, "KiB"),
        ],
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=241)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--breakdown", action="store_true")
    parser.add_argument(
        "--against", type=Path, help="another checkout's src folder, timed in the same rounds"
    )
    args = parser.parse_args()
    frames, cores = args.frames, os.cpu_count() or 1
    exe = shutil.which("synfig")
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        scene = tmp / "blobs.json"
        scene.write_text(json.dumps(scene_doc(frames)))
        sif = tmp / "blobs.sif"
        sif.write_text(synfig_doc(frames))
        if args.breakdown:
            breakdown(scene, frames)
        one, many, syn = Runs("one"), Runs("many"), Runs("synfig")
        old_one, old_many = Runs("old one"), Runs("old many")
        env, old_env = bytecode_env(tmp, HERE_SRC), bytecode_env(tmp, args.against)
        warm_up(scene, env, tmp)
        if args.against:
            warm_up(scene, old_env, tmp)
        capacity: list[float] = []
        started = load()
        for _ in range(args.repeat):
            capacity.append(core_throughput(cores))
            time_ours(scene, tmp / "one", 1, one, frames, env=env)
            time_ours(scene, tmp / "many", cores, many, frames, env=env)
            if args.against:
                time_ours(scene, tmp / "old1", 1, old_one, frames, env=old_env)
                time_ours(scene, tmp / "old2", cores, old_many, frames, env=old_env)
            if exe is not None:
                time_synfig(exe, sif, tmp / "synfig", syn, frames)
        for name in sorted(p.name for p in (tmp / "one").glob("*.png"))[:: max(1, frames // 5)]:
            with Image.open(tmp / "one" / name) as a, Image.open(tmp / "many" / name) as b:
                same = np.array_equal(np.asarray(a), np.asarray(b))
            assert same, f"{name}: workers wrote another picture"
    rows = [
        ("inbetweener, 1 process: best / median", one.best, f"s / {one.median:.3f} s"),
        (f"inbetweener, --workers {cores}: best / median", many.best, f"s / {many.median:.3f} s"),
        ("inbetweener, 1 process: CPU", one.best_cpu, "s"),
        (f"inbetweener, --workers {cores}: CPU", many.best_cpu, "s"),
        (f"--workers {cores} over 1 process, best", one.best / many.best, "x"),
        (f"the machine: {cores} CPU-bound processes at once over one, median (worst)",
         statistics.median(capacity), f"x ({min(capacity):.2f}x; {cores}x on free cores)"),
    ]  # fmt: skip
    if args.against:
        rows += [
            ("the other tree, 1 process: best / median", old_one.best,
             f"s / {old_one.median:.3f} s; this tree {one.best / old_one.best:.3f} of it"),
            (f"the other tree, --workers {cores}: best / median", old_many.best,
             f"s / {old_many.median:.3f} s; this tree {many.best / old_many.best:.3f} of it"),
        ]  # fmt: skip
    if exe is None:
        print("synfig is not installed (apt-get install -y synfig): no ratio measured")
    else:
        rows += [
            ("synfig CLI: best / median", syn.best, f"s / {syn.median:.3f} s"),
            ("synfig CLI: CPU", syn.best_cpu, "s"),
            ("ratio synfig / 1 process, best (median)", syn.best / one.best,
             f"x ({syn.median / one.median:.1f}x; goal >= 25x, issue 22)"),
            (f"ratio synfig / --workers {cores}, best (median)", syn.best / many.best,
             f"x ({syn.median / many.median:.1f}x; goal >= 30x, issue 22)"),
            ("ratio of CPU time, synfig / 1 process", syn.best_cpu / one.best_cpu, "x"),
        ]  # fmt: skip
    report(
        f"PNG sequence {W}x{H}, 7 closed outlines x 20 points, {frames} frames, whole processes, "
        f"{args.repeat} runs (started at {started}; ended at {load()})",
        rows,
    )


if __name__ == "__main__":
    main()
