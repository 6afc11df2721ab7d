"""Freehand strokes in the studio (issue 20), in a real browser: the pen's stroke becomes
typed points, by the SVG import's fitting, within the tolerance; corners where the pen
turned sharply; a loop closes; the pen's pressure is read from Pointer Events.
Playwright drives Debian's chromium against the real ``inbetweener studio``.
"""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from studio_browser import Studio, browser_marks, on_screen, open_page, pen_stroke, settle

pytestmark = browser_marks()


def draw(page: Any, path: list[tuple[float, float]]) -> None:
    """Press at the path's first point, move through every one, lift at the last."""
    page.mouse.move(*on_screen(page, *path[0]))
    page.mouse.down()
    for p in path[1:]:
        page.mouse.move(*on_screen(page, *p))
    page.mouse.up()


def along(corners: list[tuple[float, float]], step: float = 3.0) -> list[tuple[float, float]]:
    out = [corners[0]]
    for (ax, ay), (bx, by) in itertools.pairwise(corners):
        n = max(1, math.ceil(math.hypot(bx - ax, by - ay) / step))
        out += [(ax + (bx - ax) * k / n, ay + (by - ay) * k / n) for k in range(1, n + 1)]
    return out


def distance(a: np.ndarray, b: np.ndarray) -> float:
    """The largest distance from a sample of ``a`` to the polyline ``b``."""
    p0, d = b[:-1][None], np.diff(b, axis=0)[None]
    rel = a[:, None, :] - p0
    t = np.clip((rel * d).sum(axis=2) / np.maximum((d * d).sum(axis=2), 1e-12), 0, 1)
    near = p0 + t[..., None] * d
    return float(np.sqrt(((a[:, None, :] - near) ** 2).sum(axis=2)).min(axis=1).max())


def redraw(rows: list[Any], closed: list[int], method: str) -> list[np.ndarray]:
    from inbetweener.core.drawing import Drawing
    from inbetweener.core.smooth import smooth

    return smooth(Drawing.from_rows(rows, closed=closed), method=method, tolerance=0.05)  # type: ignore[arg-type]


def strokes_of(rows: list[Any]) -> list[list[Any]]:
    out: list[list[Any]] = []
    for r in rows:
        if r[2] == "start":
            out.append([])
        out[-1].append(r)
    return out


def test_a_freehand_stroke_becomes_typed_points_within_the_tolerance(
    chromium: Any, tmp_path: Path
) -> None:
    studio = Studio(tmp_path / "pen.json", cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        page.keyboard.press("f")
        assert page.get_attribute(".toolset button[aria-checked=true]", "data-tool") == "pen"
        tol = page.evaluate("() => window.studio.pen.tolerance")
        method = page.evaluate("() => window.studio.store.targetMethod()")
        # 1. A V: two straight lines; the pen turns sharply once.
        v = [(150.0, 150.0), (250.0, 330.0), (350.0, 150.0)]
        draw(page, along(v))
        page.wait_for_function("() => window.studio.pen.strokes === 1")
        rows = page.evaluate("() => window.studio.store.doc.drawings['key 1'].points")
        kinds = [r[2] for r in rows]
        assert kinds[0] == "start" and kinds[-1] == "end" and kinds.count("corner") == 1
        corner = rows[kinds.index("corner")]
        assert math.hypot(corner[0] - 250, corner[1] - 330) < 3.0
        last = page.evaluate("() => window.studio.pen.last")
        assert last["error"] <= tol
        info = page.text_content("#pen-info")
        assert f"{len(rows)} points" in info and "error" in info
        # 2. A half circle: smooth all along, a few points for some 150 samples.
        arc = [
            (300 + 90 * math.cos(t), 260 - 90 * math.sin(t)) for t in np.linspace(math.pi, 0, 150)
        ]
        arc = [(x, y + 120) for x, y in arc]
        draw(page, arc)
        page.wait_for_function("() => window.studio.pen.strokes === 2")
        # 3. A loop: it ends where it began, and is closed.
        loop = [
            (480 + 60 * math.cos(t), 120 + 50 * math.sin(t))
            for t in np.linspace(0, 2 * math.pi, 120)
        ]
        draw(page, loop)
        page.wait_for_function("() => window.studio.pen.strokes === 3")
        d = page.evaluate("() => window.studio.store.doc.drawings['key 1']")
        strokes = strokes_of(d["points"])
        assert len(strokes) == 3 and d.get("closed") == [2]
        assert "corner" not in [r[2] for r in strokes[1]] and len(strokes[1]) <= 10
        # Every stroke, as the core redraws its typed points, lies within the tolerance of
        # where the pointer went (and the other way round), give or take the pointer's
        # whole CSS pixels.
        scale = page.evaluate("() => window.studio.stage.view.scale")
        slack = tol + 1.0 / scale + 0.5
        lines = redraw(d["points"], d["closed"], method)
        for truth, line in zip([along(v, 0.5), arc, loop], lines, strict=True):
            pointer = np.array(truth)
            assert distance(pointer, line) < slack
            assert distance(line, pointer) < slack
        settle(page)
        assert page.evaluate("() => window.studio.preview.error") is None
        # An ordinary part of the key: undo takes the loop away, points drag as any.
        page.keyboard.press("Control+z")
        n = len(page.evaluate("() => window.studio.store.doc.drawings['key 1'].points"))
        assert n == len(strokes[0]) + len(strokes[1])
        page.keyboard.press("p")
        assert page.get_attribute(".toolset button[aria-checked=true]", "data-tool") == "points"
        page.keyboard.press("Control+s")
        page.wait_for_selector("#file-state.saved")
        saved = json.loads((tmp_path / "pen.json").read_text())
        assert len(saved["drawings"]["key 1"]["points"]) == n
        assert not saved["drawings"]["key 1"].get("stroke_styles")  # a mouse: no weight
        assert not page.errors
    finally:
        studio.stop()


INK_ROWS = """([y0, y1]) => {
    const c = document.querySelector('#canvas');
    const r = c.getBoundingClientRect(), k = c.width / r.width;
    const d = c.getContext('2d').getImageData(0, y0 * k, c.width, (y1 - y0) * k).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) n += d[i] + d[i + 1] + d[i + 2] < 200;
    return n;
}"""


def test_the_pen_reads_the_pressure_of_a_pen_device(chromium: Any, tmp_path: Path) -> None:
    """A stylus through Chrome's input protocol: the stroke's samples carry the pressure it
    sent, the stroke is fitted like any, and its width follows the pressure (its points'
    width factors), drawn so."""
    studio = Studio(tmp_path / "pen.json", cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        page.keyboard.press("f")
        cdp = page.context.new_cdp_session(page)
        path = along([(150.0, 150.0), (450.0, 210.0)], 4.0)
        pressures = np.linspace(0.2, 0.9, len(path))
        pen_stroke(cdp, page, path, pressures)
        page.wait_for_function("() => window.studio.pen.strokes === 1")
        ink = page.evaluate("() => window.studio.pen.lastInk")
        got = np.array([s[2] for s in ink])
        assert got.min() < 0.3 and got.max() > 0.8
        assert np.all(np.diff(got) >= -1e-6)  # as the pen pressed harder
        rows = page.evaluate("() => window.studio.store.doc.drawings['key 1'].points")
        assert [r[2] for r in rows] == ["start", "end"]  # a straight line: its two ends

        # Line weight: a light stroke and a heavy one, each of the width its pressure makes
        # (its points' width factors, twice the pressure: 0.5 keeps the style's width).
        assert rows[0][3] < 0.6 < 1.6 < rows[1][3]  # as the pen pressed harder
        light = along([(150.0, 300.0), (450.0, 300.0)], 4.0)
        pen_stroke(cdp, page, light, np.full(len(light), 0.25))
        page.wait_for_function("() => window.studio.pen.strokes === 2")
        heavy = along([(150.0, 400.0), (450.0, 400.0)], 4.0)
        pen_stroke(cdp, page, heavy, np.full(len(heavy), 1.0))
        page.wait_for_function("() => window.studio.pen.strokes === 3")
        d = page.evaluate("() => window.studio.store.doc")
        key = d["drawings"]["key 1"]
        assert [r[3] for r in key["points"][2:]] == [0.5, 0.5, 2.0, 2.0]
        assert not key.get("stroke_styles")  # one ink for the key: its weight is the points'
        page.evaluate("() => window.studio.stage.drawNow()")
        rows_of = [on_screen(page, 150.0, y)[1] for y in (300.0, 400.0)]
        light_px, heavy_px = (page.evaluate(INK_ROWS, [y - 12, y + 12]) for y in rows_of)
        assert heavy_px > 2.5 * light_px > 0, (light_px, heavy_px)
        assert not page.errors
    finally:
        studio.stop()
