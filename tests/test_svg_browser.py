"""SVG read as a browser reads it (issue 19): hidden shapes, symbols with a viewBox, holes
in every backend, and a warning naming what is not drawn as drawn."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray

from inbetweener import import_svg
from inbetweener.backends.pen import RecordingPen, draw_frame
from inbetweener.backends.plotter import _collect
from inbetweener.backends.raster import RasterCanvas
from inbetweener.backends.svg import frame_svg
from inbetweener.frame import Frame, Layer
from inbetweener.render.lottie import LottieOptions, lottie_document
from test_svg_render import reference_raster

HEAD = (
    '<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" '
    'width="100" height="100" viewBox="0 0 100 100">'
)
WHITE = (1.0, 1.0, 1.0, 1.0)
# A square ring: outer 10..90, inner 30..70; its hole's centre, and a point on the ring.
OUTER = "M10 10 H90 V90 H10 Z"
INNER_SAME = "M30 30 H70 V70 H30 Z"  # wound the same way as OUTER
INNER_REVERSED = "M30 30 V70 H70 V30 Z"  # wound the other way
HOLE, RING = (50, 50), (20, 50)


def write(tmp_path: Path, body: str, name: str = "f.svg") -> Path:
    path = tmp_path / name
    path.write_text(HEAD + body + "</svg>", encoding="utf-8")
    return path


def ours(path: Path) -> NDArray[np.uint8]:
    imp = import_svg(path, tolerance=0.1)
    canvas = RasterCanvas(imp.canvas, (100, 100), background=WHITE)
    return canvas.render(Frame(0, imp.layers())).copy()


def rgb(pixels: NDArray[np.uint8], xy: tuple[int, int]) -> tuple[int, ...]:
    return tuple(int(v) for v in pixels[xy[1], xy[0], :3])


def test_hidden_shapes_are_not_drawn(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        '<rect x="10" y="10" width="20" height="20" fill="red" visibility="hidden"/>'
        '<g visibility="hidden"><rect x="40" y="10" width="20" height="20" fill="red"/>'
        '<rect x="70" y="10" width="20" height="20" fill="blue" visibility="visible"/></g>'
        '<rect x="10" y="60" width="20" height="20" fill="green"/>',
    )
    imp = import_svg(path)
    fills = [s.fill for st in imp.styles.values() for s in st]
    assert fills == [(0.0, 0.0, 1.0, 1.0), (0.0, 128 / 255, 0.0, 1.0)]
    pixels = ours(path)
    assert rgb(pixels, (20, 20)) == (255, 255, 255)
    assert rgb(pixels, (50, 20)) == (255, 255, 255)
    assert rgb(pixels, (80, 20)) == (0, 0, 255)


@pytest.mark.parametrize(
    ("aspect", "box"),
    [
        ("", (20.0, 30.0, 60.0, 70.0)),  # xMidYMid meet: 40 × 40, centred in 40 × 60
        ("none", (20.0, 20.0, 60.0, 80.0)),
        ("xMinYMin meet", (20.0, 20.0, 60.0, 60.0)),
    ],
)
def test_use_of_a_symbol_with_a_viewbox_is_scaled_into_its_box(
    tmp_path: Path, aspect: str, box: tuple[float, float, float, float]
) -> None:
    attr = f' preserveAspectRatio="{aspect}"' if aspect else ""
    path = write(
        tmp_path,
        f'<defs><symbol id="s" viewBox="5 5 10 10"{attr}>'
        '<rect x="5" y="5" width="10" height="10" fill="black"/></symbol></defs>'
        '<use xlink:href="#s" x="20" y="20" width="40" height="60"/>',
    )
    imp = import_svg(path, tolerance=0.05)
    (drawing,) = imp.drawings.values()
    x0, y0 = drawing.points.min(axis=0)
    x1, y1 = drawing.points.max(axis=0)
    assert (x0, y0, x1, y1) == pytest.approx(box, abs=0.01)
    # drawn there: the pixels inside the box are ink, those outside paper (skia's SVG
    # renderer draws no <symbol>, so the expectation is the box itself)
    ink = np.argwhere(ours(path)[..., :3].max(axis=2) < 128)
    (ty0, tx0), (ty1, tx1) = ink.min(axis=0), ink.max(axis=0) + 1
    assert (tx0, ty0, tx1, ty1) == pytest.approx(box, abs=0)


CASES = [
    (f'<path fill-rule="evenodd" fill="black" d="{OUTER} {INNER_SAME}"/>', True),
    (f'<path fill="black" d="{OUTER} {INNER_REVERSED}"/>', True),
    (f'<path fill-rule="nonzero" fill="black" d="{OUTER} {INNER_SAME}"/>', False),
    (f'<g fill-rule="evenodd"><path fill="black" d="{OUTER} {INNER_SAME}"/></g>', True),
    (
        "<style>.h { fill-rule: evenodd; fill: black }</style>"
        f'<path class="h" d="{OUTER} {INNER_SAME}"/>',
        True,
    ),
]


@pytest.mark.parametrize(("body", "hole"), CASES)
def test_compound_paths_keep_their_holes_in_the_raster(
    tmp_path: Path, body: str, hole: bool
) -> None:
    path = write(tmp_path, body)
    imp = import_svg(path)
    assert list(imp.compound.values()) == [(0, 0)]
    pixels = ours(path)
    assert rgb(pixels, HOLE) == ((255, 255, 255) if hole else (0, 0, 0))
    assert rgb(pixels, RING) == (0, 0, 0)
    if "<style>" in body:
        return  # skia's SVG renderer reads no style sheet
    theirs = reference_raster(path, (100, 100))
    assert rgb(theirs, HOLE) == rgb(pixels, HOLE)
    diff = np.abs(pixels[..., :3].astype(float) - theirs[..., :3].astype(float))
    assert float(np.sqrt((diff**2).mean())) < 4.0


def frame_of(tmp_path: Path, body: str) -> Frame:
    return Frame(0, import_svg(write(tmp_path, body)).layers())


def test_svg_frames_keep_the_holes(tmp_path: Path) -> None:
    ring = f'<path fill-rule="evenodd" fill="#204080" stroke="red" d="{OUTER} {INNER_SAME}"/>'
    text = frame_svg(
        frame_of(tmp_path, ring),
        size=(100, 100),
        transform=RasterCanvas((100, 100), (100, 100), background=WHITE).transform,
        background=WHITE,
        tolerance=0.2,
    )
    assert 'fill-rule="evenodd"' in text
    out = tmp_path / "frame.svg"
    out.write_text(text, encoding="utf-8")
    pixels = reference_raster(out, (100, 100))
    assert rgb(pixels, HOLE) == (255, 255, 255)
    assert rgb(pixels, RING) == (0x20, 0x40, 0x80)
    assert rgb(pixels, (50, 30))[0] > 200  # the inner outline is inked, in red


def test_the_pen_fills_a_compound_once_then_inks_each_outline(tmp_path: Path) -> None:
    body = f'<path fill-rule="evenodd" fill="black" stroke="red" d="{OUTER} {INNER_SAME}"/>'
    pen = RecordingPen()
    draw_frame(frame_of(tmp_path, body), pen, tolerance=0.5)
    calls = [name for name, _ in pen.value if name in ("begin", "fill_compound", "close_path")]
    assert calls == ["begin", "fill_compound", "begin", "close_path", "begin", "close_path"]
    fills = [args[0].fill for name, args in pen.value if name == "begin"]
    assert fills[0] is not None and fills[1:] == [None, None]


def test_plotters_draw_both_outlines(tmp_path: Path) -> None:
    body = f'<path fill-rule="evenodd" fill="black" d="{OUTER} {INNER_SAME}"/>'
    from inbetweener.backends.pen import Transform

    strokes = _collect(frame_of(tmp_path, body), Transform(), 0.2).strokes
    assert len(strokes) == 2


def test_lottie_fills_a_compound_as_one_group_by_its_rule(tmp_path: Path) -> None:
    body = (
        f'<path fill-rule="evenodd" fill="black" fill-opacity="0.3" d="{OUTER} {INNER_SAME}"/>'
        '<rect x="0" y="0" width="5" height="5" fill="blue" stroke="red" stroke-opacity="0.5"/>'
    )
    doc = lottie_document(
        [frame_of(tmp_path, body)], canvas=(100, 100), fps=12, options=LottieOptions()
    )
    groups = doc["layers"][0]["shapes"]
    assert len(groups) == 2
    square, ring = groups  # top first
    kinds = [item["ty"] for item in ring["it"]]
    assert kinds == ["sh", "sh", "st", "fl", "tr"]
    fill = ring["it"][3]
    assert fill["r"] == 2 and fill["o"]["k"] == 30  # evenodd; the 30% fill stays 30%
    assert ring["it"][2]["o"]["k"] == 0  # no stroke: the stroke item is transparent
    assert square["it"][1]["o"]["k"] == 50 and square["it"][2]["r"] == 1


def test_lottie_web_plays_the_hole(tmp_path: Path) -> None:
    from test_lottie import CHROMIUM, lottie_web

    sync_api = pytest.importorskip("playwright.sync_api")
    if not CHROMIUM.exists():
        pytest.skip("Debian's chromium is not installed")
    player = lottie_web()
    body = f'<path fill="black" d="{OUTER} {INNER_REVERSED}"/>'
    doc = lottie_document(
        [frame_of(tmp_path, body)], canvas=(100, 100), fps=12, options=LottieOptions()
    )
    page_html = tmp_path / "play.html"
    page_html.write_text(
        "<!doctype html><html><body style='margin:0;background:#fff'>"
        "<div id='c' style='width:100px;height:100px'></div>"
        f"<script src='file://{player}'></script><script>"
        "window.anim = lottie.loadAnimation({container: document.getElementById('c'), "
        f"renderer: 'svg', loop: false, autoplay: false, animationData: {json.dumps(doc)}}});"
        "</script></body></html>"
    )
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=str(CHROMIUM),
            args=["--no-sandbox", "--disable-gpu", "--no-first-run",
                  "--allow-file-access-from-files"],
        )  # fmt: skip
        page = browser.new_page(viewport={"width": 100, "height": 100})
        page.goto(f"file://{page_html}")
        page.wait_for_function("window.anim && window.anim.isLoaded")
        page.evaluate("window.anim.goToAndStop(0, true)")
        shot = tmp_path / "hole.png"
        page.locator("#c").screenshot(path=str(shot))
        browser.close()
    from PIL import Image

    theirs = np.asarray(Image.open(shot).convert("RGBA"))
    assert rgb(theirs, HOLE) == (255, 255, 255)
    assert rgb(theirs, RING) == (0, 0, 0)


def test_layers_refuse_a_compound_that_is_not_consecutive() -> None:
    from inbetweener.core.drawing import Drawing
    from inbetweener.style import Style

    d = Drawing.from_rows(
        [(0, 0, "start"), (1, 0, "end"), (0, 1, "start"), (1, 1, "end"), (2, 2, "start"),
         (3, 3, "end")]
    )  # fmt: skip
    assert Layer(d, (Style(),) * 3, compound=(0, 0, 2)).fill_groups() == [range(2), range(2, 3)]
    with pytest.raises(ValueError, match="stroke 2 joins the fill of stroke 0"):
        Layer(d, (Style(),) * 3, compound=(0, 1, 0))


UNSUPPORTED = (
    '<defs><clipPath id="c"><rect width="50" height="50"/></clipPath>'
    '<mask id="m"><rect width="50" height="50" fill="white"/></mask>'
    '<marker id="a"><path d="M0 0L5 5"/></marker>'
    '<pattern id="p" width="4" height="4"><rect width="2" height="2"/></pattern>'
    '<filter id="f"><feGaussianBlur stdDeviation="2"/></filter>'
    '<linearGradient id="g"><stop offset="0" stop-color="red"/>'
    '<stop offset="1" stop-color="blue"/></linearGradient></defs>'
    '<rect x="80" y="80" width="10" height="10" fill="url(#g)"/>'
    '<path d="M70 80L90 80" stroke="black" filter="url(#f)"/>'
    '<path d="M0 0L50 50" stroke="black" clip-path="url(#c)"/>'
    '<path d="M0 10L50 60" stroke="black" mask="url(#m)"/>'
    '<path d="M0 20L50 70" stroke="black" marker-end="url(#a)"/>'
    '<path d="M0 30L50 80" style="stroke:black;stroke-dasharray:4% 2%;stroke-linecap:butt"/>'
    '<rect x="60" y="60" width="10" height="10" fill="url(#p)"/>'
    '<path d="M60 0L90 30" stroke="black" stroke-linejoin="miter" paint-order="stroke"/>'
    '<g transform="scale(3 1)"><path d="M0 90L20 90" stroke="black"/></g>'
    '<text x="10" y="95">hello</text>'
)


def test_what_is_not_drawn_as_drawn_is_said_in_one_line_per_kind(tmp_path: Path) -> None:
    path = write(tmp_path, UNSUPPORTED, "features.svg")
    lines = import_svg(path).warnings
    assert all(line.startswith(f"{path}: warning: not as drawn: ") for line in lines)
    kinds = ("1 × text drawn as outlines", "1 × masks", "1 × markers",
             "1 × dash arrays in units not read (drawn solid)", "1 × patterns",
             "1 × paint-order", "1 × filters (ignored: drawn unfiltered)",
             "1 × gradients (painted in the mean colour of their stops)",
             "1 × non-uniform scales of stroke widths (width averaged)")  # fmt: skip
    assert len(lines) == len(kinds)
    for what, line in zip(sorted(kinds, key=lambda k: k.split(" × ")[1]), lines, strict=True):
        assert what in line, (what, line)
    text = "\n".join(lines)
    assert "clip" not in text  # applied to the geometry (tests/test_svg_clip.py)
    assert "caps" not in text and "joins" not in text  # drawn as drawn (styles)
    plain = write(tmp_path, '<path d="M0 0L50 50" stroke="black" fill="none"/>', "plain.svg")
    assert import_svg(plain).warnings == ()


def test_the_import_command_prints_the_warning(tmp_path: Path) -> None:
    from helpers import run_cli

    path = write(tmp_path, UNSUPPORTED, "features.svg")
    done = run_cli("import", str(path), "-o", str(tmp_path / "out.json"))
    assert done.returncode == 0, done.stderr
    warning = [ln for ln in done.stderr.splitlines() if "not as drawn" in ln]
    assert len(warning) == 9 and all("features.svg" in ln for ln in warning)
    assert sum("dash arrays" in ln for ln in warning) == 1


def test_our_own_svg_frame_imports_without_its_paper_as_a_stroke(tmp_path: Path) -> None:
    body = '<path d="M10 10 L90 90" stroke="black" stroke-width="2" fill="none"/>'
    frame = frame_of(tmp_path, body)
    paper = (1.0, 1.0, 0.8, 1.0)
    text = frame_svg(
        frame,
        size=(100, 100),
        transform=RasterCanvas((100, 100), (100, 100), background=WHITE).transform,
        background=paper,
        tolerance=0.2,
    )
    out = tmp_path / "ours.svg"
    out.write_text(text, encoding="utf-8")
    again = import_svg(out)
    assert again.background == pytest.approx((1.0, 1.0, 0.8, 1.0), abs=0.003)
    (styles,) = again.styles.values()
    assert [s.fill for s in styles] == [None]  # the line alone, not the paper
    from inbetweener import svg_scene

    assert svg_scene(again)["canvas"]["background"] == "#ffffcc"


def test_svg_frames_are_bezier_paths_within_the_tolerance(tmp_path: Path) -> None:
    from inbetweener.scene import load_scene

    scene = load_scene(Path(__file__).parent.parent / "examples" / "wave.json")
    size = (scene.width, scene.height)
    canvas = RasterCanvas(size, size, background=scene.background)
    frame = scene.frame(10)
    curves, lines = (
        frame_svg(
            frame,
            size=size,
            transform=canvas.transform,
            background=scene.background,
            tolerance=0.2,
            curves=c,
        )
        for c in (True, False)
    )
    pieces = curves.count("C")
    vertices = sum(len(d.split(" ")) for d in re.findall(r'd="M[^"]*L([^"]*)"', lines))
    assert pieces > 0 and "L" not in curves.split("</title>", 1)[1]
    assert pieces < vertices / 2  # about a piece per typed point, not a segment per sample
    out = tmp_path / "frame.svg"
    out.write_text(curves, encoding="utf-8")
    theirs = reference_raster(out, size)[..., :3].astype(float)
    ours_ = canvas.render(frame)[..., :3].astype(float)
    ink = (ours_.min(axis=2) < 200) | (theirs.min(axis=2) < 200)
    rms = float(np.sqrt(((theirs - ours_)[ink] ** 2).mean()))
    assert rms < 12.0, f"RMS {rms:.1f} on the ink between the Bézier SVG and our raster"


def test_text_becomes_the_outlines_of_its_glyphs_with_their_holes(tmp_path: Path) -> None:
    body = (
        '<text x="50" y="70" font-size="60" text-anchor="middle" font-family="DejaVu Sans" '
        'fill="#000">o</text>'
    )
    path = write(tmp_path, body)
    imp = import_svg(path, tolerance=0.1)
    (line,) = imp.warnings
    assert "text drawn as outlines" in line
    (drawing,) = imp.drawings.values()
    assert len(drawing.strokes) == 2 and list(imp.compound.values()) == [(0, 0)]
    x0, _ = drawing.points.min(axis=0)
    x1, _ = drawing.points.max(axis=0)
    assert (x0 + x1) / 2 == pytest.approx(50, abs=2)  # centred on x by text-anchor
    pixels = ours(path)
    ink = np.argwhere(pixels[..., :3].max(axis=2) < 128)
    (y0, _), (y1, _) = ink.min(axis=0), ink.max(axis=0)
    cy, cx = (y0 + y1) // 2, round((x0 + x1) / 2)
    assert rgb(pixels, (cx, cy)) == (255, 255, 255)  # the hole of the "o"
    assert rgb(pixels, (cx, y0 + 2)) == (0, 0, 0)  # its ring


def test_text_with_tspans_is_left_out_and_said(tmp_path: Path) -> None:
    body = '<text x="5" y="50">a<tspan>b</tspan></text><path d="M0 0L9 9" stroke="black"/>'
    (line,) = import_svg(write(tmp_path, body)).warnings
    assert "1 × text with <tspan> or <textPath> placed by the glyphs before (left out)" in line


def test_text_carried_beyond_the_coordinate_limit_is_refused_in_one_line(tmp_path: Path) -> None:
    from inbetweener import FormatError

    body = '<g transform="scale(1e9)"><text x="5" y="50">far</text></g>'
    with pytest.raises(FormatError, match=r"<text> \(shape 1\): coordinate .* after transforms"):
        import_svg(write(tmp_path, body))
