"""What confused a first-time user of the studio (issue 20), in a real browser: an empty
key is not an error; shortcuts do not fire while a checkbox or slider has the focus; L
closes a stroke into a valid one by itself; messages never move the drawing.
Playwright drives Debian's chromium against the real ``inbetweener studio``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from PIL import Image

from studio_browser import Studio, browser_marks, on_screen, open_page, settle

pytestmark = browser_marks()


def test_a_new_scene_shortcuts_in_fields_and_closing_a_loop(chromium: Any, tmp_path: Path) -> None:
    studio = Studio(tmp_path / "new.json", cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        settle(page)
        # An empty key: a hint, not a red error.
        page.wait_for_selector(".message[data-source=core]")
        core = page.locator(".message[data-source=core]")
        assert "info" in (core.get_attribute("class") or "")
        assert "click to place its first point" in core.text_content()
        assert page.locator(".message.error").count() == 0

        # Letters typed while a checkbox or a slider has the focus are not shortcuts.
        page.focus("#grid")
        page.keyboard.press("c")
        page.keyboard.press("d")
        assert page.evaluate("() => window.studio.store.kind") == "start"
        assert list(page.evaluate("() => Object.keys(window.studio.store.doc.drawings)")) == [
            "key 1"
        ]
        page.locator("#canvas").focus()
        page.keyboard.press("c")
        assert page.evaluate("() => window.studio.store.kind") == "corner"

        # Three points of an open stroke (no end yet), then L: closed, and valid at once.
        page.keyboard.press("1")
        top = page.evaluate("() => document.querySelector('#canvas').getBoundingClientRect().top")
        for x, y in ((200, 200), (300, 180), (260, 300)):
            page.mouse.click(*on_screen(page, x, y))
        # The hint went when the key got its points; the drawing did not move meanwhile.
        page.wait_for_function(
            "() => !document.querySelector('#messages').textContent.includes('first point')"
        )
        assert "A new scene" not in page.text_content("#messages")
        assert page.evaluate(
            "() => document.querySelector('#canvas').getBoundingClientRect().top"
        ) == pytest.approx(top)
        points = page.evaluate("() => window.studio.store.doc.drawings['key 1'].points")
        assert [p[:2] for p in points] == [[200, 200], [300, 180], [260, 300]]
        page.keyboard.press("l")
        d = page.evaluate("() => window.studio.store.doc.drawings['key 1']")
        assert d["closed"] == [0] and [p[2] for p in d["points"]] == ["start", "smooth", "end"]
        settle(page)
        assert page.evaluate("() => window.studio.preview.error") is None
        assert page.locator(".message[data-source=core]").count() == 0

        # "Saved …" goes once the scene is edited again.
        page.keyboard.press("Control+s")
        page.wait_for_selector(".message[data-source=save]")
        page.keyboard.press("ArrowRight")
        page.wait_for_function("() => !document.querySelector('.message[data-source=save]')")

        # Dialogs show their text, never "null" for a part they do not have.
        for button in ("#save-as", "#open"):
            page.click(button)
            page.wait_for_selector("#dialog[open]")
            assert "null" not in page.text_content("#dialog")
            page.click("#dialog button[value=cancel]")
        assert not page.errors
    finally:
        studio.stop()


def test_number_fields_refuse_what_the_scene_cannot_take(chromium: Any, tmp_path: Path) -> None:
    """No silent wrap (4294967298 frames became 2, 1e20 became 1661992960): the field keeps
    what was typed, says why beside it, and the scene keeps its value until it is right."""
    import json

    scene = tmp_path / "wave.json"
    scene.write_text((Path(__file__).parent.parent / "examples" / "wave.json").read_text())
    frames = json.loads(scene.read_text())["layers"][0]["shots"][1]["frames"]
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        page.click("#shots li[data-shot='1']")
        field = page.locator("#frames")
        now = "() => window.studio.store.doc.layers[0].shots[1].frames"
        for typed, why in (
            ("4294967298", "from 2 to 100000"),
            ("1e20", "from 2 to 100000"),
            ("100001", "from 2 to 100000"),
            ("1.5", "a whole number"),
            ("0", "from 2 to 100000"),
        ):
            field.fill(typed)
            field.press("Enter")
            field.blur()
            assert page.evaluate(now) == frames, typed
            assert why in page.text_content("[data-field=frames] .reason"), typed
            assert field.input_value() == typed
        field.fill("24")
        field.press("Enter")
        field.blur()
        page.wait_for_function(f"() => ({now})() === 24")
        assert page.locator("[data-field=frames] .reason:not(:empty)").count() == 0
        # The frame-step pair of keys, in the edit mode too.
        settle(page)
        page.locator("#canvas").focus()
        start = page.evaluate("() => window.studio.store.frame")
        for key in (".", ".", ","):
            page.keyboard.press(key)
        assert page.evaluate("() => window.studio.store.frame") == start + 1
        assert not page.errors
    finally:
        studio.stop()


def test_a_scene_of_a_figure_opens_on_the_figure(chromium: Any, tmp_path: Path) -> None:
    """Oba-Q (an analog figure, no key drawn) opens on its frames, not on an empty sheet."""
    scene = tmp_path / "obaq.json"
    scene.write_text((Path(__file__).parent.parent / "examples" / "obaq.json").read_text())
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        assert page.evaluate("() => window.studio.store.mode") == "preview"
        page.wait_for_function("() => window.studio.preview.frames.has(0)")
        assert "empty" not in page.text_content("#target-label").lower()
        assert not page.errors
    finally:
        studio.stop()


def test_an_export_says_the_films_length_where_it_is_seen(chromium: Any, tmp_path: Path) -> None:
    import json

    scene = tmp_path / "wave.json"
    scene.write_text((Path(__file__).parent.parent / "examples" / "wave.json").read_text())
    doc = json.loads(scene.read_text())
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url, height=600)
        page.select_option("#export-writer", "gif")
        page.fill("#export-output", "wave.gif")
        page.click("#export-go")
        page.wait_for_selector("#export-status[data-state=done]", timeout=120_000)
        text = page.text_content("#export-status")
        frames = page.evaluate("() => window.studio.preview.count")
        fps = doc["canvas"]["fps"]
        assert f"{frames} frames, {frames / fps:.2f} s at {fps} fps" in text
        assert "rendered in" in text
        # The film itself: a GIF as long as the scene (its held frames merged into one each).
        with Image.open(tmp_path / "wave.gif") as gif:
            canvas = doc["canvas"]
            assert gif.format == "GIF" and gif.size == (canvas["width"], canvas["height"])
            count = getattr(gif, "n_frames", 1)
            shown = 0
            for k in range(count):
                gif.seek(k)
                shown += gif.info["duration"]
        assert 1 < count <= frames
        assert abs(shown - 1000 * frames / fps) <= 10 * count
        box = page.locator("#export-status").bounding_box()
        assert box is not None and box["y"] + box["height"] <= 600  # on screen
        assert not page.errors
    finally:
        studio.stop()


def test_comma_and_full_stop_step_the_frames_in_either_mode(chromium: Any, tmp_path: Path) -> None:
    """The frame-step pair of keys (, and .) moves one frame back and on, from the edit
    canvas as from the preview, and the help lists them."""
    scene = tmp_path / "wave.json"
    scene.write_text((Path(__file__).parent.parent / "examples" / "wave.json").read_text())
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        settle(page)
        page.locator("#canvas").focus()
        assert page.evaluate("() => window.studio.store.frame") == 0
        for _ in range(3):
            page.keyboard.press(".")
        page.wait_for_function("() => window.studio.store.frame === 3")
        page.keyboard.press(",")
        page.wait_for_function("() => window.studio.store.frame === 2")
        assert page.evaluate("() => window.studio.store.mode") == "preview"
        page.keyboard.press(",")
        page.keyboard.press(",")
        page.wait_for_function("() => window.studio.store.frame === 0")
        page.keyboard.press(",")  # the play loop is on: back from the first is the last
        count = page.evaluate("() => window.studio.preview.count")
        page.wait_for_function(f"() => window.studio.store.frame === {count - 1}")
        page.click("#help")
        page.wait_for_selector("#help-dialog[open]")
        row = page.locator("#help-dialog tr", has_text="Previous / next frame (edit or preview)")
        assert row.locator("kbd").all_text_contents() == [",", "."]
        assert not page.errors
    finally:
        studio.stop()
