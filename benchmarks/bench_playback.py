"""The studio's preview playback (issue 22): examples/obaq.json played at its own rate.

Run:  python benchmarks/bench_playback.py [--seconds 4] [--rounds 2] [--against OTHER/src]

The real ``inbetweener studio`` in headless chromium (Playwright, as the browser tests). The
page opens the scene (Oba-Q, 48 frames at 12 fps) and the play button is pressed: "at once",
as soon as the first frame is on screen (the other frames not fetched yet), and "idle", once
the page has asked the server for nothing for a second. For ``--seconds`` the page records
when each frame is shown; the figures are the scene's frames played per second (a frame
passed over by a late display frame counted: the scene's rate is the goal), the frames
shown per second, and the longest gap between two of them. ``--against OTHER/src`` runs another
checkout's studio (an older commit) in the same rounds, alternating, so that a change is
measured against its baseline in the same minutes of a shared machine; ``--busy N`` keeps N
CPU-bound processes running beside it (a machine under load, reproducibly).
"""

from __future__ import annotations

import argparse
import itertools
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from common import QUICK

from studio_browser import Studio, browser, browser_missing, open_page

HERE_SRC = Path(__file__).resolve().parent.parent / "src"
SCENE = Path(__file__).resolve().parent.parent / "examples" / "obaq.json"

RECORD = """() => { const {store} = window.studio; window.__shown = [];
    store.on("frame", () => window.__shown.push([performance.now(), store.frame])); }"""
IDLE = """() => { const {preview} = window.studio;
    return preview.count > 0 && preview.frames.size === preview.count && !preview.fetching; }"""


def play(b: Any, url: str, *, seconds: float, idle: bool) -> dict[str, float]:
    page = open_page(b, url)
    try:
        page.wait_for_function("() => window.studio.preview.count > 0", timeout=60_000)
        if idle:
            page.wait_for_function(IDLE, timeout=120_000)
            time.sleep(1.0)
        page.evaluate(RECORD)
        page.check("#loop")
        page.click("#play")
        time.sleep(seconds)
        page.click("#play")
        shown: list[list[float]] = page.evaluate("() => window.__shown")
        fps = float(page.evaluate("() => window.studio.preview.summary.fps"))
        count = int(page.evaluate("() => window.studio.preview.count"))
    finally:
        page.close()
    times = [t for t, _ in shown]
    gaps = [b - a for a, b in itertools.pairwise(times)] or [float("inf")]
    span = times[-1] - times[0] if len(times) > 1 else float("inf")
    # The scene's frames advanced, a frame skipped by a late display frame counted too.
    advanced = sum((b - a) % count for (_, a), (_, b) in itertools.pairwise(shown))
    return {
        "rate": 1000 * (len(times) - 1) / span,
        "advance": 1000 * advanced / span,
        "worst_gap": max(gaps),
        "median_gap": statistics.median(gaps),
        "fps": fps,
        "frames": len(times),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.5 if QUICK else 4.0)
    parser.add_argument("--rounds", type=int, default=1 if QUICK else 2)
    parser.add_argument("--against", type=Path, help="another checkout's src folder")
    parser.add_argument(
        "--busy", type=int, default=0, help="CPU-bound processes kept running beside it (load)"
    )
    args = parser.parse_args()
    why = browser_missing()
    if why:
        print(f"not measured: {why}")
        return
    trees = [("this tree", HERE_SRC)]
    if args.against:
        trees.append(("the other tree", args.against.resolve()))
    spinners = [
        subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(args.busy)
    ]
    load0 = os.getloadavg()
    results: dict[tuple[str, str], list[dict[str, float]]] = {}
    with tempfile.TemporaryDirectory() as tmp, browser() as b:
        folder = Path(tmp)
        path = folder / "obaq.json"
        path.write_text(SCENE.read_text())
        saved = os.environ.get("PYTHONPATH")
        for _ in range(args.rounds):
            for label, src in trees:
                os.environ["PYTHONPATH"] = str(src)
                try:
                    studio = Studio(path, cwd=folder)
                finally:
                    if saved is None:
                        os.environ.pop("PYTHONPATH", None)
                    else:
                        os.environ["PYTHONPATH"] = saved
                try:
                    for when in ("at once", "idle"):
                        out = play(b, studio.url, seconds=args.seconds, idle=when == "idle")
                        results.setdefault((label, when), []).append(out)
                finally:
                    studio.stop()
    load1 = os.getloadavg()
    for spinner in spinners:
        spinner.kill()
        spinner.wait()
    print(
        f"## Preview playback of examples/obaq.json, {args.seconds:g} s a run, {args.rounds} "
        f"rounds, {args.busy} CPU-bound processes beside it (load average {load0[0]:.2f} "
        f"before, {load1[0]:.2f} after, on {os.cpu_count()} cores)"
    )
    for (label, when), runs in results.items():
        rates = [r["rate"] for r in runs]
        advance = [r["advance"] for r in runs]
        gaps = [r["worst_gap"] for r in runs]
        print(
            f"  {label}, play pressed {when}: the scene played at {min(advance):.1f}-"
            f"{max(advance):.1f} frames/s (its rate {runs[0]['fps']:g}), {min(rates):.1f}-"
            f"{max(rates):.1f} frames/s shown; longest gap {min(gaps):.0f}-{max(gaps):.0f} ms; "
            f"median gap {statistics.median(r['median_gap'] for r in runs):.0f} ms"
        )


if __name__ == "__main__":
    main()
