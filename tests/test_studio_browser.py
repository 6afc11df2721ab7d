"""The studio in a real browser: an animator's session from the first click to the render.

Playwright drives Debian's chromium (headless) against the real ``inbetweener studio``
started in a child process. Skipped, with the reason, where either is missing.
"""

from __future__ import annotations

import io
import json
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from inbetweener.core.similarity import PathsAbout

from helpers import run_cli
from studio_browser import (
    Studio,
    browser_marks,
    click_at,
    doc,
    drag,
    drag_slider,
    drawn_frames,
    on_screen,
    open_page,
    settle,
)
from test_render import compare_golden

pytestmark = browser_marks()

EXAMPLES = Path(__file__).parent.parent / "examples"


def test_an_animator_draws_two_keys_and_a_path_and_renders_the_saved_scene(
    chromium: Any, tmp_path: Path
) -> None:
    scene = tmp_path / "hop.json"
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        # The first key, point by point, with all four function switches.
        strokes = [
            ("1", 200, 300), ("2", 260, 220), ("3", 320, 200), ("2", 380, 220), ("4", 440, 300),
        ]  # fmt: skip
        for key, x, y in strokes:
            page.keyboard.press(key)
            checked = page.get_attribute(".switches button[aria-checked=true]", "data-kind")
            assert checked == {"1": "start", "2": "smooth", "3": "corner", "4": "end"}[key]
            click_at(page, x, y)
        settle(page)
        key1 = doc(page)["drawings"]["key 1"]["points"]
        assert [p[2] for p in key1] == ["start", "smooth", "corner", "smooth", "end"]
        assert page.get_attribute(".switches button[aria-checked=true]", "data-kind") == "start"
        # Its smoothed curve came back from the core; the index shows on hover.
        assert page.evaluate("() => window.studio.stage.targetAnswer.lines.counts[0]") > 10
        page.mouse.move(*on_screen(page, 320, 200))
        assert page.text_content("#hover-tip") == "point 2 · corner"
        # Undo and redo every edit.
        page.keyboard.press("Control+z")
        assert len(doc(page)["drawings"]["key 1"]["points"]) == 4
        page.keyboard.press("Control+Shift+z")
        assert len(doc(page)["drawings"]["key 1"]["points"]) == 5

        # The second key: a duplicate, so it corresponds by construction; move its points.
        page.click("#drawing-dup")
        assert doc(page)["layers"][0]["shots"][0]["keys"] == ["key 1", "key 2"]
        drag(page, (320, 200), (330, 150))
        drag(page, (440, 300), (470, 290))
        drag(page, (200, 300), (240, 310))
        key2 = doc(page)["drawings"]["key 2"]["points"]
        assert key2[2][:2] == pytest.approx([330, 150], abs=1.5)
        assert doc(page)["drawings"]["key 1"]["points"][2][:2] == [320, 200]

        # A part over the whole drawing with its paths; bend the tip's path.
        page.click("#part-add")
        assert page.evaluate("() => window.studio.store.sel.target.type") == "path"
        click_at(page, 215, 250)
        settle(page)
        d = doc(page)
        part = d["layers"][0]["shots"][0]["parts"][0]
        tip_path = d["paths"][part["tip_path"]]["points"]
        assert [p[2] for p in tip_path] == ["start", "smooth", "end"]
        assert page.evaluate("() => window.studio.preview.ticks.length") >= 2

        # Preview: every frame, scrub, play.
        page.click("#mode-preview")
        settle(page)
        assert page.evaluate("() => window.studio.preview.count") == 13
        assert page.locator("#ruler .cell").count() == 13
        assert page.locator("#ruler .cell.key").count() == 2
        page.click("#ruler .cell[data-frame='6']")
        assert "frame 7 / 13" in page.text_content("#frame-label")
        page.click("#play")  # playing shows frame after frame (waited for, not timed)
        page.wait_for_function("() => window.studio.timeline.shown >= 8", timeout=30000)
        page.click("#play")
        assert not page.errors

        # Save, reload: the same scene; then render the saved file from the command line.
        page.keyboard.press("Control+s")
        page.wait_for_selector("#file-state.saved")
        saved = json.loads(scene.read_text())
        assert saved == doc(page)
        assert '"start"],\n' in scene.read_text()
        page.reload()
        page.wait_for_selector("body[data-ready=true]")
        assert doc(page) == saved
        assert page.locator("#dialog[open]").count() == 0
        out = tmp_path / "hop.gif"
        done = run_cli("render", str(scene), "-o", str(out), "--size", "160x120", "--quiet")
        assert done.returncode == 0, done.stderr
        assert getattr(Image.open(out), "n_frames", 1) == 13
    finally:
        studio.stop()


@pytest.mark.parametrize("about", ["centre", "fixed_point"])
def test_a_new_part_on_turned_keys_starts_from_the_arcs_type1_makes(
    chromium: Any, tmp_path: Path, about: PathsAbout
) -> None:
    """Keys turned half round: "+ Part with paths" draws the tip's and base's paths on the
    core's arcs (similarity.spiral_paths, about the centre or, as the shot's
    ``paths_about`` says, the keys' fixed point), a point every 30 degrees, not straight
    lines."""
    from inbetweener.core.similarity import spiral_paths

    xy = [(200, 200), (260, 170), (320, 200), (380, 230)]
    kinds = ["start", "smooth", "smooth", "end"]
    rows = [[x, y, k] for (x, y), k in zip(xy, kinds, strict=True)]
    turned = [
        [460 - x, 420 - y, k] for (x, y), k in zip(xy, kinds, strict=True)
    ]  # 180° about (230, 210)
    scene = tmp_path / "spin.json"
    scene.write_text(json.dumps({
        "format": "inbetweener/scene", "version": 2,
        "drawings": {"a": {"points": rows}, "b": {"points": turned}},
        "layers": [{"name": "spin", "shots": [
            {"kind": "type1", "keys": ["a", "b"], "frames": 13, "turn": -180,
             "paths_about": about}]}],
    }))  # fmt: skip
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        page.click("#shots li[data-shot='0']")
        page.click("#part-add")
        settle(page)
        d = doc(page)
        part = d["layers"][0]["shots"][0]["parts"][0]
        assert (part["first"], part["last"]) == (0, 3)  # tip 0, base 3
        za = [complex(x, y) for x, y in xy]
        zb = [complex(460 - x, 420 - y) for x, y in xy]
        tip, base = spiral_paths(
            za[0], za[3], zb[0], zb[3], np.linspace(0, 1, 7), turn=-180, about=about
        )
        for name, truth in ((part["tip_path"], tip), (part["base_path"], base)):
            points = d["paths"][name]["points"]
            assert [p[2] for p in points] == ["start"] + ["smooth"] * 5 + ["end"]
            got = np.array([complex(x, y) for x, y, _ in points])
            np.testing.assert_allclose(got, truth, atol=1e-9)
        assert not page.errors
    finally:
        studio.stop()


def test_edits_survive_a_killed_server(chromium: Any, tmp_path: Path) -> None:
    scene = tmp_path / "wave.json"
    scene.write_text((EXAMPLES / "wave.json").read_text())
    studio = Studio(scene, cwd=tmp_path)
    page = open_page(chromium, studio.url)
    page.click("#drawings li[data-drawing='up_left']")
    drag(page, (310, 148), (330, 120))
    moved = doc(page)["drawings"]["up_left"]["points"][0][:2]
    page.wait_for_selector("#file-state:has-text('autosaved')")
    studio.kill()  # mid-edit: nothing saved, the page still open
    again = Studio(scene, cwd=tmp_path)
    try:
        page.goto(again.url)
        page.click("#journal-recover")
        page.wait_for_selector("body[data-ready=true]")
        assert doc(page)["drawings"]["up_left"]["points"][0][:2] == moved
        assert "unsaved" in page.text_content("#file-state")
        assert json.loads(scene.read_text())["drawings"]["up_left"]["points"][0][:2] == [310, 148]
    finally:
        again.stop()


def test_a_scene_that_names_no_curve_is_edited_with_the_curve_the_film_draws(
    chromium: Any, tmp_path: Path
) -> None:
    from inbetweener.scene.model import SceneModel

    default = SceneModel.model_fields["curve"].default
    scene = tmp_path / "wave.json"
    scene.write_text((EXAMPLES / "wave.json").read_text())
    assert "curve" not in json.loads(scene.read_text())
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url, ready=False)
        asked: list[str] = []  # the curve generator of every curve the page asks for

        def note(request: Any) -> None:
            if request.url.endswith("/api/smooth"):
                asked.append(json.loads(request.post_data or "{}").get("method"))

        page.on("request", note)
        page.reload()
        page.wait_for_selector("body[data-ready=true]", timeout=15000)
        assert page.eval_on_selector("#curve", "e => e.value") == default
        page.click("#drawings li[data-drawing='up_left']")
        assert page.evaluate("() => window.studio.store.targetMethod()") == default
        page.wait_for_function("() => window.studio.stage.targetAnswer?.lines", timeout=15000)
        assert asked and set(asked) == {default}, asked
    finally:
        studio.stop()


def test_two_tabs_never_overwrite_each_other_silently(chromium: Any, tmp_path: Path) -> None:
    scene = tmp_path / "wave.json"
    scene.write_text((EXAMPLES / "wave.json").read_text())
    studio = Studio(scene, cwd=tmp_path)
    try:
        a = open_page(chromium, studio.url)
        b = open_page(chromium, studio.url)
        a.evaluate("() => window.studio.store.change('a', d => d.canvas.fps = 24)")
        a.keyboard.press("Control+s")
        a.wait_for_selector("#file-state.saved")
        b.evaluate("() => window.studio.store.change('b', d => d.canvas.fps = 6)")
        b.click("#save")
        b.wait_for_selector("#conflict-overwrite")
        assert "changed since" in b.text_content("#dialog")
        assert json.loads(scene.read_text())["canvas"]["fps"] == 24
        b.click("#dialog button[value=cancel]")
        b.wait_for_selector(".message[data-source=save]")
        assert "Not saved" in b.text_content(".message[data-source=save]")
    finally:
        studio.stop()


def test_load_errors_and_refusals_are_located_in_the_page(chromium: Any, tmp_path: Path) -> None:
    data = json.loads((EXAMPLES / "wave.json").read_text())
    data["layers"][0]["shots"][1]["parts"][0]["tip"] = 99
    scene = tmp_path / "bad.json"
    scene.write_text(json.dumps(data))
    broken = tmp_path / "broken.json"
    broken.write_text('{"format": "inbetweener/scene",\n "version": 2,,}')
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        page.wait_for_selector(".message[data-source=core]")
        text = page.text_content(".message[data-source=core]")
        assert "layers[0].shots[1].parts[0].tip" in text and "point 99 does not exist" in text
        page.click("#error-show")
        assert page.evaluate("() => window.studio.store.sel.shot") == 1
        # Keys that do not correspond: the page offers to align them.
        page.evaluate(
            "() => window.studio.store.change('x', d => { d.layers[0].shots[1].parts[0].tip = 0;"
            " d.drawings.up_left.points.splice(3, 0, [330, 160, 'smooth']); })"
        )
        page.wait_for_selector("#error-align")
        page.click("#error-align")
        page.click("#align-ok")
        page.wait_for_function(
            "() => !document.querySelector('.message[data-source=core]')"
            " || !document.querySelector('.message[data-source=core] .where')"
            "      .textContent.endsWith('keys[1]')"
        )  # (the chain's next key, up_right, may now be the one that differs)
        d = doc(page)
        assert len(d["drawings"]["down"]["points"]) == len(d["drawings"]["up_left"]["points"])
        # A file that is not JSON: its line and column.
        page.evaluate("() => window.studio.files.open('broken.json')")
        page.wait_for_selector(".message[data-source=load]")
        assert "broken.json:2:" in page.text_content(".message[data-source=load]")
    finally:
        studio.stop()


def live_panel(chromium: Any, studio: Studio, pot: str = "") -> Any:
    """A page of the studio with the first shot's live panel open (its slider ``pot``)."""
    page = open_page(chromium, studio.url)
    page.click("#shots li[data-shot='0']")
    page.wait_for_selector(f"#live-panel input[data-pot{f'={pot!r}' if pot else ''}]")
    return page


def shown_matches_the_core(page: Any, doc: Any, kind: str) -> None:
    """The lines on the screen are the core's figure at the values they were drawn for."""
    from inbetweener.backends.pen import stroke_polylines
    from inbetweener.studio.live import LIVE_TOLERANCE, LiveFigures

    shown = page.evaluate("() => window.studio.live.shown")
    lines = page.evaluate("() => window.studio.live.shownLines()")
    values = shown["values"]
    live = LiveFigures()
    layer = live._analog(doc, 0, 0, values) if kind == "analog" else live._turn(doc, 0, 0, values)
    core = stroke_polylines(layer, tolerance=LIVE_TOLERANCE)
    assert len(lines) == len(core)
    for a, b in zip(core, lines, strict=True):
        np.testing.assert_allclose(np.reshape(b, (-1, 2)), a, atol=1e-3, rtol=0)


def test_an_analog_slider_redraws_at_every_display_frame(chromium: Any, tmp_path: Path) -> None:
    scene = tmp_path / "obaq.json"
    scene.write_text((EXAMPLES / "obaq.json").read_text())
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = live_panel(chromium, studio)
        # Slider 2 is "hop": every stroke of the figure moves, the largest sweep (8 MB).
        # With its sweep here, every display frame draws the slider's own position from it
        # (how many frames a second the page gets is bench_studio.py's measure).
        warm = drawn_frames(drag_slider(page, 2, warm=True))
        assert all(how == "sweep" for _, _, _, how in warm)
        shown_matches_the_core(page, json.loads(scene.read_text()), "analog")
        # A drag begun at once (no sweep yet): the frames draw from the live socket or the
        # nearest position until the sweep is here; then from the sweep.
        drawn_frames(drag_slider(page, 3, warm=False))
        shown_matches_the_core(page, json.loads(scene.read_text()), "analog")
        # Keyframe the slider's value at the current frame into the shot's tracks.
        slider = page.locator("#live-panel input[data-pot]").nth(3)
        name = slider.get_attribute("data-pot")
        page.click(f"#live-panel button[data-key-pot='{name}']")
        tracks = doc(page)["layers"][0]["shots"][0]["tracks"][name]["keys"]
        assert [0, pytest.approx(float(slider.input_value()), abs=1e-3)] in tracks
        assert not page.errors
    finally:
        studio.stop()


def test_a_head_slider_draws_at_every_display_frame(chromium: Any, tmp_path: Path) -> None:
    scene = tmp_path / "head.json"
    scene.write_text((EXAMPLES / "head_turn.json").read_text())
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = live_panel(chromium, studio, "yaw")
        # At once: the head's sweep is made in the background, a projection per position;
        # the frames draw the nearest position made so far (or the live answer).
        drawn_frames(drag_slider(page, 0, warm=False))
        # Once the sweep is whole, every frame draws the slider's own position from it.
        warm = drawn_frames(drag_slider(page, 0, warm=True))
        assert all(how == "sweep" for _, _, _, how in warm)
        shown_matches_the_core(page, json.loads(scene.read_text()), "turn")
        assert not page.errors
    finally:
        studio.stop()


def test_the_real_server_refuses_foreign_hosts_and_origins(tmp_path: Path) -> None:
    studio = Studio(None, cwd=tmp_path)
    try:
        url = studio.url + "api/session"
        with urllib.request.urlopen(url) as ok:
            assert ok.status == 200
        foreign = urllib.request.Request(url, headers={"Host": "rebound.example"})
        with pytest.raises(urllib.error.HTTPError) as err:
            urllib.request.urlopen(foreign)
        assert err.value.code == 421
        post = urllib.request.Request(
            studio.url + "api/journal",
            data=b'{"doc": {}, "tab": "x"}',
            method="PUT",
            headers={"Content-Type": "application/json", "Origin": "http://evil.example"},
        )
        with pytest.raises(urllib.error.HTTPError) as err:
            urllib.request.urlopen(post)
        assert err.value.code == 403
        assert not list(tmp_path.glob(".*journal*"))
        assert "127.0.0.1" in studio.url
    finally:
        studio.stop()


# Events the goldens wait on (never a sleep): every curve the editor draws has its answer for
# the points as they are, and no redraw is pending; the CRT has the live answer for the
# sliders' values and no request is in flight.
EDIT_CURVES_HERE = """() => {
    const { stage, store } = window.studio;
    const names = [store.sel.target.name, ...stage.neighbours().map(([, n]) => n)];
    const method = store.targetMethod();
    return !stage.pending
        && names.every((n) => stage.curvesOf(n, store.doc.drawings[n], method)?.fresh);
}"""
LIVE_ANSWERED = """() => {
    const live = window.studio.live;
    return live.redraws > 0 && live.inFlight === 0 && live.wantKey === live.sentKey
        && live.fresh?.key === live.wantKey;
}"""


@pytest.mark.parametrize("view", ["edit", "preview", "crt"])
def test_main_views_match_the_goldens(
    chromium: Any, tmp_path: Path, view: str, update_goldens: bool
) -> None:
    name = "obaq" if view == "crt" else "wave"
    scene = tmp_path / f"{name}.json"
    scene.write_text((EXAMPLES / f"{name}.json").read_text())
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url, width=1280, height=800)
        if view == "edit":
            page.click("#shots li[data-shot='1']")
            page.click("#drawings li[data-drawing='up_left']")
            settle(page)
            # The edited drawing's curves and its onion-skin neighbours' have come, then a
            # picture made with them all.
            page.wait_for_function(EDIT_CURVES_HERE, timeout=30_000)
            page.evaluate("() => window.studio.stage.drawNow()")
            target = "#stage"
        elif view == "preview":
            page.click("#shots li[data-shot='1']")
            page.click("#mode-preview")
            page.click("#ruler .cell[data-frame='10']")
            settle(page)
            page.wait_for_function("() => window.studio.preview.frames.has(12)")
            page.evaluate("() => window.studio.stage.drawNow()")
            target = "#stage"
        else:
            page.wait_for_selector("#live-panel input[data-pot]")
            # The answer for the sliders as they are has come, and nothing more is asked.
            page.wait_for_function(LIVE_ANSWERED, timeout=30_000)
            page.evaluate("() => window.studio.live.settleScreen()")
            target = "#crt"
        png = page.locator(target).screenshot()
        pixels = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))
        golden = Path(__file__).parent / "goldens" / f"studio_{view}.png"
        if golden.exists() and not update_goldens:
            size = Image.open(golden).size
            assert pixels.shape[1::-1] == size, (
                f"the {view} view is {pixels.shape[1]}x{pixels.shape[0]}, its golden {size}: "
                "the page's layout changed; look at it, then run pytest --update-goldens"
            )
        compare_golden(f"studio_{view}", pixels, update_goldens, tol=8.0)
    finally:
        studio.stop()
