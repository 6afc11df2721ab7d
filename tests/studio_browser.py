"""Helpers for driving the real studio in a real browser (Playwright and Debian's chromium).

Used by the browser tests, the studio benchmark and the script that makes the README's
pictures. The server is the real command, ``inbetweener studio``, in a child process.
"""

from __future__ import annotations

import contextlib
import os
import queue
import shutil
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

CHROMIUM = os.environ.get("INBETWEENER_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def browser_missing() -> str | None:
    """Why the browser tests cannot run here, or None."""
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "the playwright package is not installed (pip install playwright)"
    if not (Path(CHROMIUM).exists() or shutil.which(CHROMIUM)):
        return f"no chromium at {CHROMIUM} (apt-get install chromium)"
    return None


def browser_marks() -> list[Any]:
    """The marks of a browser test module (``pytestmark = browser_marks()``): marked
    ``browser``, and skipped with the reason where Playwright or chromium is missing."""
    import pytest

    why = browser_missing()
    return [pytest.mark.browser, pytest.mark.skipif(why is not None, reason=str(why))]


class Studio:
    """``inbetweener studio SCENE`` running in a child process; ``url`` is where it listens."""

    def __init__(self, scene: Path | None, *, cwd: Path, port: int = 0, host: str = "") -> None:
        args = [sys.executable, "-m", "inbetweener", "studio"]
        if scene is not None:
            args.append(str(scene))
        if port:
            args += ["--port", str(port)]
        if host:
            args += ["--host", host]
        env = dict(os.environ, PYTHONUNBUFFERED="1")
        self.proc = subprocess.Popen(
            args, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
        )
        lines: queue.Queue[str] = queue.Queue()

        def read() -> None:
            assert self.proc.stdout is not None
            for line in self.proc.stdout:
                lines.put(line)

        threading.Thread(target=read, daemon=True).start()
        self.output: list[str] = []
        deadline = time.monotonic() + 30
        self.url = ""
        while time.monotonic() < deadline:
            try:
                line = lines.get(timeout=0.2)
            except queue.Empty:
                if self.proc.poll() is not None:
                    break
                continue
            self.output.append(line)
            if line.startswith("open http://"):
                self.url = line.split()[1]
                break
        if not self.url:
            self.kill()
            raise RuntimeError("the studio did not start:\n" + "".join(self.output))

    def kill(self) -> None:
        """Stop it at once, as a crash would (no chance to write anything)."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGKILL)
        self.proc.wait(timeout=10)

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.kill()


@contextlib.contextmanager
def browser() -> Iterator[Any]:
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS)
        try:
            yield b
        finally:
            b.close()


def open_page(b: Any, url: str, *, width: int = 1280, height: int = 800, ready: bool = True) -> Any:
    page = b.new_page(viewport={"width": width, "height": height})
    page.errors = []
    page.on("pageerror", lambda e: page.errors.append(str(e)))
    page.goto(url)
    if ready:
        page.wait_for_selector("body[data-ready=true]", timeout=15000)
    return page


def doc(page: Any) -> Any:
    """The scene document the page holds."""
    return page.evaluate("() => window.studio.store.doc")


def click_at(page: Any, x: float, y: float) -> None:
    """Click at the scene point (x, y)."""
    page.mouse.click(*on_screen(page, x, y))


def drag(page: Any, a: tuple[float, float], b: tuple[float, float]) -> None:
    """Press at the scene point ``a``, move to ``b`` in a few steps, lift."""
    page.mouse.move(*on_screen(page, *a))
    page.mouse.down()
    page.mouse.move(*on_screen(page, *b), steps=6)
    page.mouse.up()


def on_screen(page: Any, x: float, y: float) -> tuple[float, float]:
    """Page coordinates of the scene point (x, y) in the drawing area."""
    sx, sy = page.evaluate(
        """([x, y]) => {
            const r = document.querySelector('#canvas').getBoundingClientRect();
            const [sx, sy] = window.studio.stage.view.toScreen(x, y);
            return [r.left + sx, r.top + sy];
        }""",
        [x, y],
    )
    return float(sx), float(sy)


def settle(page: Any) -> None:
    """Wait until the page has the preview of its current document."""
    page.wait_for_function(
        "() => window.studio.preview.version === window.studio.store.version", timeout=15000
    )


# A drag of a live slider: pressed with the mouse, then moved once per display frame from
# inside the page (Playwright's own mouse moves arrive some 30 times a second, a real mouse
# 125 to 1000 times); each move is a real input event through the page's handler. The page
# logs what each display frame drew: [frame time, slider value, drawn value, from where];
# ``made`` is how many of the slider's positions its sweep holds at the end. The drag goes on
# past ``ms`` until a frame has drawn (a cold head's first projection may take seconds).
SLIDER_MOVES = """([index, ms, untilDrawn]) => new Promise((done) => {
    const input = document.querySelectorAll('#live-panel input[data-pot]')[index];
    const live = window.studio.live;
    const lo = Number(input.min), hi = Number(input.max);
    const t0 = performance.now(), moves = [];
    const move = (now) => {
        const u = 0.5 + 0.5 * Math.sin(moves.length / 9);
        input.value = String(lo + (hi - lo) * u);
        input.dispatchEvent(new Event('input', {bubbles: true}));
        moves.push([now, Number(input.value)]);
        // On a busy machine the first picture may come after ``ms``: drag on until it has.
        const waiting = untilDrawn && live.trace.length === 0 && now - t0 < 120000;
        if (now - t0 < ms || waiting) requestAnimationFrame(move);
        else done({moves, trace: live.trace, made: live.sweep(input.dataset.pot)?.count ?? 0});
    };
    requestAnimationFrame(move);
})"""


def drag_slider(page: Any, index: int, *, warm: bool, ms: int = 1500) -> dict[str, Any]:
    """Drag slider ``index``; ``warm``: first rest the pointer on it until its sweep is here."""
    slider = page.locator("#live-panel input[data-pot]").nth(index)
    box = slider.bounding_box()
    assert box is not None
    page.mouse.move(box["x"] + 4, box["y"] + box["height"] / 2)
    t0 = time.perf_counter()
    if warm:  # as a hand does before it presses: the sweep is asked for on the way
        pot = slider.get_attribute("data-pot")
        page.wait_for_function(f"() => window.studio.live.sweep('{pot}')?.done", timeout=120_000)
    waited = time.perf_counter() - t0
    page.mouse.down()
    out: dict[str, Any] = page.evaluate(SLIDER_MOVES, [index, ms, True])
    page.mouse.up()
    out["waited"] = waited  # seconds the pointer rested before the press
    return out


def frame_shares(out: dict[str, Any]) -> tuple[float, float]:
    """Of the drag's display frames: the share that drew anything, and the share that drew a
    fresh picture of the slider's current position (from the sweep, or a live answer for
    that very position; at the value the slider had, which is this frame's move or, when
    the page drew before the move in the same frame, the last one)."""
    drawn = {t[0]: t for t in out["trace"]}
    moves = out["moves"]
    some = fresh = 0
    for n, (now, value) in enumerate(moves):
        d = drawn.get(now)
        if d is None:
            continue
        some += 1
        # The first frame may draw before the first move: where the press put the slider.
        now_or_before = n == 0 or d[1] in (value, moves[n - 1][1])
        same = abs(d[2] - d[1]) < 1e-4  # a position's value, as the page computes it
        fresh += d[3] in ("sweep", "live") and same and now_or_before
    return some / len(moves), fresh / len(moves)


def drawn_frames(out: dict[str, Any]) -> list[tuple[float, float, float, str]]:
    """What the drag's display frames drew, checked frame by frame whatever the machine's
    load: each entry [time, slider value, drawn value, from where]; a frame drawn from the
    sweep or a live answer drew the slider's own position (the rates are the benchmark's)."""
    frames = [(float(t), float(v), float(d), str(how)) for t, v, d, how in out["trace"]]
    assert frames, "no display frame of the drag drew anything"
    for t, v, d, how in frames:
        assert how in ("sweep", "live", "near", "late"), how
        if how in ("sweep", "live"):
            assert abs(d - v) < 1e-4, f"frame at {t:.0f} ms drew {d} for the slider at {v}"
    return frames


def mean_offset(out: dict[str, Any]) -> float:
    """How far, in the slider's units, what a display frame drew was from the slider's value
    then, on average over the frames that drew."""
    drawn = {t[0]: t for t in out["trace"]}
    off = [abs(drawn[now][2] - drawn[now][1]) for now, _ in out["moves"] if now in drawn]
    return sum(off) / len(off) if off else float("nan")


def pen_stroke(cdp: Any, page: Any, path: list[tuple[float, float]], forces: Any) -> None:
    """A stylus's stroke (pointerType "pen", with its force) through Chrome's input protocol."""
    for k, (p, force) in enumerate(zip(path, forces, strict=True)):
        x, y = on_screen(page, *p)
        kind = "mousePressed" if k == 0 else "mouseMoved"
        cdp.send(
            "Input.dispatchMouseEvent",
            {"type": kind, "x": x, "y": y, "button": "left", "buttons": 1,
             "clickCount": 1, "pointerType": "pen", "force": float(force)},
        )  # fmt: skip
    x, y = on_screen(page, *path[-1])
    cdp.send(
        "Input.dispatchMouseEvent",
        {"type": "mouseReleased", "x": x, "y": y, "button": "left", "buttons": 0,
         "clickCount": 1, "pointerType": "pen"},
    )  # fmt: skip
