"""Line weight and fixed onion frames in the studio (issue 20), in a real browser: a stylus
stroke's pressure becomes the width factors of its typed points, drawn so in the editor and
by the renderers from the saved file; the key's ink gets tapered ends; frames marked as fixed
onion skins are shown whatever frame is on screen, and kept with the tab's onion settings.
Playwright drives Debian's chromium against the real ``inbetweener studio``.
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from inbetweener.backends.raster import RasterCanvas
from inbetweener.scene import load_scene

from studio_browser import (
    Studio,
    browser_marks,
    click_at,
    on_screen,
    open_page,
    pen_stroke,
    settle,
)

pytestmark = browser_marks()

EXAMPLES = Path(__file__).parent.parent / "examples"

# Inked pixels of the canvas (darker than the grid's lines) in the page's rectangle
# [x0, x1) × [y0, y1) (CSS pixels).
INK_IN = """([x0, x1, y0, y1]) => {
    const c = document.querySelector('#canvas');
    const r = c.getBoundingClientRect(), k = c.width / r.width;
    const [cx, cy] = [(x0 - r.left) * k, (y0 - r.top) * k];
    const d = c.getContext('2d').getImageData(cx, cy, (x1 - x0) * k, (y1 - y0) * k).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) n += d[i] + d[i + 1] + d[i + 2] < 600;
    return n;
}"""

# Pixels of the canvas tinted as the fixed onion frames are (blue).
BLUE = """() => {
    const c = document.querySelector('#canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) n += d[i + 2] > d[i] + 40 && d[i + 2] > d[i + 1] + 25;
    return n;
}"""


def along(a: tuple[float, float], b: tuple[float, float], n: int) -> list[tuple[float, float]]:
    return [(a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t) for t in np.linspace(0, 1, n)]


def test_a_pressure_stroke_gets_a_width_profile_that_varies(chromium: Any, tmp_path: Path) -> None:
    studio = Studio(tmp_path / "weight.json", cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        page.keyboard.press("f")
        cdp = page.context.new_cdp_session(page)
        # A gentle arc, pressed harder and harder: light at its start, heavy at its end.
        path = [(120 + 4.0 * k, 250 - 60 * np.sin(np.pi * k / 100)) for k in range(101)]
        pen_stroke(cdp, page, path, np.linspace(0.1, 1.0, len(path)))
        page.wait_for_function("() => window.studio.pen.strokes === 1")
        rows = page.evaluate("() => window.studio.store.doc.drawings['key 1'].points")
        assert all(len(r) == 4 for r in rows), rows
        factors = [r[3] for r in rows]
        assert factors[0] < 0.5 < 1.5 < factors[-1], factors  # twice the pressure
        assert all(b > a for a, b in itertools.pairwise(factors))
        # Drawn so in the editor: the ink across the stroke near its end is much wider.
        page.evaluate("() => window.studio.stage.drawNow()")
        ends = []
        for x, y in (path[8], path[92]):
            sx, sy = on_screen(page, x, y)
            ends.append(page.evaluate(INK_IN, [sx - 2, sx + 2, sy - 30, sy + 30]))
        assert ends[1] > 2.5 * ends[0] > 0, ends
        # A stroke at one pressure: one weight all along it, twice that pressure.
        flat = along((120.0, 420.0), (500.0, 420.0), 60)
        pen_stroke(cdp, page, flat, np.full(len(flat), 0.7))
        page.wait_for_function("() => window.studio.pen.strokes === 2")
        rows = page.evaluate("() => window.studio.store.doc.drawings['key 1'].points")
        assert [r[2:] for r in rows[-2:]] == [["start", 1.4], ["end", 1.4]]
        assert not page.evaluate("() => window.studio.store.doc.drawings['key 1'].stroke_styles")

        # A point clicked into the weighted stroke takes its neighbours' weight.
        page.keyboard.press("p")
        page.evaluate("() => window.studio.store.select({point: 1})")
        page.keyboard.press("2")
        before = page.evaluate("() => window.studio.store.doc.drawings['key 1'].points")
        click_at(page, 266, 150)
        page.wait_for_function(
            f"() => window.studio.store.doc.drawings['key 1'].points.length === {len(before) + 1}"
        )
        rows = page.evaluate("() => window.studio.store.doc.drawings['key 1'].points")
        assert rows[2][2] == "smooth"
        assert rows[2][3] == pytest.approx((before[1][3] + before[2][3]) / 2, abs=1e-3)
        page.keyboard.press("Control+z")

        # The key's ink: tapered ends from the style editor, kept in the scene's style.
        page.fill("#style-taper-end", "40")
        page.dispatch_event("#style-taper-end", "change")
        d = page.evaluate("() => window.studio.store.doc")
        style = d["styles"][d["drawings"]["key 1"]["style"]]
        assert style["taper_end"] == 0.4
        page.fill("#style-taper-start", "250")
        page.dispatch_event("#style-taper-start", "change")
        assert "from 0 to 100" in (page.text_content("#drawing-style .reason") or "")
        settle(page)
        assert page.evaluate("() => window.studio.preview.error") is None

        # Saved and rendered: the file's rows carry the factors; the renderer draws them.
        page.focus("#canvas")
        page.keyboard.press("Control+s")
        page.wait_for_selector("#file-state.saved")
        saved = json.loads((tmp_path / "weight.json").read_text())
        assert [len(r) for r in saved["drawings"]["key 1"]["points"]][:2] == [4, 4]
        scene = load_scene(tmp_path / "weight.json")
        canvas = RasterCanvas((scene.width, scene.height), (scene.width, scene.height),
                              background=(1, 1, 1, 1))  # fmt: skip
        # the ink in a pixel: 0 (white) … 1 (the key's ink, #222222)
        pixels = (765 - canvas.render(scene.frame(0))[:, :, :3].astype(float).sum(axis=2)) / (
            765 - 3 * 0x22
        )
        light, heavy, tip = (
            pixels[:350, int(path[k][0]) - 2 : int(path[k][0]) + 2].sum() for k in (8, 55, 99)
        )  # (above the flat stroke)
        assert heavy > 2.5 * light > 0 and tip < light, (light, heavy, tip)  # the end tapered
        # The preview draws the frames' line weights as the server sends them.
        page.click("#mode-preview")
        page.wait_for_function("() => window.studio.preview.frame(0)")
        weights = page.evaluate("() => window.studio.preview.frame(0).layers[0].weights")
        assert sorted(weights) == ["0", "1"]
        page.evaluate("() => window.studio.stage.drawNow()")
        ends = []
        for x, y in (path[8], path[55]):
            sx, sy = on_screen(page, x, y)
            ends.append(page.evaluate(INK_IN, [sx - 2, sx + 2, sy - 30, sy + 30]))
        assert ends[1] > 1.5 * ends[0] > 0, ends
        assert not page.errors
    finally:
        studio.stop()


def test_fixed_onion_frames_are_shown_whatever_frame_is_on_screen(
    chromium: Any, tmp_path: Path
) -> None:
    scene = tmp_path / "wave.json"
    scene.write_text((EXAMPLES / "wave.json").read_text())
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        settle(page)
        page.click("#mode-preview")
        page.fill("#onion-range", "1")
        page.dispatch_event("#onion-range", "change")
        page.evaluate("() => window.studio.timeline.go(3)")
        page.focus("#canvas")
        page.keyboard.press("Shift+K")  # frame 4 fixed
        assert page.evaluate("() => window.studio.onion.fixed(window.studio.store.path)") == [3]
        assert page.get_attribute("#onion-fix", "aria-pressed") == "true"
        assert page.get_attribute(".ruler .cell[data-frame='3']", "class").split()[-1] == "fixed"
        # Far from it, the fixed frame is drawn beside the range's two.
        page.evaluate("() => window.studio.timeline.go(20)")
        page.wait_for_function("() => window.studio.stage.onionDrawn.length === 3")
        drawn = page.evaluate("() => window.studio.stage.onionDrawn")
        assert sorted(str(s[1]) for s in drawn) == ["19", "21", "3"]
        assert page.get_attribute("#onion-fix", "aria-pressed") == "false"
        page.wait_for_function(f"() => ({BLUE})() > 200")
        # So too while a key is edited.
        page.evaluate(
            "() => window.studio.store.select({shot: 1, target: {type: 'drawing', name: 'down'}})"
        )
        page.click("#mode-edit")
        page.wait_for_function(
            "() => window.studio.stage.onionDrawn.some(([d, f]) => d === 'fixed' && f === 3)"
        )
        # Kept with the tab's onion settings: a reload shows it again.
        page.reload()
        page.wait_for_selector("body[data-ready=true]")
        assert page.evaluate("() => window.studio.onion.fixed(window.studio.store.path)") == [3]
        assert page.text_content("#onion-fix") == "Fix (1)"
        # Unfixed from its own frame: gone.
        page.click("#mode-preview")
        page.evaluate("() => window.studio.timeline.go(3)")
        page.click("#onion-fix")
        assert page.evaluate("() => window.studio.onion.fixed(window.studio.store.path)") == []
        page.evaluate("() => window.studio.timeline.go(20)")
        page.wait_for_function(
            "() => window.studio.stage.onionDrawn.length === 2"
            " && !window.studio.stage.onionDrawn.some(([d]) => d === 'fixed')"
        )
        page.wait_for_function(f"() => ({BLUE})() < 20")
        assert not page.errors
    finally:
        studio.stop()


def test_the_editors_widths_are_the_renderers(chromium: Any, tmp_path: Path) -> None:
    """weight.js (the editor's picture of a key) gives the widths backends/weight.py gives
    the renderers, for the same curve: factors along it, tapers at its ends, a loop."""
    from inbetweener.backends.pen import stroke_polylines
    from inbetweener.backends.weight import stroke_weights
    from inbetweener.core.drawing import Drawing
    from inbetweener.frame import Layer
    from inbetweener.style import Style

    cases = [
        ([[20, 60, "start", 0.4], [70, 20, "smooth", 1.6], [120, 70, "corner"],
          [170, 30, "end", 0.2]], [], Style(width=6, taper_start=0.25, taper_end=0.1)),
        ([[50, 20, "start", 2], [80, 50, "smooth", 0.5], [50, 80, "smooth", 1], [20, 50, "end", 3]],
         [0], Style(width=3, taper_end=0.3)),
    ]  # fmt: skip
    studio = Studio(tmp_path / "w.json", cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        for rows, closed, style in cases:
            d = Drawing.from_rows(rows, closed=closed)
            (line,) = stroke_polylines(Layer(d, (style,)), tolerance=0.25)
            want = stroke_weights(line, d, 0, style)
            got = page.evaluate(
                """async ([line, rows, shut, style]) => {
                    const w = await import('/static/js/weight.js');
                    return Array.from(w.widthsAlong(line, rows, 0, rows.length - 1, shut, style));
                }""",
                [line.ravel().tolist(), rows, bool(closed),
                 {"width": style.width, "taper_start": style.taper_start,
                  "taper_end": style.taper_end}],
            )  # fmt: skip
            assert np.allclose(got, want, atol=1e-6), np.abs(np.array(got) - want).max()
        assert not page.errors
    finally:
        studio.stop()
