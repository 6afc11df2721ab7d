"""Benchmark of the studio (issue 10): the preview after an edit, and the live slider.

Run:  python benchmarks/bench_studio.py

Needs Playwright and Debian's chromium (as the browser tests). The real ``inbetweener
studio`` serves a 1,000-point scene of 48 frames (two keys of ten closed strokes, one part
moving along curved paths); the page shows frame 24 in the preview. Each edit moves one
point of the second key (as the arrow key does); the time is measured in the browser,
from the edit to the end of
the preview's redraw of the recomputed frame (the server's validation, compilation and
frame, the transfer, the page's decoding and drawing). Target: within 50 ms.
Then the slider of an analog figure (Oba-Q) is moved once per display frame for 1.5 s (after
half a second in which the slider's sweep is computed), as in the browser test: redraws
per second, target at least 60 (one per display frame).
"""

from __future__ import annotations

import json
import math
import statistics
import sys
import tempfile
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).parent.parent / "tests"))

from studio_browser import Studio, browser, browser_missing, open_page, settle

EXAMPLES = Path(__file__).parent.parent / "examples"
EDITS = 25


def key(dx: float, grow: float) -> dict[str, Any]:
    points = []
    for s in range(10):
        r = 30 + grow + 9 * s
        for i in range(100):
            a = 2 * math.pi * i / 100
            kind = "start" if i == 0 else "end" if i == 99 else "smooth"
            x, y = round(320 + dx + r * math.cos(a), 2), round(240 + r * math.sin(a), 2)
            points.append([x, y, kind])
    return {"points": points, "closed": list(range(10)), "style": "ink"}


def scene() -> dict[str, Any]:
    return {
        "format": "inbetweener/scene",
        "version": 2,
        "canvas": {"width": 640, "height": 480, "fps": 12},
        "styles": {"ink": {"width": 1.5, "color": "#222222"}},
        "drawings": {"a": key(-60, 0), "b": key(60, 20)},
        "paths": {
            "tip": {"points": [[290, 240, "start"], [320, 170, "smooth"], [410, 240, "end"]]},
            "base": {"points": [[170, 240, "start"], [230, 300, "smooth"], [290, 240, "end"]]},
        },
        "layers": [
            {
                "name": "rings",
                "shots": [
                    {
                        "kind": "type1",
                        "keys": ["a", "b"],
                        "frames": 48,
                        "timing": {"ease": "in_out", "family": "sine"},
                        "parts": [
                            {"first": 0, "last": 999, "tip": 0, "base": 950,
                             "tip_path": "tip", "base_path": "base"}
                        ],
                    }
                ],
            }
        ],
    }  # fmt: skip


server: list[float] = []  # the server's own time for each edit (from its answer)


def preview_latency(b: Any, folder: Path) -> list[float]:
    path = folder / "rings.json"
    path.write_text(json.dumps(scene()))
    studio = Studio(path, cwd=folder)
    try:
        page = open_page(b, studio.url)
        page.click("#mode-preview")
        page.click("#ruler .cell[data-frame='24']")
        settle(page)
        out = []
        for k in range(EDITS):
            ms = page.evaluate(
                """(k) => new Promise((done) => {
                    const {store, preview, reader} = window.studio;
                    store.select({target: {type: 'drawing', name: 'b'}, point: k * 7});
                    const version = store.version + 1;
                    const t0 = performance.now();
                    reader.nudge(1, 0);  // the arrow key's edit: one point, one pixel
                    const wait = () => preview.version === version && preview.frame(24)
                        ? done(preview.lastLatency ?? performance.now() - t0)
                        : requestAnimationFrame(wait);
                    wait();
                })""",
                k,
            )
            out.append(float(ms))
            server.append(float(page.evaluate("() => window.studio.preview.summary.server_ms")))
        return out
    finally:
        studio.stop()


def slider_rate(b: Any, folder: Path) -> tuple[float, float]:
    path = folder / "obaq.json"
    path.write_text((EXAMPLES / "obaq.json").read_text())
    studio = Studio(path, cwd=folder)
    try:
        page = open_page(b, studio.url)
        page.wait_for_selector("#live-panel input[data-pot]")
        drag = """(ms) => new Promise((done) => {
                const input = document.querySelector('#live-panel input[data-pot]');
                const live = window.studio.live;
                live.startDrag(input.dataset.pot);
                const lo = Number(input.min), hi = Number(input.max);
                const r0 = live.redraws, t0 = performance.now();
                let frames = 0;
                const move = (now) => {
                    frames++;
                    input.value = String(lo + (hi - lo) * (0.5 + 0.5 * Math.sin(frames / 9)));
                    input.dispatchEvent(new Event('input', {bubbles: true}));
                    if (now - t0 < ms) requestAnimationFrame(move);
                    else { live.endDrag(); done([frames, live.redraws - r0, (now - t0) / 1000]); }
                };
                requestAnimationFrame(move);
            })"""
        page.evaluate(drag, 500)  # the first moments of a drag: the slider's sweep is computed
        frames, redraws, seconds = page.evaluate(drag, 1500)
        return redraws / seconds, frames / seconds
    finally:
        studio.stop()


def main() -> None:
    why = browser_missing()
    if why:
        sys.exit(f"cannot run: {why}")
    with tempfile.TemporaryDirectory() as tmp, browser() as b:
        folder = Path(tmp)
        times = preview_latency(b, folder)
        rate, display = slider_rate(b, folder)
    times.sort()
    print(f"preview after an edit (1,000 points, 48 frames; {EDITS} edits):")
    print(
        f"  median {statistics.median(times):.1f} ms, 90th percentile "
        f"{times[int(0.9 * len(times))]:.1f} ms, worst {times[-1]:.1f} ms (target: within 50 ms)"
    )
    print(f"  of which the server: median {statistics.median(server):.1f} ms")
    print(f"analog slider: {rate:.0f} redraws/s, display {display:.0f} frames/s (target: ≥ 60)")


if __name__ == "__main__":
    main()
