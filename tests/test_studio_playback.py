"""The preview playing in a real browser (static/js/playback.js): frames in order at the
clock's pace, fetched ahead of the play head, held while one is missing, stopped at the end.
Timed rates are the benchmark's (benchmarks/bench_playback.py), never asserted here."""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

from studio_browser import Studio, browser_marks, open_page

pytestmark = browser_marks()

EXAMPLES = Path(__file__).parent.parent / "examples"

RECORD = """() => { const {store, preview} = window.studio; window.__shown = [];
    if (window.__recording) return;
    window.__recording = true;
    const {player} = window.studio.timeline;
    store.on("frame", () => window.__shown.push(
        [store.frame, player.ahead().filter((i) => preview.frames.has(i)).length]));
}"""


def test_playing_shows_the_frames_in_order_fetched_ahead_and_stops_at_the_end(
    chromium: Any, tmp_path: Path
) -> None:
    scene = tmp_path / "obaq.json"
    scene.write_text((EXAMPLES / "obaq.json").read_text())
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        page.wait_for_function("() => window.studio.preview.count === 48", timeout=60_000)
        page.evaluate(RECORD)
        # Pressed at once: most frames are not fetched yet; the player fetches them ahead.
        page.uncheck("#loop")
        page.click("#play")
        page.wait_for_function("() => !window.studio.timeline.playing", timeout=60_000)
        shown = page.evaluate("() => window.__shown")
        frames = [f for f, _ in shown]
        assert frames[-1] == 47  # to the last frame, and stopped there (no loop)
        assert frames == sorted(set(frames))  # forward only, never a frame twice
        assert page.evaluate("() => window.studio.preview.frames.size") == 48
        # Every frame shown was here when due, and most of the time the next ones were too.
        assert sum(1 for _, ready in shown if ready > 0) >= len(shown) // 2

        # Looping from the last frame goes on from the first; the button stops it.
        page.evaluate(RECORD)
        page.check("#loop")
        page.click("#play")
        page.wait_for_function(
            "() => window.__shown.some(([f], k, all) => k > 0 && f < all[k - 1][0] && f < 10)",
            timeout=60_000,
        )
        page.click("#play")
        assert not page.evaluate("() => window.studio.timeline.playing")
        looped = [f for f, _ in page.evaluate("() => window.__shown")]
        wraps = sum(1 for a, b in itertools.pairwise(looped) if b < a)
        assert wraps == 1, looped  # on from the last frame to the first ones, once
        assert not page.errors
    finally:
        studio.stop()


def test_a_frame_not_yet_here_is_held_until_it_comes(chromium: Any, tmp_path: Path) -> None:
    scene = tmp_path / "obaq.json"
    scene.write_text((EXAMPLES / "obaq.json").read_text())
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        page.wait_for_function(
            "() => { const {preview} = window.studio; return preview.frames.size === 48"
            " && !preview.fetching && !preview.onionLane.busy; }",
            timeout=60_000,
        )
        # The frames' answers are held back (the real server answers them, later).
        held: list[Any] = []
        holding = [True]

        def hold(route: Any) -> None:
            if holding[0]:
                held.append(route)
            else:
                route.continue_()

        page.route("**/api/frames", hold)
        page.evaluate(
            "() => { const {preview} = window.studio; for (const k of [...preview.frames.keys()])"
            " if (k > 0) preview.frames.delete(k); }"
        )
        page.evaluate(RECORD)
        page.click("#play")
        page.wait_for_function("() => window.studio.timeline.player.held > 5", timeout=30_000)
        assert page.evaluate("() => window.studio.store.frame") == 0  # held, not skipped
        holding[0] = False
        for route in held:
            route.continue_()
        page.wait_for_function("() => window.studio.store.frame >= 3", timeout=30_000)
        page.click("#play")
        frames = [f for f, _ in page.evaluate("() => window.__shown")]
        assert frames == sorted(set(frames))
        assert not page.errors
    finally:
        studio.stop()
