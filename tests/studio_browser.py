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


class Studio:
    """``inbetweener studio SCENE`` running in a child process; ``url`` is where it listens."""

    def __init__(self, scene: Path | None, *, cwd: Path, port: int = 0) -> None:
        args = [sys.executable, "-m", "inbetweener", "studio"]
        if scene is not None:
            args.append(str(scene))
        if port:
            args += ["--port", str(port)]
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
def running(scene: Path | None, *, cwd: Path) -> Iterator[Studio]:
    studio = Studio(scene, cwd=cwd)
    try:
        yield studio
    finally:
        studio.stop()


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
