"""Select and transform in the studio (issue 20), in a real browser: a rubber band, Shift
and double clicks choose points; the box's handles and keys move, rotate, scale and flip
them; copy and paste work within and between keys. Each step is checked against the
geometry computed here, from the points before it.
Playwright drives Debian's chromium against the real ``inbetweener studio``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from studio_browser import Studio, browser_marks, on_screen, open_page

pytestmark = browser_marks()

EXAMPLES = Path(__file__).parent.parent / "examples"


def xy(page: Any, name: str) -> np.ndarray:
    rows = page.evaluate(f"() => window.studio.store.doc.drawings[{name!r}].points")
    return np.array([r[:2] for r in rows], dtype=float)


def selection(page: Any) -> list[int]:
    return list(page.evaluate("() => window.studio.select.selected()"))


def centre(p: np.ndarray) -> np.ndarray:
    return np.asarray((p.min(axis=0) + p.max(axis=0)) / 2)


def rotated(p: np.ndarray, deg: float, c: np.ndarray) -> np.ndarray:
    a = math.radians(deg)
    m = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    return np.asarray((p - c) @ m.T + c)


def world(page: Any, sx: float, sy: float) -> np.ndarray:
    got = page.evaluate(
        """([sx, sy]) => {
            const r = document.querySelector('#canvas').getBoundingClientRect();
            return window.studio.stage.view.toWorld(sx - r.left, sy - r.top);
        }""",
        [sx, sy],
    )
    return np.array(got, dtype=float)


def handle(page: Any, name: str) -> tuple[float, float]:
    h = page.evaluate(
        """(name) => {
            const r = document.querySelector('#canvas').getBoundingClientRect();
            const h = window.studio.select.handles(window.studio.stage.view)
                .find((h) => h.name === name);
            return [r.left + h.sx, r.top + h.sy];
        }""",
        name,
    )
    return float(h[0]), float(h[1])


def drag_screen(page: Any, a: tuple[float, float], b: tuple[float, float]) -> None:
    page.mouse.move(*a)
    page.mouse.down()
    page.mouse.move(*b, steps=8)
    page.mouse.up()


ROUND = 0.011  # the page keeps two decimals


def test_select_rotate_scale_flip_and_paste_between_keys(chromium: Any, tmp_path: Path) -> None:
    scene = tmp_path / "wave.json"
    scene.write_text((EXAMPLES / "wave.json").read_text())
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        page.click("#drawings li[data-drawing='up_left']")
        page.keyboard.press("v")
        assert page.get_attribute(".toolset button[aria-checked=true]", "data-tool") == "select"
        page.locator("#canvas").focus()

        # A rubber band round some points: exactly those inside it are selected.
        p = xy(page, "up_left")
        lo, hi = p.min(axis=0) - 5, centre(p)
        drag_screen(page, on_screen(page, *lo), on_screen(page, *hi))
        inside = [i for i, (x, y) in enumerate(p) if lo[0] <= x <= hi[0] and lo[1] <= y <= hi[1]]
        assert inside and selection(page) == inside
        # Shift+click adds a point; a double click takes its whole stroke.
        extra = next(i for i in range(len(p)) if i not in inside)
        page.keyboard.down("Shift")
        page.mouse.click(*on_screen(page, *p[extra]))
        page.keyboard.up("Shift")
        assert selection(page) == sorted([*inside, extra])
        page.mouse.dblclick(*on_screen(page, *p[20]))
        assert selection(page) == list(range(20, 28))  # stroke 2: points 20 to 27

        # Keys: rotate 15 degrees, scale by 1.1, flip, each about the box's centre.
        page.keyboard.press("Control+a")
        page.keyboard.press("r")
        np.testing.assert_allclose(xy(page, "up_left"), rotated(p, 15, centre(p)), atol=ROUND)
        q = xy(page, "up_left")
        page.keyboard.press(">")
        grown = (q - centre(q)) * 1.1 + centre(q)
        np.testing.assert_allclose(xy(page, "up_left"), grown, atol=ROUND)
        q = xy(page, "up_left")
        page.keyboard.press("h")
        flipped = q.copy()
        flipped[:, 0] = 2 * centre(q)[0] - q[:, 0]
        np.testing.assert_allclose(xy(page, "up_left"), flipped, atol=ROUND)

        # Handles: the south-east corner scales about the north-west one; the round handle
        # rotates about the centre by the angle the pointer turned.
        q = xy(page, "up_left")
        a = handle(page, "se")
        b = (a[0] + 40, a[1] + 25)
        drag_screen(page, a, b)
        w0, w1 = world(page, *a), world(page, *b)
        o = q.min(axis=0)
        scaled = o + (q - o) * (w1 - o) / (w0 - o)
        np.testing.assert_allclose(xy(page, "up_left"), scaled, atol=ROUND)
        q = xy(page, "up_left")
        c = centre(q)
        a = handle(page, "rotate")
        ca = on_screen(page, *c)
        arm = math.hypot(a[0] - ca[0], a[1] - ca[1])
        b = (ca[0] + arm, ca[1])  # from above the centre to its right: a quarter turn
        drag_screen(page, a, b)
        w0, w1 = world(page, *a) - c, world(page, *b) - c
        turn = math.degrees(math.atan2(w1[1], w1[0]) - math.atan2(w0[1], w0[0]))
        assert turn == pytest.approx(90, abs=1)
        np.testing.assert_allclose(xy(page, "up_left"), rotated(q, turn, c), atol=ROUND)

        # Drag a selected point: the whole selection moves with it.
        q = xy(page, "up_left")
        a = on_screen(page, *q[2])
        b = (a[0] + 30, a[1] - 20)
        drag_screen(page, a, b)
        np.testing.assert_allclose(
            xy(page, "up_left"), q + world(page, *b) - world(page, *a), atol=ROUND
        )
        page.keyboard.press("Control+z")
        np.testing.assert_allclose(xy(page, "up_left"), q, atol=1e-9)

        # Copy the key, paste it into another one: its strokes come after the others'.
        rows = page.evaluate("() => window.studio.store.doc.drawings.up_left.points")
        page.keyboard.press("Control+c")
        page.click("#drawings li[data-drawing='down']")
        before = page.evaluate("() => window.studio.store.doc.drawings.down.points")
        page.locator("#canvas").focus()
        page.keyboard.press("Control+v")
        after = page.evaluate("() => window.studio.store.doc.drawings.down.points")
        assert after == before + rows
        assert selection(page) == list(range(len(before), len(after)))
        # Within one key, a paste lands beside what was copied.
        page.keyboard.press("Control+c")
        page.keyboard.press("Control+v")
        again = page.evaluate("() => window.studio.store.doc.drawings.down.points")
        assert again[len(after) :] == [[round(x + 10, 2), round(y + 10, 2), k] for x, y, k in rows]
        # Part of a stroke pastes as a stroke of its own.
        page.keyboard.press("Escape")
        page.click("#drawings li[data-drawing='up_left']")
        page.locator("#canvas").focus()
        page.keyboard.down("Shift")
        for i in (1, 2, 3):
            page.mouse.click(*on_screen(page, *q[i]))
        page.keyboard.up("Shift")
        page.keyboard.press("Control+c")
        page.keyboard.press("Control+v")
        pasted = page.evaluate("() => window.studio.store.doc.drawings.up_left.points")[-3:]
        assert [r[2] for r in pasted] == ["start", rows[2][2], "end"]
        assert not page.errors
    finally:
        studio.stop()
