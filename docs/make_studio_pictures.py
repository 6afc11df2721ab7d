"""Makes the README's pictures of the studio from the real thing: the ``inbetweener studio``
command, driven in headless chromium by Playwright (run: python docs/make_studio_pictures.py).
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

from studio_browser import Studio, browser, browser_missing, on_screen, open_page, settle  # noqa: E402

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


def main() -> None:
    why = browser_missing()
    if why:
        sys.exit(f"cannot make the pictures: {why}")
    OUT.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp, browser() as b:
        edit_and_preview(b, Path(tmp))
        analog(b, Path(tmp))
    print("wrote", ", ".join(sorted(p.name for p in OUT.glob("studio-*.png"))))


if __name__ == "__main__":
    main()
