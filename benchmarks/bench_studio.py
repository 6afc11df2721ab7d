"""Benchmark of the studio (issue 10): the preview after an edit, and the live sliders.

Run:  python benchmarks/bench_studio.py

Needs Playwright and Debian's chromium (as the browser tests). The real ``inbetweener
studio`` serves a 1,000-point scene of 48 frames (two keys of ten closed strokes, one part
moving along curved paths); the page shows frame 24 in the preview, the onion skin on (the
studio's default). Each edit moves one point of the second key by a pixel, as the arrow key
does, on an idle page: the point is selected first, then the page is left until it asks
nothing more of the server (the other frames fetched). The time is measured in the browser
from the edit to the end of the preview's redraw of the recomputed frame: the page's own
work on the edit, the request, the server's validation, compilation, frame and encoding,
the transfer, the page's decoding and drawing. Target: within 50 ms. The onion skin's four
frames come in a second request; the time until they are drawn too is shown beside.

Then the sliders, moved once per display frame for 1.5 s from inside the page after a real
mouse press (as in the browser test): the share of display frames that drew the slider's
own position afresh (from its sweep, or a live answer for that position), and the share
that drew anything. "rested": the pointer rests on the slider until its sweep is here, as
a hand does on its way to press; "at once": pressed at once, the sweep on its way.
"""

from __future__ import annotations

import json
import math
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from common import QUICK

from studio_browser import (
    Studio,
    browser,
    browser_missing,
    drag_slider,
    frame_shares,
    mean_offset,
    open_page,
    settle,
)

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
EDITS = 5 if QUICK else 25
DRAG_MS = 500 if QUICK else 1500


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


# Every redraw of the preview (the stage is drawn inside the preview's "frames" event).
WATCH = """() => {
    const {preview, store} = window.studio;
    const emit = preview._emit.bind(preview);
    window.benchDraws = [];
    preview._emit = (what) => {
        emit(what);
        const all = preview.wanted().every((i) => preview.frames.has(i));
        const shown = !!preview.frame(store.frame);
        window.benchDraws.push([performance.now(), preview.version, shown, all]);
    };
}"""
IDLE = """() => { const p = window.studio.preview;
    return !p.fetching && !p.lane.busy && !p.onionLane.busy && p.frames.size === p.count; }"""
EDIT = """(k) => new Promise((done) => {
    const {store, preview, reader} = window.studio;
    const version = store.version + 1;
    window.benchDraws = [];
    const t0 = performance.now();
    reader.nudge(1, 0);  // the arrow key's edit: one point, one pixel
    const wait = () => {
        const d = window.benchDraws.filter((e) => e[1] === version);
        const first = d.find((e) => e[2]), all = d.find((e) => e[3]);
        if (first && all) done([first[0] - t0, all[0] - t0, preview.summary.server_ms]);
        else requestAnimationFrame(wait);
    };
    wait();
})"""


def preview_latency(b: Any, folder: Path) -> list[tuple[float, float, float]]:
    path = folder / "rings.json"
    path.write_text(json.dumps(scene()))
    studio = Studio(path, cwd=folder)
    try:
        page = open_page(b, studio.url)
        page.click("#mode-preview")
        page.click("#ruler .cell[data-frame='24']")
        settle(page)
        page.evaluate(WATCH)
        out = []
        for k in range(EDITS):
            page.evaluate(
                "(k) => window.studio.store.select({target: {type: 'drawing', name: 'b'},"
                " point: k * 7})",
                k,
            )
            time.sleep(0.4)  # past the preview's quiet time: it fetches the other frames
            page.wait_for_function(IDLE, timeout=30_000)
            time.sleep(0.05)
            first, onion, server = page.evaluate(EDIT, k)
            out.append((float(first), float(onion), float(server)))
        return out
    finally:
        studio.stop()


NUDGE = """() => new Promise((done) => {
    const {store, stage, reader} = window.studio;
    const t0 = performance.now();
    reader.nudge(1, 0);  // the arrow key's edit: one point, one pixel
    const sync = performance.now() - t0;  // the edit and what the page does at once
    const version = store.version;
    const wait = () => {
        if (stage.drawnFresh >= version) done([performance.now() - t0, sync]);
        else requestAnimationFrame(wait);
    };
    requestAnimationFrame(wait);
})"""


def dense_nudges(b: Any, folder: Path) -> list[tuple[float, float]]:
    """A point of the 20,000-point drawing nudged in the editor (the issue's sketch): the
    time from the edit to the drawing area drawn with the edited key's new curves."""
    from test_studio_sessions import big_scene

    path = folder / "dense.json"
    path.write_text(json.dumps(big_scene()))
    studio = Studio(path, cwd=folder)
    try:
        page = open_page(b, studio.url)
        settle(page)
        page.wait_for_function("() => window.studio.stage.drawnFresh > 0", timeout=60_000)
        out = []
        for k in range(EDITS):
            page.evaluate("(k) => window.studio.store.select({point: 137 + 797 * k})", k)
            page.wait_for_function(IDLE_EDIT, timeout=60_000)
            total, sync = page.evaluate(NUDGE)
            out.append((float(total), float(sync)))
        return out
    finally:
        studio.stop()


IDLE_EDIT = """() => { const {preview, journal, store} = window.studio;
    return !preview.lane.busy && !preview.onionLane.busy
        && (!store.dirty || journal.version === store.version); }"""


def drag(page: Any, index: int, *, rested: bool) -> dict[str, Any]:
    out = drag_slider(page, index, warm=rested, ms=DRAG_MS)
    out["rate"] = len(out["moves"]) / (DRAG_MS / 1000)
    out["some"], out["fresh"] = frame_shares(out)
    out["off"] = mean_offset(out)
    return out


def sliders(b: Any, folder: Path) -> list[tuple[str, dict[str, Any]]]:
    out = []
    for name, cases in (
        ("obaq", [("hop (every stroke moves), rested", 2, True), ("look, at once", 3, False)]),
        # A head's sweep takes seconds: the quick run does not wait for it.
        ("head_turn", [("yaw, at once", 0, False), *([] if QUICK else [("yaw, rested", 0, True)])]),
    ):
        path = folder / f"{name}.json"
        path.write_text((EXAMPLES / f"{name}.json").read_text())
        studio = Studio(path, cwd=folder)
        try:
            page = open_page(b, studio.url)
            page.click("#shots li[data-shot='0']")
            page.wait_for_selector("#live-panel input[data-pot]")
            time.sleep(0.5)
            for label, index, rested in cases:
                out.append((f"{name} {label}", drag(page, index, rested=rested)))
        finally:
            studio.stop()
    return out


def pct(values: list[float], q: float) -> float:
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))]


def main() -> None:
    why = browser_missing()
    if why:
        print(f"not measured: {why}")
        return
    load0 = os.getloadavg()
    with tempfile.TemporaryDirectory() as tmp, browser() as b:
        folder = Path(tmp)
        dense = dense_nudges(b, folder)
        edits = [] if "--dense" in sys.argv else preview_latency(b, folder)
        drags = [] if "--dense" in sys.argv else sliders(b, folder)
    load1 = os.getloadavg()
    print(f"load average {load0[0]:.2f} {load0[1]:.2f} before, {load1[0]:.2f} {load1[1]:.2f} after")
    total, sync = [d[0] for d in dense], [d[1] for d in dense]
    print(f"a point of a 20,000-point drawing nudged in the editor ({EDITS} edits):")
    print(
        f"  redrawn with its new curves: median {statistics.median(total):.1f} ms, 90th "
        f"percentile {pct(total, 0.9):.1f} ms (target: about 50 ms); the edit's own work "
        f"in the page: median {statistics.median(sync):.1f} ms"
    )
    if not edits:
        return
    first = [e[0] for e in edits]
    onion = [e[1] for e in edits]
    server = [e[2] for e in edits]
    page = [e[0] - e[2] for e in edits]
    print(f"preview after an edit (1,000 points, 48 frames; {EDITS} edits on an idle page):")
    print(
        f"  frame on screen: median {statistics.median(first):.1f} ms, 90th percentile "
        f"{pct(first, 0.9):.1f} ms, worst {max(first):.1f} ms (target: within 50 ms)"
    )
    print(
        f"  of which the server: median {statistics.median(server):.1f} ms, 90th "
        f"{pct(server, 0.9):.1f} ms; the page and the transfer: median "
        f"{statistics.median(page):.1f} ms, 90th {pct(page, 0.9):.1f} ms"
    )
    print(
        f"  with the onion skin's four frames: median {statistics.median(onion):.1f} ms, "
        f"90th {pct(onion, 0.9):.1f} ms"
    )
    print(f"sliders, moved once per display frame for {DRAG_MS / 1000:g} s:")
    for label, d in drags:
        waited = f"; sweep here after {d['waited']:.2f} s of rest" if "rested" in label else ""
        print(
            f"  {label}: {d['rate']:.0f} display frames/s, {d['fresh']:.3f} drawn afresh, "
            f"{d['some']:.3f} drawn; drawn {d['off']:.3f} from the slider's value on average; "
            f"{d['made']} positions in the table at the end{waited}"
        )


if __name__ == "__main__":
    main()
