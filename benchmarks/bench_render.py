"""Benchmarks of the output (issue 4).

Run:  python benchmarks/bench_render.py  [--skip-memory]

1. A PNG sequence at 1920x1080 of 7 closed outlines of 20 points moving over 49 frames,
   against the Synfig 1.5 command-line renderer (Debian package ``synfig``) rendering the
   same outlines from a .sif file, in the same run.
2. MP4 at 1080p: the whole render against PyAV encoding the same frames already drawn.
3. Peak memory (RSS) of rendering 10,000 frames to MP4 in a child process.
"""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import common  # noqa: F401  (one thread before numpy loads)
from common import QUICK, report, size
from inbetweener.render import RasterOptions, render
from inbetweener.scene import Scene, scene_from_json

W, H, FRAMES = size(1920, 320), size(1080, 180), size(49, 5)


def blob(cx: float, cy: float, r: float, k: int) -> list[tuple[float, float]]:
    return [(cx + r * (1 + 0.18 * math.sin(3 * a + k)) * math.cos(a),
             cy + r * (1 + 0.18 * math.sin(3 * a + k)) * math.sin(a))
            for a in (2 * math.pi * i / 20 for i in range(20))]  # fmt: skip


def outlines(moved: bool) -> list[list[tuple[float, float]]]:
    out = []
    for k in range(7):
        pts = blob(180 + 260 * k, 420, 95, k)
        if moved:
            turn = 0.9 + 0.1 * k
            c, s = math.cos(turn), math.sin(turn)
            ox, oy = 180 + 260 * k, 420
            pts = [
                (ox + 40 + c * (x - ox) - s * (y - oy), oy + 260 + s * (x - ox) + c * (y - oy))
                for x, y in pts
            ]
        out.append(pts)
    return out


def scene_doc(frames: int, size: tuple[int, int] = (W, H)) -> dict[str, Any]:
    def rows(shapes: list[list[tuple[float, float]]]) -> list[list[Any]]:
        out: list[list[Any]] = []
        for pts in shapes:
            for i, (x, y) in enumerate(pts):
                out.append([x, y, "start" if i == 0 else "end" if i == 19 else "smooth"])
        return out

    a, b = outlines(False), outlines(True)
    parts = []
    for k in range(7):
        base, tip = 20 * k, 20 * k + 10
        parts.append(
            {
                "first": 20 * k,
                "last": 20 * k + 19,
                "tip": tip,
                "base": base,
                "tip_path": f"t{k}",
                "base_path": f"b{k}",
            }
        )
    paths = {}
    for k in range(7):
        for name, i in ((f"t{k}", 10), (f"b{k}", 0)):
            p0, p1 = a[k][i], b[k][i]
            mid = ((p0[0] + p1[0]) / 2 + 60, (p0[1] + p1[1]) / 2 - 80)
            paths[name] = {"points": [[*p0, "start"], [*mid, "smooth"], [*p1, "end"]]}
    return {
        "canvas": {"width": size[0], "height": size[1], "fps": 24, "background": "#ffffff"},
        "styles": {"blob": {"width": 6, "color": "#1a1a1a", "fill": "#e4572e"}},
        "drawings": {
            "a": {"points": rows(a), "closed": list(range(7)), "style": "blob"},
            "b": {"points": rows(b), "closed": list(range(7)), "style": "blob"},
        },
        "paths": paths,
        "shots": [{"kind": "type1", "keys": ["a", "b"], "frames": frames, "parts": parts}],
    }


def synfig_doc() -> str:
    """The same outlines for Synfig: region + outline layers, vertices animated 0f -> 48f.

    Synfig units: 60 pixels per unit, origin at the centre, y up; tangents give smooth blines.
    """

    def unit(x: float, y: float) -> tuple[float, float]:
        return (x - W / 2) / 120.0, (H / 2 - y) / 120.0

    def vec(p: tuple[float, float]) -> str:
        return f"<vector><x>{p[0]:.6f}</x><y>{p[1]:.6f}</y></vector>"

    layers = []
    for a, b in zip(outlines(False), outlines(True), strict=True):
        entries = []
        for i in range(20):
            p0, p1 = unit(*a[i]), unit(*b[i])
            prev, nxt = unit(*a[i - 1]), unit(*a[(i + 1) % 20])
            tangent = ((nxt[0] - prev[0]) * 1.5, (nxt[1] - prev[1]) * 1.5)
            entries.append(
                '<entry><composite type="bline_point"><point><animated type="vector">'
                f'<waypoint time="0f" before="linear" after="linear">{vec(p0)}</waypoint>'
                f'<waypoint time="48f" before="linear" after="linear">{vec(p1)}</waypoint>'
                '</animated></point><width><real value="1.0"/></width>'
                '<origin><real value="0.5"/></origin><split><bool value="false"/></split>'
                '<split_radius><bool value="true"/></split_radius>'
                '<split_angle><bool value="false"/></split_angle>'
                f"<t1>{vec(tangent)}</t1><t2>{vec(tangent)}</t2></composite></entry>"
            )
        bline = '<bline type="bline_point" loop="true">' + "".join(entries) + "</bline>"
        layers.append(
            '<layer type="region" active="true" version="0.1"><param name="color">'
            "<color><r>0.89</r><g>0.34</g><b>0.18</b><a>1</a></color></param>"
            f'<param name="bline">{bline}</param></layer>'
        )
        layers.append(
            '<layer type="outline" active="true" version="0.2"><param name="color">'
            "<color><r>0.1</r><g>0.1</g><b>0.1</b><a>1</a></color></param>"
            '<param name="width"><real value="0.05"/></param>'
            f'<param name="bline">{bline}</param></layer>'
        )
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<canvas version="1.0" width="{W}" height="{H}" xres="2834.645752" yres="2834.645752" '
        f'view-box="{-W / 240} {H / 240} {W / 240} {-H / 240}" antialias="1" fps="24" '
        'begin-time="0f" end-time="48f" bgcolor="1 1 1 1">\n' + "\n".join(layers) + "\n</canvas>\n"
    )


def time_ours(scene: Scene, workers: int, scene_path: Path) -> float:
    best = float("inf")
    for _ in range(3):
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            render(
                scene,
                Path(tmp) / "seq",
                workers=workers,
                scene_path=scene_path,
            )
            best = min(best, time.perf_counter() - t0)
            assert len(list((Path(tmp) / "seq").glob("*.png"))) == FRAMES
    return best


def time_synfig() -> float | None:
    exe = shutil.which("synfig")
    if exe is None or QUICK:
        return None
    best = float("inf")
    with tempfile.TemporaryDirectory() as tmp:
        sif = Path(tmp) / "blobs.sif"
        sif.write_text(synfig_doc())
        for _ in range(2):
            out = Path(tmp) / "out"
            out.mkdir(exist_ok=True)
            t0 = time.perf_counter()
            subprocess.run(
                [
                    exe,
                    str(sif),
                    "-t",
                    "png",
                    "-o",
                    str(out / "f.png"),
                    "-w",
                    str(W),
                    "-h",
                    str(H),
                    "--begin-time",
                    "0",
                    "--end-time",
                    "48f",
                ],
                check=True,
                capture_output=True,
            )
            best = min(best, time.perf_counter() - t0)
            assert len(list(out.glob("*.png"))) == FRAMES
            shutil.rmtree(out)
    return best


def bench_png() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "blobs.json"
        path.write_text(json.dumps(scene_doc(FRAMES)))
        scene = scene_from_json(json.loads(path.read_text()))
        ours1 = time_ours(scene, 1, path)
        ours2 = time_ours(scene, 2, path)
    syn = time_synfig()
    rows = [
        ("inbetweener, 1 process", FRAMES / ours1, "frames/s"),
        ("inbetweener, --workers 2", FRAMES / ours2, "frames/s"),
    ]
    if syn is not None:
        rows += [
            ("synfig 1.5 CLI", FRAMES / syn, "frames/s"),
            ("ratio, 1 process / synfig", syn / ours1, "x"),
            ("ratio, 2 workers / synfig", syn / ours2, "x"),
        ]
    report(f"PNG sequence {W}x{H}, 7 closed outlines x 20 points, {FRAMES} frames", rows)


def bench_mp4() -> None:
    from inbetweener.backends.video import VideoWriter
    from inbetweener.render import FrameRenderer

    frames = size(120, 5)
    scene = scene_from_json(scene_doc(frames))
    best_total = best_encode = float("inf")
    renderer = FrameRenderer(scene, RasterOptions())
    drawn = [renderer.pixels(j).copy() for j in range(frames)]
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(2):
            t0 = time.perf_counter()
            render(scene, Path(tmp) / "a.mp4")
            best_total = min(best_total, time.perf_counter() - t0)
            t0 = time.perf_counter()
            with VideoWriter(Path(tmp) / "b.mp4", size=(W, H), fps=24) as video:
                for px in drawn:
                    video.write(px)
            best_encode = min(best_encode, time.perf_counter() - t0)
    report(
        f"MP4 {W}x{H}, {frames} frames",
        [
            ("render (draw + encode)", frames / best_total, "frames/s"),
            ("PyAV encode of drawn frames", frames / best_encode, "frames/s"),
            ("total / encode-only time", best_total / best_encode, "x (target <= 1.5)"),
        ],
    )


def bench_memory() -> None:
    frames = size(10_000, 50)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "long.json"
        path.write_text(json.dumps(scene_doc(frames, size=(640, 360))))
        # The child reports its own peak (RUSAGE_CHILDREN would include Synfig's).
        probe = (
            "import resource, sys\n"
            "from inbetweener.cli import main\n"
            "try:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
            "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\n"
        )
        t0 = time.perf_counter()
        done = subprocess.run(
            [
                sys.executable,
                "-c",
                probe,
                "render",
                str(path),
                "-o",
                str(Path(tmp) / "long.mp4"),
                "-q",
            ],
            check=True,
            capture_output=True,
            text=True,
        )
        elapsed = time.perf_counter() - t0
    peak_mb = int(done.stdout.strip().splitlines()[-1]) / 1024
    report(
        f"MP4 of {frames:,} frames at 640x360 (child process)",
        [
            ("peak RSS", peak_mb, "MB (target < 400)"),
            ("render speed", frames / elapsed, "frames/s"),
        ],
    )


def main() -> None:
    # Memory first: Linux keeps a process's peak RSS across fork and exec, so the child
    # must be started before this process holds the MP4 benchmark's drawn frames.
    if "--skip-memory" not in sys.argv and not QUICK:
        bench_memory()
    bench_png()
    bench_mp4()


if __name__ == "__main__":
    main()
