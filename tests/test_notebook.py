"""The notebook face: SVG pictures, animated previews, IPython formatters, live sliders.

Every picture is read back by a real parser (xml.etree) and counted; every preview's
embedded media is decoded (PyAV for the videos, Pillow for the animated images) and its
frames counted.
"""

from __future__ import annotations

import base64
import io
import json
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

import av
import numpy as np
import pytest
from PIL import Image

import inbetweener as ib
from inbetweener.analog import builtin
from inbetweener.errors import InbetweenerError, OptionError
from inbetweener.frame import Frame, Layer
from inbetweener.notebook import NotebookError, Preview, interact_head, preview, register, show
from inbetweener.scene import load_scene
from inbetweener.style import Style
from inbetweener.surface import Surface, View

SVG = "{http://www.w3.org/2000/svg}"
EXAMPLES = Path(__file__).parent.parent / "examples"
ROWS = [
    (0, 60, "start"),
    (40, 20, "smooth"),
    (90, 10, "smooth"),
    (170, 90, "corner"),
    (220, 60, "smooth"),
    (260, 80, "end"),
    (0, 120, "start"),
    (130, 150, "end"),
]


@pytest.fixture
def drawing() -> ib.Drawing:
    return ib.Drawing.from_rows(ROWS)


def parse(svg: str) -> ET.Element:
    root = ET.fromstring(svg)
    assert root.tag == f"{SVG}svg"
    for value in re.findall(r'="(-?[\d.]+)"', svg):
        assert np.isfinite(float(value))
    return root


def paths(root: ET.Element) -> list[ET.Element]:
    return root.findall(f".//{SVG}path")


# -- pictures -----------------------------------------------------------------------------


def test_a_drawing_is_one_path_per_stroke_with_its_points_marked(drawing: ib.Drawing) -> None:
    root = parse(show(drawing).svg)
    assert len(paths(root)) == len(drawing.strokes) == 2
    circles = root.findall(f".//{SVG}circle")
    squares = root.findall(f".//{SVG}rect")[1:]  # the first is the background
    assert len(squares) == 1  # the corner
    assert len(circles) == len(drawing) - 1
    hollow = [c for c in circles if c.get("fill") == "none"]
    assert len(hollow) == 3  # the smooth points; start and end points are dots
    width, height = float(root.get("width", 0)), float(root.get("height", 0))
    assert width <= 480 and height <= 360 and max(width / 480, height / 360) > 0.99


def test_the_strokes_are_inked_two_pixels_wide_whatever_the_units(drawing: ib.Drawing) -> None:
    tiny = drawing.with_points(drawing.points / 1000)
    for d in (drawing, tiny):
        root = parse(show(d).svg)
        assert {p.get("stroke-width") for p in paths(root)} == {"2"}
        assert {c.get("r") for c in root.findall(f".//{SVG}circle")} == {"3.5"}


def test_control_triangles_add_one_closed_path_per_segment(drawing: ib.Drawing) -> None:
    root = parse(show(drawing, controls=True).svg)
    segments = len(drawing) - len(drawing.strokes)
    triangles = [p for p in paths(root) if p.get("d", "").endswith("Z")]
    assert len(triangles) == segments
    assert len(paths(root)) == segments + len(drawing.strokes)
    # Q lies outside the points' box here: the picture is widened to hold the triangles.
    q = ib.tangent_controls(drawing)
    assert np.nanmin(q[:, 1]) < drawing.points[:, 1].min()


def test_styles_marks_and_a_fixed_box(drawing: ib.Drawing) -> None:
    red = Style(width=3, color=(1, 0, 0, 1))
    root = parse(show((drawing, red), marks=False, box=(0, 0, 520, 300)).svg)
    assert {p.get("stroke") for p in paths(root)} == {"#ff0000"}
    assert root.findall(f".//{SVG}circle") == []
    assert root.get("width") == "480"
    per_stroke = (red, Style(color=(0, 0, 1, 1)))
    root = parse(show((drawing, per_stroke)).svg)
    assert [p.get("stroke") for p in paths(root)] == ["#ff0000", "#0000ff"]
    with pytest.raises(OptionError, match="1 styles given for a drawing of 2 strokes"):
        show((drawing, [red]))
    with pytest.raises(TypeError, match="cannot draw a int"):
        show(3)


def test_degenerate_drawings_still_make_valid_pictures() -> None:
    flat = ib.Drawing.from_rows([(0, 5, "start"), (10, 5, "smooth"), (20, 5, "end")])
    upright = ib.Drawing.from_rows([(5, 0, "start"), (5, 10, "end")])
    dot = ib.Drawing.from_rows([(3, 3, "start"), (3, 3, "end")])
    for d in (flat, upright, dot):
        assert len(paths(parse(show(d, controls=True).svg))) >= 1


def test_many_drawings_frames_and_layers_share_one_picture(drawing: ib.Drawing) -> None:
    frames = ib.type2(
        drawing, tip=0, base=5, tip_path=[[0, 60], [50, 60]], base_path=[[260, 80], [310, 80]]
    )
    root = parse(show(*frames).svg)
    assert len(paths(root)) == 2 * len(frames.template.strokes)
    assert len(paths(parse(show(list(frames)).svg))) == 4
    layer = Layer(drawing, (Style(),) * 2, opacity=0.5)
    root = parse(show(Frame(0, (layer,))).svg)
    assert root.find(f".//{SVG}g[@opacity='0.5']") is not None


def test_a_dense_drawing_is_not_marked_unless_asked() -> None:
    drawn = builtin("obaq").draw()
    assert len(drawn.drawing) > 400
    assert parse(show(drawn.drawing).svg).findall(f".//{SVG}circle") == []
    marked = parse(show(drawn.drawing, marks=True).svg).findall(f".//{SVG}circle")
    assert len(marked) > 400


# -- the formatters -------------------------------------------------------------------------


class Shell:
    """What :func:`register` needs of an IPython shell: its display formatter."""

    def __init__(self) -> None:
        from IPython.core.formatters import DisplayFormatter

        self.display_formatter: Any = DisplayFormatter()

    def format(self, obj: Any) -> dict[str, Any]:
        data, _ = self.display_formatter.format(obj)
        return dict(data)


@pytest.fixture
def shell() -> Shell:
    s = Shell()
    register(s)
    return s


def test_drawings_frames_and_figures_format_as_svg(shell: Shell, drawing: ib.Drawing) -> None:
    obaq = builtin("obaq")
    layer = Layer(drawing, (Style(),) * 2)
    for obj, count in [
        (drawing, 2),
        (Frame(3, (layer,)), 2),
        (obaq, len(obaq.curves)),
        (obaq.draw({"blink": 1}), len(obaq.curves)),
    ]:
        data = shell.format(obj)
        assert "image/svg+xml" in data, type(obj)
        assert len(paths(parse(data["image/svg+xml"]))) == count
        assert "text/html" not in data


def test_frames_and_scenes_format_as_html(shell: Shell, drawing: ib.Drawing) -> None:
    frames = ib.type1(
        drawing,
        drawing.with_points(drawing.points * [1, 0.5]),
        tip=0,
        base=5,
        tip_path=[[0, 60], [0, 30], [0, 30]],
        base_path=[[260, 80], [260, 60], [260, 40]],
    )
    data = shell.format(frames)
    assert set(data) == {"text/html", "text/plain"}
    assert_preview_html(data["text/html"], frames=3, keys=[0, 2])
    data = shell.format(load_scene(EXAMPLES / "figure10.json"))
    assert "<video" in data["text/html"]


def test_the_extension_registers_by_hand_and_nothing_happens_outside_ipython(
    drawing: ib.Drawing,
) -> None:
    from inbetweener.notebook import load_ipython_extension

    s = Shell()
    assert "image/svg+xml" not in s.format(drawing)
    load_ipython_extension(s)  # %load_ext inbetweener.notebook
    assert "image/svg+xml" in s.format(drawing)
    register()  # no IPython running here: nothing to do, no error


def test_import_inbetweener_stays_cheap_and_registers_under_ipython() -> None:
    plain = "import sys, inbetweener; print(sorted(m for m in ('numpy', 'IPython', " \
        "'inbetweener.notebook') if m in sys.modules))"  # fmt: skip
    out = subprocess.run([sys.executable, "-c", plain], capture_output=True, text=True)
    assert out.stdout.strip() == "[]", out.stderr
    under = (
        "from IPython.core.interactiveshell import InteractiveShell\n"
        "shell = InteractiveShell.instance()\n"
        "import sys, inbetweener\n"
        "svg = shell.display_formatter.formatters['image/svg+xml']\n"
        "key = ('inbetweener.core.drawing', 'Drawing')\n"
        "print('numpy' in sys.modules, key in svg.deferred_printers)\n"
        "data, _ = shell.display_formatter.format(inbetweener.Drawing.from_rows("
        "[(0, 0, 'start'), (1, 1, 'end')]))\n"
        "print(sorted(data))\n"
    )  # fmt: skip
    out = subprocess.run([sys.executable, "-c", under], capture_output=True, text=True)
    assert out.stdout.split("\n")[:2] == ["False True", "['image/svg+xml', 'text/plain']"], (
        out.stderr
    )


# -- previews ---------------------------------------------------------------------------------


class _Media(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.tags: list[tuple[str, dict[str, str | None]]] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.tags.append((tag, dict(attrs)))


def media_of(html: str) -> Iterator[tuple[str, str, bytes]]:
    """(tag, mime type, bytes) of every embedded medium."""
    parser = _Media()
    parser.feed(html)
    for tag, attrs in parser.tags:
        src = attrs.get("src") or ""
        if src.startswith("data:"):
            head, data = src.split(",", 1)
            yield tag, attrs.get("type") or head[5:].split(";")[0], base64.b64decode(data)


def decoded_frames(mime: str, data: bytes) -> tuple[int, tuple[int, int]]:
    if mime.startswith("image/"):
        with Image.open(io.BytesIO(data)) as im:
            return int(getattr(im, "n_frames", 1)), im.size
    container: Any
    with av.open(io.BytesIO(data)) as container:
        frames = list(container.decode(video=0))
        return len(frames), (frames[0].width, frames[0].height)


def assert_preview_html(html: str, *, frames: int, keys: list[int]) -> None:
    media = list(media_of(html))
    assert [m for _, m, _ in media] == ['video/webm; codecs="vp9"', media[1][1]]
    assert media[1][1].startswith('video/mp4; codecs="avc1.')
    for _, mime, data in media:
        assert decoded_frames(mime, data)[0] == frames
    parser = _Media()
    parser.feed(html)
    slider = next(a for t, a in parser.tags if t == "input" and a.get("type") == "range")
    assert slider["max"] == str(frames - 1)
    ticks = [int(a["value"] or 0) for t, a in parser.tags if t == "option"]
    assert ticks == keys
    assert "<script>" in html and "https://" not in html and "http://" not in html


@pytest.mark.parametrize("name", sorted(p.stem for p in EXAMPLES.glob("*.json")))
def test_every_example_previews_under_two_megabytes(name: str) -> None:
    scene = load_scene(EXAMPLES / f"{name}.json")
    p = preview(scene)
    assert p.frames == scene.frame_count and p.fps == scene.fps
    # Fitted into 480 x 360, keeping the canvas's shape (sides even, for the video codecs).
    assert p.width <= 480 and p.height <= 360 and (p.width == 480 or p.height == 360)
    assert p.width / p.height == pytest.approx(scene.width / scene.height, rel=0.02)
    assert len(p.html()) < 2_000_000
    keys = [f.index for f in scene.frames() if f.is_key]
    assert list(p.keys) == keys
    assert_preview_html(p.html(), frames=scene.frame_count, keys=keys)
    for _, mime, data in media_of(p.html()):
        assert decoded_frames(mime, data)[1] == (p.width, p.height)


@pytest.mark.parametrize("media", ["gif", "webp"])
def test_animated_images_decode_to_every_frame(media: Any, drawing: ib.Drawing) -> None:
    frames = ib.type2(
        drawing, tip=0, base=5, tip_path=[[0, 60], [30, 90], [60, 60], [90, 30]],
        base_path=[[260, 80], [290, 110], [320, 80], [350, 50]],
    )  # fmt: skip
    p = preview(frames, media=media, size=(200, 150))
    [(tag, mime, data)] = list(media_of(p.html()))
    assert (tag, mime) == ("img", f"image/{media}")
    count, size = decoded_frames(mime, data)
    assert count == 4 and size == (p.width, p.height)
    assert p.width <= 200 and p.height <= 150 and p.width % 2 == p.height % 2 == 0


def test_one_video_alone_and_a_long_animation_cut_short(drawing: ib.Drawing) -> None:
    many = [drawing.with_points(drawing.points + [k, 0]) for k in range(30)]
    p = preview(many, media="mp4", max_frames=12, fps=24)
    [(_, mime, data)] = list(media_of(p.html()))
    assert mime.startswith("video/mp4") and decoded_frames(mime, data)[0] == 12
    assert p.caption == f"the first 12 of 30 frames at 24 fps · {p.width}×{p.height}"
    assert p.keys == (0,) and p.nbytes == len(data)


def test_preview_options_are_checked(drawing: ib.Drawing) -> None:
    cases: list[tuple[dict[str, Any], str]] = [
        ({"media": "avi"}, "media: expected one of"),
        ({"fps": 0}, "fps: expected a rate"),
        ({"max_frames": 0}, "max_frames"),
    ]
    for kwargs, message in cases:
        with pytest.raises(OptionError, match=message):
            preview([drawing], **kwargs)
    with pytest.raises(OptionError, match="no frames"):
        preview([])
    with pytest.raises(TypeError, match="cannot animate a str"):
        preview("scene.json")


def test_a_preview_is_a_value_with_its_html(drawing: ib.Drawing) -> None:
    p = preview([drawing, drawing], media="webm")
    assert isinstance(p, Preview) and p._repr_html_().startswith('<div id="inbetweener-')
    assert p.html() != p.html()  # each display gets its own element ids


def test_the_plain_reprs_stay_short(drawing: ib.Drawing) -> None:
    """What a notebook stores beside each picture (text/plain) is a line, not the data."""
    scene = load_scene(EXAMPLES / "wave.json")
    frames = ib.type2(drawing, tip=0, base=5, tip_path=[[0, 0], [1, 1]], base_path=[[9, 0], [9, 1]])
    assert repr(scene).endswith("640×480 at 12 fps, 35 frames, 1 layer)")
    assert repr(frames) == "Frames(2 frames of 8 points)"
    assert repr(builtin("obaq")) == "Figure('obaq', pots blink, wave, hop, look, 14 curves)"
    assert re.fullmatch(r"Picture\(480×\d+ SVG, [\d.]+ kB\)", repr(show(drawing)))
    p = preview(frames, media="video")
    assert re.fullmatch(r"Preview\(2 frames at 12 fps, 480×\d+, webm\+mp4, \d+ kB\)", repr(p))


# -- live sliders ---------------------------------------------------------------------------


def test_figure_sliders_redraw_the_figure() -> None:
    pytest.importorskip("ipywidgets")
    obaq = builtin("obaq")
    panel = obaq.interact()
    picture, column = panel.children
    sliders = column.children[1:-1]
    assert [s.description for s in sliders] == list(obaq.pot_names)
    assert [(s.min, s.max, s.value) for s in sliders] == [
        (p.low, p.high, p.default) for p in obaq.pots
    ]
    rest = picture.value
    assert len(paths(parse(rest))) == len(obaq.curves)
    sliders[2].value = 1.0  # hop
    hopped = picture.value
    assert hopped != rest and len(paths(parse(hopped))) == len(obaq.curves)
    # The box is the same for every setting: the figure moves up, the picture stays.
    assert _box(hopped) == _box(rest)
    assert _top(hopped) < _top(rest) - 10
    column.children[-1].click()  # reset
    assert [s.value for s in sliders] == [p.default for p in obaq.pots]
    assert picture.value == rest


def _top(svg: str) -> float:
    """The highest point drawn (the smallest y)."""
    ys = [float(y) for p in paths(parse(svg)) for y in re.findall(r",(-?[\d.]+)", p.get("d", ""))]
    return min(ys)


def _box(svg: str) -> tuple[str | None, str | None]:
    root = ET.fromstring(svg)
    return root.get("width"), root.get("height")


def test_head_sliders_turn_the_head() -> None:
    pytest.importorskip("ipywidgets")
    scene = load_scene(EXAMPLES / "head_turn.json")
    face = scene.drawings["face"]
    panel = interact_head(
        face, Surface.head(), View((320, 250), 160), styles=scene.drawing_styles["face"]
    )
    picture, column = panel.children
    yaw, pitch, roll = column.children[1:4]
    assert [s.description for s in (yaw, pitch, roll)] == ["yaw", "pitch", "roll"]
    front = picture.value

    def inked(svg: str) -> int:  # a partly hidden feature adds a fill without ink
        return sum(1 for p in paths(parse(svg)) if p.get("stroke") not in (None, "none"))

    front_paths = inked(front)
    yaw.value = 80.0  # most of the face turns away: fewer runs are drawn
    assert picture.value != front and _box(picture.value) == _box(front)
    assert inked(picture.value) < front_paths
    roll.value = 20.0
    assert len(paths(parse(picture.value))) >= 1
    with pytest.raises(OptionError, match="1 given for 9 strokes"):
        interact_head(face, styles=[Style()])


def test_without_ipywidgets_the_sliders_say_what_to_install(
    monkeypatch: pytest.MonkeyPatch, drawing: ib.Drawing
) -> None:
    monkeypatch.setitem(sys.modules, "ipywidgets", None)
    with pytest.raises(NotebookError, match=re.escape('pip install "inbetweener[notebook]"')):
        builtin("obaq").interact()
    with pytest.raises(InbetweenerError, match="ipywidgets"):
        interact_head(drawing)
    assert "<svg" in show(drawing).svg  # static pictures and previews still work
    assert "<video" in preview([drawing, drawing]).html()


# -- the frame slider, in a real browser (where one is installed) ----------------------------

CHROMIUM = Path("/usr/bin/chromium")


def test_the_frame_slider_seeks_and_steps_in_a_browser(tmp_path: Path) -> None:
    sync_api = pytest.importorskip("playwright.sync_api")
    if not CHROMIUM.exists():
        pytest.skip("no chromium at /usr/bin/chromium")
    scene = load_scene(EXAMPLES / "wave.json")
    page = tmp_path / "preview.html"
    # The script runs before its element is in the page, as some front ends do it.
    html = preview(scene, size=(240, 180)).html()
    element, script = html.split("<script>")
    page.write_text(
        f"<script>{script}<div id=late></div><script>setTimeout(function () {{"
        f"document.getElementById('late').innerHTML = {json.dumps(element)}; }}, 200);</script>"
    )
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=str(CHROMIUM), headless=True,
            args=["--no-sandbox", "--disable-gpu", "--disable-background-networking"],
        )  # fmt: skip
        tab = browser.new_page()
        tab.goto(page.as_uri())
        tab.wait_for_selector(".ib-bar input", state="visible")
        state = "() => [document.querySelector('video').paused, " \
            "document.querySelector('video').currentTime, " \
            "document.querySelector('.ib-bar span').textContent, " \
            "document.querySelector('video').controls]"  # fmt: skip
        tab.fill(".ib-bar input", "3")
        paused, time, label, controls = tab.evaluate(state)
        assert paused and abs(time - 3.5 / scene.fps) < 1e-3 and not controls
        assert label == "frame 4 / 35"
        tab.click("button[title='next frame']")
        assert tab.evaluate(state)[2] == "frame 5 / 35 · key"  # frame 5 is a key of wave.json
        tab.click("button[title='previous frame']")
        tab.click("button[title='previous frame']")
        assert tab.evaluate(state)[2] == "frame 3 / 35"
        tab.click("button[title='play or pause']")
        tab.wait_for_timeout(300)
        assert tab.evaluate(state)[0] is False
        browser.close()
