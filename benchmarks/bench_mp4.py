"""Goal 2 of issue 15: an MP4 film, whole processes, against manim.

Run:  python benchmarks/bench_mp4.py [--frames 240] [--repeat 3] [--bound]

The whole ``inbetweener render SCENE -o FILM.mp4`` process (H.264, 1920x1080 at 24 fps),
in one process and with ``--workers`` as many as the cores, against the whole ``manim
render -qh --fps 24`` process (manim's Cairo renderer; it draws and encodes in one process)
on the same outlines (benchmarks/blobs.py), the same number of frames. Each repeat runs them
one after the other; the ratios are of frames per second, best and median, of the same run.
The films' sizes are compared, and our film's SSIM against our own lossless frames.
``--against OTHER/src`` also times another checkout's process (an older commit) in the same
rounds. Our processes run with their bytecode cached, as an installed package has it.

manim lives in a virtual environment of its own (``bash benchmarks/setup_manim.sh``; it
needs Debian's libcairo2-dev, libpango1.0-dev and pkg-config): ``$MANIM_VENV`` or
benchmarks/.manim-venv. Without it, ours is measured alone and the ratio is skipped.

``--bound`` measures, in every round, what bounds our process on this machine at that
moment: its start (the same command for one frame), the drawing thread's CPU time a frame
(the frame drawn, then its YUV rows), x264 alone on the same frames (CPU and wall) and what
the cores give together (CPU-bound loops alone and at once). No schedule of the two threads
can beat start + max(drawing, encoding alone, all the CPU time over the cores' throughput):
that bound, against manim's best, is the largest ratio this machine allowed in that run.
The loops share the cores better than x264 and skia do, so it also times the two stages
at once with nothing to wait for (x264 on frames made before while the frames are drawn
again): start + that is what our process would take if its threads never waited for each
other, the cores shared as they really are.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
import threading
from pathlib import Path

import av
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from blobs import H, W, manim_script, scene_doc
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
from image_measures import ssim


def manim_exe() -> Path | None:
    here = Path(__file__).parent
    venv = Path(os.environ.get("MANIM_VENV", here / ".manim-venv"))
    exe = venv / "bin" / "manim"
    return exe if exe.exists() else None


def decode(path: Path, every: int) -> list[np.ndarray]:
    with av.open(str(path)) as container:
        return [f.to_ndarray(format="rgb24") for k, f in enumerate(container.decode(video=0))
                if k % every == 0]  # fmt: skip


def stages(scene: Path, frames: int, tmp: Path) -> dict[str, float]:
    """The per-frame CPU seconds of the drawing thread (``draw``, ``yuv``; the process's CPU
    time, as swscale could use threads of its own), the encoder's CPU and wall seconds on
    all the frames alone (``encode_cpu``, ``encode_wall``), and the wall seconds of both at
    once, neither waiting for the other (``together``), in this process, with the render
    command's writer and settings."""
    import time

    from inbetweener.backends.video import VideoWriter
    from inbetweener.render import FrameRenderer, RasterOptions
    from inbetweener.scene import load_scene

    r = FrameRenderer(load_scene(scene), RasterOptions())
    r.pixels(0)  # first-call costs belong to the start
    r.expect(range(frames))
    writer = VideoWriter(tmp / "stages.mp4", size=(W, H), fps=24)
    draw = yuv = 0.0
    in_flight: list[object] = []
    for j in range(frames):  # timed as the writer runs them, its frames given back
        c0 = time.process_time()
        pixels = r.pixels(j)
        c1 = time.process_time()
        in_flight.append(writer.yuv(pixels, rows=r.canvas.rows))
        c2 = time.process_time()
        draw, yuv = draw + (c1 - c0), yuv + (c2 - c1)
        if len(in_flight) > 3:  # the queue's two and the one being encoded
            writer._spare.put(in_flight.pop(0))
    made = [writer.yuv(r.pixels(j), rows=r.canvas.rows) for j in range(frames)]
    c0, t0 = time.process_time(), time.perf_counter()
    for frame in made:
        writer._put((frame, False))
    writer.close()
    encode_cpu, encode_wall = time.process_time() - c0, time.perf_counter() - t0

    # Both at once, with nothing to wait for: x264 on the frames made before (fed by a
    # thread of its own, as the writer's is), while the drawing thread draws them all again.
    again = VideoWriter(tmp / "together.mp4", size=(W, H), fps=24)
    drawing = VideoWriter(tmp / "drawing.mp4", size=(W, H), fps=24)
    r = FrameRenderer(load_scene(scene), RasterOptions())
    r.pixels(0)
    r.expect(range(frames))

    def feed() -> None:
        for frame in made:
            again._put((frame, False))

    feeder = threading.Thread(target=feed)
    t0 = time.perf_counter()
    feeder.start()
    in_flight = []
    for j in range(frames):
        in_flight.append(drawing.yuv(r.pixels(j), rows=r.canvas.rows))
        if len(in_flight) > 3:
            drawing._spare.put(in_flight.pop(0))
    feeder.join()
    again.close()
    together = time.perf_counter() - t0
    drawing.abandon()
    return {
        "draw": draw / frames,
        "yuv": yuv / frames,
        "encode_cpu": encode_cpu,
        "encode_wall": encode_wall,
        "together": together,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=240)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument(
        "--against", type=Path, help="another checkout's src folder, timed in the same rounds"
    )
    parser.add_argument(
        "--bound", action="store_true", help="measure what bounds our process, every round"
    )
    args = parser.parse_args()
    frames, cores = args.frames, os.cpu_count() or 1
    manim = manim_exe()
    started = load()
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        scene = tmp / "blobs.json"
        scene.write_text(json.dumps(scene_doc(frames)))
        script = tmp / "blobs_scene.py"
        script.write_text(manim_script(frames))
        one, many, peer, old = Runs("one"), Runs("many"), Runs("manim"), Runs("old")
        start, bounds, capacity = Runs("start"), [], []
        film = tmp / "ours.mp4"
        old_film = tmp / "old.mp4"
        manim_film = tmp / "media" / "videos" / "blobs_scene" / f"{H}p24" / "blobs.mp4"
        env = bytecode_env(tmp, None)
        warm_up(scene, env, tmp)
        if args.against:
            warm_up(scene, bytecode_env(tmp, args.against), tmp)
        for _ in range(args.repeat):
            cmd = [*inbetweener_command(), "render", str(scene), "-o", str(film), "-q"]
            run_process(cmd, one, env=env)
            run_process([*cmd, "--workers", str(cores)], many, env=env)
            if args.bound:
                one_frame = [*cmd[:-3], "-o", str(tmp / "start.mp4"), "-q", "--frames", "1-1"]
                run_process(one_frame, start, env=env)
                capacity.append(core_throughput(cores))
                bounds.append(stages(scene, frames, tmp))
            if args.against:
                cmd_old = [*cmd[:-3], "-o", str(old_film), "-q"]
                run_process(cmd_old, old, env=bytecode_env(tmp, args.against))
            if manim is not None:
                shutil.rmtree(tmp / "media", ignore_errors=True)
                run_process(
                    [str(manim), "render", "-qh", "--fps", "24", "--format", "mp4",
                     "--disable_caching", "--progress_bar", "none", "-v", "WARNING",
                     "--media_dir", str(tmp / "media"), "-o", "blobs.mp4", str(script),
                     "Blobs"],
                    peer,
                    cwd=tmp,
                )  # fmt: skip
        ours_size = film.stat().st_size
        with av.open(str(film)) as c:
            assert c.streams.video[0].frames == frames
        from inbetweener.render import FrameRenderer, RasterOptions
        from inbetweener.scene import load_scene

        every = max(1, frames // 20)
        r = FrameRenderer(load_scene(scene), RasterOptions())
        scores = [ssim(f, r.pixels(k * every)[..., :3]) for k, f in enumerate(decode(film, every))]
        rows = [
            ("inbetweener, 1 process: best / median", frames / one.best,
             f"frames/s / {frames / one.median:.1f}; CPU {one.best_cpu:.2f} s"),
            (f"inbetweener, --workers {cores}: best / median", frames / many.best,
             f"frames/s / {frames / many.median:.1f}; CPU {many.best_cpu:.2f} s"),
            ("inbetweener film size", ours_size / 1024, "KiB"),
            ("SSIM against our lossless frames, min", min(scores),
             f"(mean {np.mean(scores):.4f}, {len(scores)} frames; goal >= 0.99)"),
        ]  # fmt: skip
        if args.against:
            rows += [
                ("the other tree, 1 process: best / median", frames / old.best,
                 f"frames/s / {frames / old.median:.1f}; CPU {old.best_cpu:.2f} s; this tree "
                 f"{old.best / one.best:.3f}x (median {old.median / one.median:.3f}x)"),
                ("the other tree's film size", old_film.stat().st_size / 1024, "KiB"),
            ]  # fmt: skip
        if manim is None:
            print(
                "manim is not installed (bash benchmarks/setup_manim.sh, after apt-get install "
                "-y libcairo2-dev libpango1.0-dev pkg-config): no ratio measured"
            )
        else:
            manim_size = manim_film.stat().st_size
            best = min(one.best, many.best)
            rows += [
                ("manim (Cairo): best / median", frames / peer.best,
                 f"frames/s / {frames / peer.median:.1f}; CPU {peer.best_cpu:.2f} s"),
                ("manim film size", manim_size / 1024, "KiB"),
                ("ratio of frames/s, 1 process / manim, best (median)", peer.best / one.best,
                 f"x ({peer.median / one.median:.2f}x; goal >= 3x, issue 22)"),
                (f"ratio of frames/s, --workers {cores} / manim, best (median)",
                 peer.best / many.best, f"x ({peer.median / many.median:.2f}x)"),
                ("ratio of film sizes, ours / manim's", ours_size / manim_size, "(goal <= 1)"),
                ("ratio of CPU time, manim / ours (fastest)", peer.best_cpu /
                 (one.best_cpu if best == one.best else many.best_cpu), "x"),
            ]  # fmt: skip
        if args.bound:
            rows += bound_rows(bounds, capacity, start, frames, peer if manim else None)
    report(
        f"MP4 H.264 {W}x{H} at 24 fps, 7 closed outlines x 20 points, {frames} frames, whole "
        f"processes, {args.repeat} runs (started at {started}; ended at {load()})",
        rows,
    )


def len_cores() -> int:
    return os.cpu_count() or 1


def bound_rows(
    bounds: list[dict[str, float]],
    capacity: list[float],
    start: Runs,
    frames: int,
    peer: Runs | None,
) -> list[tuple[str, float, str]]:
    """The report's rows of ``--bound``: each stage's best over the rounds, and the bound."""
    best = {k: min(b[k] for b in bounds) for k in bounds[0]}
    drawing = frames * (best["draw"] + best["yuv"])
    cpu = drawing + best["encode_cpu"]
    gives = max(capacity)
    floor = start.best + max(drawing, best["encode_wall"], cpu / gives)
    free = start.best + max(drawing, best["encode_wall"], cpu / len_cores())
    at_once = start.best + best["together"]
    rows = [
        ("bound: start (the same command, one frame)", 1e3 * start.best, "ms"),
        ("bound: drawing thread a frame, CPU (draw + YUV rows)", 1e3 * best["draw"],
         f"ms + {1e3 * best['yuv']:.2f} ms"),
        ("bound: x264 alone on the frames, CPU / wall", best["encode_cpu"],
         f"s / {best['encode_wall']:.2f} s"),
        ("bound: the cores' throughput together, best", gives,
         f"x one core's ({min(capacity):.2f}x worst)"),
        ("bound: the fastest our process could be, cores as they gave", frames / floor,
         f"frames/s (start + max(drawing, encoding, CPU / cores) = {floor:.2f} s)"),
        (f"bound: the same on {len_cores()} free cores", frames / free, f"frames/s ({free:.2f} s)"),
        ("bound: drawing and x264 at once, neither waiting, wall", best["together"],
         f"s (start + that: {frames / at_once:.1f} frames/s)"),
    ]  # fmt: skip
    if peer is not None:
        rows += [
            ("bound: against manim's best in this run, cores as they gave", peer.best / floor, "x"),
            (f"bound: the same on {len_cores()} free cores", peer.best / free, "x"),
            ("bound: drawing and x264 at once, against manim's best", peer.best / at_once, "x"),
        ]
    return rows


if __name__ == "__main__":
    main()
