"""The studio never sends work to the wrong file (issue 20), in a real browser.

A session per tab: every request that reads or writes names its file, tab and revision;
journals belong to the tab's file; Discard deletes only what the tab owns. Edits made
while the server does not answer are journaled when it answers again, and meanwhile the
page asks nothing but one probe that backs off. A big drawing's autosave is a patch.
Playwright drives Debian's chromium against the real ``inbetweener studio``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any
from urllib.parse import urlparse

import pytest

from studio_browser import Studio, browser_marks, doc, drag, on_screen, open_page, settle

pytestmark = browser_marks()

EXAMPLES = Path(__file__).parent.parent / "examples"
JOURNALED = (
    "() => !window.studio.store.dirty"
    " || window.studio.journal.version === window.studio.store.version"
)


def journal_of(folder: Path, scene: str, tab: str) -> Any:
    return json.loads((folder / f".{scene}.{tab}.studio-journal.json").read_text())["doc"]


def tab_of(page: Any) -> str:
    return str(page.evaluate("() => window.studio.files.tab"))


def test_work_never_goes_to_the_wrong_file(chromium: Any, tmp_path: Path) -> None:
    """Tab B edits hop.json; tab C opens, discards the recovery offer for hop.json, opens
    big.json; B's next autosave goes to hop.json's journal; reloading C offers nothing for
    big.json, whose file is never touched."""
    hop, big = tmp_path / "hop.json", tmp_path / "big.json"
    hop.write_text((EXAMPLES / "wave.json").read_text())
    big.write_text((EXAMPLES / "glide.json").read_text())
    big_bytes = big.read_bytes()
    studio = Studio(hop, cwd=tmp_path)
    try:
        b = open_page(chromium, studio.url)
        b.click("#drawings li[data-drawing='up_left']")
        drag(b, (310, 148), (330, 120))
        b.wait_for_function(JOURNALED)
        tb = tab_of(b)
        assert journal_of(tmp_path, "hop.json", tb) == doc(b)

        c = open_page(chromium, studio.url, ready=False)
        c.wait_for_selector("#journal-discard")
        assert "Another tab, still open" in c.text_content("#dialog")
        c.click("#journal-discard")
        c.wait_for_selector("body[data-ready=true]")
        tc = tab_of(c)
        assert tc != tb
        # B's journal is B's: still there, still B's drawing.
        assert journal_of(tmp_path, "hop.json", tb) == doc(b)

        c.click("#open")
        c.fill("#dialog-input", "big.json")
        c.click("#dialog button[value=open]")
        c.wait_for_function("() => window.studio.store.path === 'big.json'")
        assert doc(c) == json.loads(big_bytes)

        drag(b, (330, 120), (340, 110))  # B's next edit
        b.wait_for_function(JOURNALED)
        b_doc = doc(b)
        assert b_doc["drawings"]["up_left"]["points"][0][:2] == pytest.approx([340, 110], abs=1.5)
        assert journal_of(tmp_path, "hop.json", tb) == b_doc
        assert not list(tmp_path.glob(".big.json*"))

        c.reload()
        c.wait_for_selector("body[data-ready=true]")
        assert c.locator("#dialog[open]").count() == 0
        assert c.evaluate("() => window.studio.store.path") == "big.json"
        assert doc(c) == json.loads(big_bytes)
        assert c.text_content("#file-name") == "big.json"

        b.keyboard.press("Control+s")
        b.wait_for_selector("#file-state.saved")
        assert json.loads(hop.read_text()) == b_doc
        assert big.read_bytes() == big_bytes
        assert not (tmp_path / f".hop.json.{tb}.studio-journal.json").exists()
        assert not b.errors and not c.errors
    finally:
        studio.stop()


def test_the_page_waits_for_the_server_and_journals_when_it_answers(
    chromium: Any, tmp_path: Path
) -> None:
    """While the server does not answer, edits ask nothing of it: one probe backs off (each
    probe is one request, and no other request is made). Once it answers, the edits made
    meanwhile are journaled without waiting for another edit."""
    scene = tmp_path / "wave.json"
    scene.write_text((EXAMPLES / "wave.json").read_text())
    studio = Studio(scene, cwd=tmp_path)
    port = urlparse(studio.url).port
    assert port is not None
    again = None
    try:
        page = open_page(chromium, studio.url)
        page.click("#drawings li[data-drawing='up_left']")
        drag(page, (310, 148), (320, 140))
        page.wait_for_function(JOURNALED)
        settle(page)
        asked: list[str] = []
        page.on("request", lambda r: asked.append(urlparse(r.url).path))
        studio.kill()

        drag(page, (320, 140), (330, 130))  # the first edit finds the server gone
        page.wait_for_function("() => !window.studio.connection.online")
        page.wait_for_selector(".message[data-source=offline]")
        # What found it gone: the requests of that edit, or one already on its way.
        others = [p for p in asked if p != "/api/ping"]
        assert len(others) <= 6, others
        # More edits while it is down: points dragged and nudged, each redrawn on screen.
        drag(page, (330, 130), (340, 120))
        for _ in range(5):
            page.keyboard.press("ArrowRight")
        page.wait_for_function("() => window.studio.connection.probes >= 4")
        assert [p for p in asked if p != "/api/ping"] == others
        probes = page.evaluate("() => window.studio.connection.probes")
        pings = asked.count("/api/ping")
        assert pings in (probes, probes + 1)  # (one may be on its way)
        edited = doc(page)
        assert edited["drawings"]["up_left"]["points"][0][:2] == pytest.approx([345, 120], abs=1.5)
        assert "unsaved" in page.text_content("#file-state")

        again = Studio(scene, cwd=tmp_path, port=port)
        page.wait_for_function("() => window.studio.connection.online")
        page.wait_for_function(JOURNALED)
        assert journal_of(tmp_path, "wave.json", tab_of(page)) == edited
        assert page.locator(".message[data-source=offline]").count() == 0
        settle(page)  # and the preview is asked for again
        assert json.loads(scene.read_text())["drawings"]["up_left"]["points"][0][:2] == [310, 148]
        assert not page.errors
    finally:
        studio.stop()
        if again is not None:
            again.stop()


def same_picture(a: bytes, b: bytes) -> bool:
    """Two screenshots that differ nowhere by more than a rounding (of antialiasing)."""
    import io

    import numpy as np
    from PIL import Image

    pa, pb = (np.asarray(Image.open(io.BytesIO(x)).convert("RGB"), dtype=int) for x in (a, b))
    return pa.shape == pb.shape and int(np.abs(pa - pb).max()) <= 8


def big_scene(strokes: int = 100, per: int = 200) -> dict[str, Any]:
    """One key drawing of strokes x per points (20,000): open arcs, like a dense sketch."""
    rows: list[list[Any]] = []
    for s in range(strokes):
        cx, cy = 40 + (s % 10) * 60, 40 + (s // 10) * 45
        for i in range(per):
            t = math.pi * i / (per - 1)
            kind = "start" if i == 0 else "end" if i == per - 1 else "smooth"
            rows.append([round(cx + 25 * math.cos(t), 3), round(cy - 18 * math.sin(t), 3), kind])
    return {
        "format": "inbetweener/scene",
        "version": 2,
        "canvas": {"width": 640, "height": 480, "fps": 12},
        "drawings": {"dense": {"points": rows}},
        "layers": [{"name": "l", "shots": [{"kind": "hold", "drawing": "dense", "frames": 1}]}],
    }


def test_a_20000_point_drawing_autosaves_a_patch_of_what_changed(
    chromium: Any, tmp_path: Path
) -> None:
    scene = tmp_path / "dense.json"
    scene.write_text(json.dumps(big_scene()))
    whole = len(scene.read_bytes())
    assert whole > 400_000
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        sent: list[tuple[str, int]] = []
        page.on(
            "request",
            lambda r: (
                sent.append((r.method, len(r.post_data_buffer or b"")))
                if urlparse(r.url).path == "/api/journal"
                else None
            ),
        )
        smoothed: list[int] = []  # points sent to /api/smooth
        page.on(
            "request",
            lambda r: (
                smoothed.append(len(json.loads(r.post_data or "{}").get("points", [])))
                if urlparse(r.url).path == "/api/smooth"
                else None
            ),
        )
        tab = tab_of(page)
        page.wait_for_function("() => window.studio.stage.drawnFresh > 0", timeout=60_000)
        page.evaluate("() => window.studio.store.select({point: 12345})")
        page.locator("#canvas").focus()
        page.evaluate("() => window.studio.stage.drawNow()")
        smoothed.clear()
        parts = page.evaluate("() => window.studio.stage.drawnPart")
        page.keyboard.press("ArrowRight")  # a point nudged
        page.wait_for_function(JOURNALED)
        page.wait_for_function(
            "() => window.studio.stage.drawnFresh === window.studio.store.version"
        )
        # Redrawn in part: its stroke's curve asked for (200 points, not 20,000), and only
        # the rectangle it covers painted again; the picture is the one a whole repaint makes.
        assert smoothed and max(smoothed) == 200, smoothed
        assert page.evaluate("() => window.studio.stage.drawnPart") > parts
        painted = page.locator("#canvas").screenshot()
        page.evaluate("() => { window.studio.stage.last = null; window.studio.stage.drawNow(); }")
        whole = page.locator("#canvas").screenshot()
        assert same_picture(painted, whole)
        got = doc(page)
        assert got["drawings"]["dense"]["points"][12345][0] == pytest.approx(
            big_scene()["drawings"]["dense"]["points"][12345][0] + 1, abs=0.01
        )
        assert journal_of(tmp_path, "dense.json", tab) == got
        # Then a point deleted, a point added (clicked), another nudged: each journal
        # request carries what changed, and the journal stays the page's document.
        page.keyboard.press("Delete")
        page.wait_for_function(JOURNALED)
        assert journal_of(tmp_path, "dense.json", tab) == doc(page)
        page.evaluate("() => window.studio.store.select({point: 500})")
        page.keyboard.press("2")
        page.mouse.click(*on_screen(page, 600, 470))
        page.wait_for_function(JOURNALED)
        assert len(doc(page)["drawings"]["dense"]["points"]) == 20_000
        assert journal_of(tmp_path, "dense.json", tab) == doc(page)
        page.keyboard.press("ArrowUp")
        page.wait_for_function(JOURNALED)
        assert journal_of(tmp_path, "dense.json", tab) == doc(page)
        assert sent and all(method == "PATCH" for method, _ in sent)
        assert max(n for _, n in sent) < 2_000, sent  # the whole document is > 400 kB
        assert not page.errors
    finally:
        studio.stop()


def test_off_this_machine_the_printed_address_carries_a_token(
    chromium: Any, tmp_path: Path
) -> None:
    """``--host 0.0.0.0``: without the token nothing answers; the printed address opens the
    studio, whose own requests and socket then carry it (a same-site cookie)."""
    import urllib.error
    import urllib.request

    scene = tmp_path / "wave.json"
    scene.write_text((EXAMPLES / "wave.json").read_text())
    studio = Studio(scene, cwd=tmp_path, host="0.0.0.0")
    try:
        assert "?token=" in studio.url
        bare = studio.url.split("?")[0]
        for url in (bare, bare + "api/session", bare + "static/js/main.js"):
            with pytest.raises(urllib.error.HTTPError) as err:
                urllib.request.urlopen(url)
            assert err.value.code == 403
        page = open_page(chromium, studio.url)
        page.evaluate("() => window.studio.store.change('x', d => d.canvas.fps = 6)")
        page.wait_for_function(JOURNALED)
        settle(page)  # the preview, over the socket
        page.goto(bare)  # the address without its token: the cookie carries it
        page.wait_for_selector("#journal-recover")
        page.click("#journal-recover")
        page.wait_for_selector("body[data-ready=true]")
        assert doc(page)["canvas"]["fps"] == 6
        assert not page.errors
    finally:
        studio.stop()


def test_half_sent_requests_are_not_held_open(tmp_path: Path) -> None:
    """Five requests whose heads never end: the server closes them (after HEADER_SECONDS),
    and answers whole requests meanwhile and after."""
    import socket
    import time
    import urllib.request

    from inbetweener.studio.server import HEADER_SECONDS

    studio = Studio(None, cwd=tmp_path)
    try:
        port = urlparse(studio.url).port
        assert port is not None
        held = []
        for _ in range(5):
            s = socket.create_connection(("127.0.0.1", port))
            s.sendall(b"GET /api/session HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ")
            s.settimeout(HEADER_SECONDS * 6)
            held.append(s)
        with urllib.request.urlopen(studio.url + "api/session") as ok:
            assert ok.status == 200
        t0 = time.monotonic()
        for s in held:
            assert s.recv(1024) == b""  # closed by the server (a timeout would raise)
            s.close()
        assert time.monotonic() - t0 < HEADER_SECONDS * 6
        with urllib.request.urlopen(studio.url + "api/session") as ok:
            assert ok.status == 200
    finally:
        studio.stop()
