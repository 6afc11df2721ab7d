"""Makes the README's pictures of the studio from the real thing: the ``inbetweener studio``
command, driven in headless chromium by Playwright (run: python docs/make_studio_pictures.py;
``... tools`` makes only the pictures of the drawing tools and the exposure sheet).
"""

from __future__ import annotations

import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).parent.parent
OUT = ROOT / "docs" / "images"
sys.path.insert(0, str(ROOT / "tests"))

from studio_browser import (  # noqa: E402
    Studio,
    browser,
    browser_missing,
    on_screen,
    open_page,
    pen_stroke,
    settle,
)

SIZE = {"width": 1440, "height": 900}


def edit_and_preview(b: object, folder: Path) -> None:
    """The wave: a key being edited over the onion skin of its neighbours, then the preview."""
    scene = folder / "wave.json"
    shutil.copy(ROOT / "examples" / "wave.json", scene)
    studio = Studio(scene, cwd=folder)
    try:
        page = open_page(b, studio.url, **SIZE)
        page.click("#shots li[data-shot='1']")
        page.click("#drawings li[data-drawing='up_left']")
        page.keyboard.press("3")
        settle(page)
        page.mouse.move(*on_screen(page, 291, 400))
        time.sleep(0.4)
        page.screenshot(path=str(OUT / "studio-edit.png"))
        page.click("#paths li[data-path='wrist_0']")
        page.select_option("#timing", "spacing")
        settle(page)
        time.sleep(0.4)
        page.screenshot(path=str(OUT / "studio-path.png"))
        page.keyboard.press("Control+z")
        page.click("#mode-preview")
        page.click("#ruler .cell[data-frame='9']")
        settle(page)
        page.wait_for_function("() => window.studio.preview.frames.has(11)")
        page.evaluate("() => window.studio.stage.drawNow()")
        time.sleep(0.3)
        page.screenshot(path=str(OUT / "studio-preview.png"))
    finally:
        studio.stop()


def analog(b: object, folder: Path) -> None:
    """Oba-Q's potentiometers and the CRT-style screen."""
    scene = folder / "obaq.json"
    shutil.copy(ROOT / "examples" / "obaq.json", scene)
    studio = Studio(scene, cwd=folder)
    try:
        page = open_page(b, studio.url, **SIZE)
        page.click("#mode-preview")
        page.click("#ruler .cell[data-frame='26']")
        settle(page)
        page.wait_for_function("() => window.studio.live.redraws > 0")
        time.sleep(0.5)
        page.evaluate("() => window.studio.live.settleScreen()")
        page.screenshot(path=str(OUT / "studio-analog.png"))
    finally:
        studio.stop()


def tools(b: object, folder: Path) -> None:
    """The pen (freehand strokes, their line weight along them from the pressure, the ink's
    tapered ends), the select tool's box, and the exposure sheet with a wide onion skin and
    a fixed onion frame."""
    import math

    studio = Studio(folder / "sketch.json", cwd=folder)
    try:
        page = open_page(b, studio.url, **SIZE)
        page.keyboard.press("f")
        cdp = page.context.new_cdp_session(page)  # type: ignore[attr-defined]
        n = 160
        head = [
            (320 + 110 * math.cos(2 * math.pi * k / n), 210 + 95 * math.sin(2 * math.pi * k / n))
            for k in range(n + 1)
        ]
        pen_stroke(cdp, page, head, [0.5] * len(head))
        page.wait_for_function("() => window.studio.pen.strokes === 1")
        for k, (y, f) in enumerate(((345, 0.35), (380, 0.65), (420, 1.0))):
            line = [(200 + 3 * i, y + 8 * math.sin(i / 9)) for i in range(81)]
            press = [f * (0.15 + 0.85 * math.sin(math.pi * i / 80)) for i in range(81)]
            pen_stroke(cdp, page, line, press)
            page.wait_for_function(f"() => window.studio.pen.strokes === {k + 2}")
        page.fill("#style-taper-start", "15")  # the key's ink: tapered ends
        page.dispatch_event("#style-taper-start", "change")
        page.fill("#style-taper-end", "30")
        page.dispatch_event("#style-taper-end", "change")
        page.focus("#canvas")
        settle(page)
        time.sleep(0.4)
        page.screenshot(path=str(OUT / "studio-pen.png"))
    finally:
        studio.stop()

    scene = folder / "wave.json"
    shutil.copy(ROOT / "examples" / "wave.json", scene)
    studio = Studio(scene, cwd=folder)
    try:
        page = open_page(b, studio.url, **SIZE)
        page.click("#shots li[data-shot='1']")
        page.click("#drawings li[data-drawing='up_left']")
        settle(page)
        page.keyboard.press("v")
        # A band round the raised arm, then a quarter turn less a little by the R key.
        a, z = on_screen(page, 330, 60), on_screen(page, 470, 250)
        page.mouse.move(*a)
        page.mouse.down()
        page.mouse.move(*z, steps=8)
        page.mouse.up()
        page.keyboard.press("r")
        settle(page)
        time.sleep(0.4)
        page.screenshot(path=str(OUT / "studio-select.png"))
        page.keyboard.press("Control+z")
        page.fill("#onion-range", "3")
        page.dispatch_event("#onion-range", "change")
        page.click("#mode-preview")
        page.evaluate("() => window.studio.timeline.go(3)")
        page.click("#onion-fix")  # frame 4, a fixed onion frame (blue)
        page.evaluate("() => window.studio.timeline.go(20)")
        settle(page)
        page.wait_for_function("() => window.studio.stage.onionDrawn.length === 7")
        page.locator("#xsheet tbody tr[data-frame='20']").scroll_into_view_if_needed()
        time.sleep(0.4)
        page.screenshot(path=str(OUT / "studio-xsheet.png"))
    finally:
        studio.stop()


def main() -> None:
    why = browser_missing()
    if why:
        sys.exit(f"cannot make the pictures: {why}")
    OUT.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp, browser() as b:
        if sys.argv[1:] != ["tools"]:
            edit_and_preview(b, Path(tmp))
            analog(b, Path(tmp))
        tools(b, Path(tmp))
    print("wrote", ", ".join(sorted(p.name for p in OUT.glob("studio-*.png"))))


if __name__ == "__main__":
    main()
