"""Timing in the studio (issue 20), in a real browser: the onion skin's range and opacity
are the user's (and this tab's, kept over a reload); the exposure sheet says what each
layer exposes at each frame, and retimes a key or a hold by a drag of its cell.
Playwright drives Debian's chromium against the real ``inbetweener studio``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from studio_browser import Studio, browser_marks, doc, open_page, settle

pytestmark = browser_marks()

EXAMPLES = Path(__file__).parent.parent / "examples"

# Pixels of the canvas tinted as the onion skin tints (reddish before, greenish after),
# counted with the skins and without them.
TINTED = """() => {
    const c = document.querySelector('#canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) {
        const [r, g, b] = [d[i], d[i + 1], d[i + 2]];
        if (r > g + 40 && r > b + 40) n++;
        else if (g > r + 30 && g > b + 10) n++;
    }
    return n;
}"""


def onion_set(page: Any, *, range_: int | None = None, opacity: float | None = None) -> None:
    if range_ is not None:
        page.fill("#onion-range", str(range_))
        page.dispatch_event("#onion-range", "change")
    if opacity is not None:
        page.fill("#onion-opacity", str(opacity))


def skins(page: Any, n: int) -> list[Any]:
    """Wait until the picture drew ``n`` onion skins; what it drew: [offset, which, alpha]."""
    page.wait_for_function(f"() => window.studio.stage.onionDrawn.length === {n}")
    return list(page.evaluate("() => window.studio.stage.onionDrawn"))


def test_the_onion_skins_range_and_opacity_are_the_users(chromium: Any, tmp_path: Path) -> None:
    scene = tmp_path / "wave.json"
    scene.write_text((EXAMPLES / "wave.json").read_text())
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        settle(page)
        # Editing the first key of the three-key shot: range 1 shows the next key, 2 both.
        page.evaluate(
            "() => window.studio.store.select({shot: 1, target: {type: 'drawing', name: 'down'}})"
        )
        onion_set(page, range_=1)
        assert [s[1] for s in skins(page, 1)] == ["up_left"]
        onion_set(page, range_=2)
        assert sorted(s[1] for s in skins(page, 2)) == ["up_left", "up_right"]

        # The preview at frame 16 (the middle key): one frame each side, then three.
        page.click("#mode-preview")
        page.evaluate("() => window.studio.timeline.go(16)")
        onion_set(page, range_=1)
        near = skins(page, 2)
        assert sorted(s[1] for s in near) == [15, 17]
        page.wait_for_function("() => window.studio.preview.frames.size >= 3")
        one = page.evaluate(TINTED)
        page.click("#onion")  # off: what the frame itself has of those colours
        skins(page, 0)
        base = page.evaluate(TINTED)
        page.click("#onion")
        skins(page, 2)
        onion_set(page, range_=3)
        far = skins(page, 6)
        assert sorted(s[1] for s in far) == [13, 14, 15, 17, 18, 19]
        # The nearest are the most opaque; the set opacity is theirs.
        alpha = {s[0]: s[2] for s in far}
        assert alpha[-1] == alpha[1] == 0.45 > alpha[-2] > alpha[-3] > 0
        page.wait_for_function(
            f"() => (({TINTED})()) > {one}", timeout=15000
        )  # the frames came and were drawn
        three = page.evaluate(TINTED)
        onion_set(page, opacity=1)
        page.wait_for_function("() => window.studio.stage.onionDrawn[5]?.[2] === 1")
        opaque = page.evaluate(TINTED)
        onion_set(page, opacity=0)
        page.wait_for_function("() => window.studio.stage.onionDrawn[5]?.[2] === 0")
        none = page.evaluate(TINTED)
        assert none == base < one < three < opaque, (base, none, one, three, opaque)

        # This tab's preferences: a reload keeps them.
        page.reload()
        page.wait_for_selector("body[data-ready=true]")
        assert page.input_value("#onion-range") == "3"
        assert page.input_value("#onion-opacity") == "0"
        assert page.evaluate("() => [window.studio.onion.range, window.studio.onion.opacity]") == [
            3,
            0,
        ]
        assert page.errors == []
    finally:
        studio.stop()


def sheet_cells(page: Any, layer: int = 0) -> list[str]:
    return list(
        page.evaluate(
            f"""() => [...document.querySelectorAll('#xsheet tbody tr')].map(
                (tr) => tr.children[{layer + 1}].textContent)"""
        )
    )


def drag_cell(page: Any, frame: int, to: int, layer: int = 0) -> None:
    cell = page.locator(f"#xsheet tbody tr[data-frame='{frame}'] td").nth(layer)
    target = page.locator(f"#xsheet tbody tr[data-frame='{to}'] td").nth(layer)
    page.locator(f"#xsheet tbody tr[data-frame='{(frame + to) // 2}']").scroll_into_view_if_needed()
    a, b = cell.bounding_box(), target.bounding_box()
    assert a is not None and b is not None
    page.mouse.move(a["x"] + a["width"] / 2, a["y"] + a["height"] / 2)
    page.mouse.down()
    page.mouse.move(b["x"] + b["width"] / 2, b["y"] + b["height"] / 2, steps=4)
    page.mouse.up()


def test_the_exposure_sheet_shows_the_timing_and_retimes_by_a_drag(
    chromium: Any, tmp_path: Path
) -> None:
    """wave.json: ``down`` held 4 frames, then keys down, up_left, up_right 13 frames
    apart (12 frames each, the keys shared), then up_right held 6 frames: 35 frames."""
    scene = tmp_path / "wave.json"
    scene.write_text((EXAMPLES / "wave.json").read_text())
    studio = Studio(scene, cwd=tmp_path)
    try:
        page = open_page(chromium, studio.url)
        settle(page)
        page.wait_for_function("() => document.querySelectorAll('#xsheet tbody tr').length === 35")
        cells = sheet_cells(page)
        assert cells[0] == "down" and cells[1:4] == ["", "", ""]  # held
        assert cells[4] == "down" and cells[16] == "up_left" and cells[28] == "up_right"
        assert cells[5:16] == [str(k) for k in range(1, 12)]  # the inbetweens' numbers
        assert cells[29] == "up_right" and cells[30:] == [""] * 5
        keyed = page.evaluate(
            "() => [...document.querySelectorAll('#xsheet tr.key-row')]"
            ".map((r) => +r.dataset.frame)"
        )
        assert keyed == page.evaluate("() => window.studio.preview.summary.keys")

        # Drag up_left's cell four frames later: its transitions become 17 and 9 frames,
        # up_right stays where it was; the core's keys follow.
        drag_cell(page, 16, 20)
        assert doc(page)["layers"][0]["shots"][1]["frames"] == [17, 9]
        settle(page)
        page.wait_for_function("() => window.studio.preview.summary.keys.includes(20)")
        cells = sheet_cells(page)
        assert cells[16] == "12" and cells[20] == "up_left" and cells[28] == "up_right"

        # A hold dragged three frames down lasts three frames more: the scene too.
        drag_cell(page, 30, 33)
        assert doc(page)["layers"][0]["shots"][2]["frames"] == 9
        settle(page)
        page.wait_for_function("() => window.studio.preview.count === 38")
        page.wait_for_function("() => document.querySelectorAll('#xsheet tbody tr').length === 38")

        # Undoable, as every edit; a click on a frame shows it.
        page.click("#undo")
        page.click("#undo")
        assert doc(page)["layers"][0]["shots"][1]["frames"] == 13
        page.locator("#xsheet tbody tr[data-frame='7'] th").click()
        assert page.evaluate("() => window.studio.store.frame") == 7
        assert page.evaluate("() => window.studio.xsheet.moves") == 2
        assert page.errors == []
    finally:
        studio.stop()
