"""What an SVG's paint says survives a scene file (issue 19): holes (fill rules and compound
fills) and dashes, caps and joins, through ``import --scene`` then ``render``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray
from PIL import Image

from inbetweener import import_svg, svg_scene
from inbetweener.backends.raster import RasterCanvas
from inbetweener.formats.jsonio import FormatError
from inbetweener.frame import Frame, Layer
from inbetweener.scene import scene_from_json
from test_svg_render import reference_raster

from helpers import run_cli

HEAD = '<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100" viewBox="0 0 100 100">'
OUTER = "M10 10 H90 V90 H10 Z"
INNER_SAME = "M30 30 H70 V70 H30 Z"  # wound as OUTER: a hole by evenodd only
INNER_REVERSED = "M30 30 V70 H70 V30 Z"  # wound the other way: a hole by nonzero too
# A donut drawn with arcs (a letter O): its hole and a point of the ring.
DONUT = (
    "M10,50 A40,40 0 1 1 90,50 A40,40 0 1 1 10,50 Z M30,50 A20,20 0 1 1 70,50 A20,20 0 1 1 30,50 Z"
)
HOLE, RING = (50, 50), (20, 50)
WHITE = (1.0, 1.0, 1.0, 1.0)


def write(tmp_path: Path, body: str, name: str = "f.svg") -> Path:
    path = tmp_path / name
    path.write_text(HEAD + body + "</svg>", encoding="utf-8")
    return path


def rendered(scene: Path, png: Path) -> NDArray[np.uint8]:
    done = run_cli("render", str(scene), "-o", str(png), "--frames", "1")
    assert done.returncode == 0, done.stderr
    return np.asarray(Image.open(png).convert("RGB"))


def grey(pixels: NDArray[np.uint8], xy: tuple[int, int]) -> int:
    return int(pixels[xy[1], xy[0]].mean())


@pytest.mark.parametrize(
    ("d", "rule"),
    [(DONUT, "evenodd"), (f"{OUTER} {INNER_REVERSED}", "")],
)
def test_import_scene_then_render_keeps_the_hole(tmp_path: Path, d: str, rule: str) -> None:
    attr = f' fill-rule="{rule}"' if rule else ""
    svg = write(tmp_path, f'<path fill="black"{attr} d="{d}"/>', "o.svg")
    scene = tmp_path / "o.json"
    done = run_cli("import", str(svg), "--scene", "-o", str(scene))
    assert done.returncode == 0, done.stderr
    doc = json.loads(scene.read_text())
    (drawing,) = doc["drawings"].values()
    assert drawing["compound"] == [[0, 1]]
    pixels = rendered(scene, tmp_path / "o.png")
    assert grey(pixels, HOLE) == 255  # the paper shows through the hole
    assert grey(pixels, RING) == 0  # the ring is ink
    theirs = reference_raster(svg, (100, 100))[..., :3].astype(float)
    rms = float(np.sqrt(((pixels.astype(float) - theirs) ** 2).mean()))
    assert rms < 20.0  # the edges, redrawn within the tolerance (a filled hole: about 90)


def test_a_scene_with_holes_round_trips(tmp_path: Path) -> None:
    """import → scene: its frame is the import's own layers (holes, rules, styles); the
    scene rendered as SVG and imported again keeps the holes."""
    svg = write(
        tmp_path,
        f'<path fill="#204080" fill-rule="evenodd" stroke="red" d="{OUTER} {INNER_SAME}"/>'
        '<rect x="1" y="1" width="4" height="4" fill="green"/>',
    )
    imp = import_svg(svg)
    scene = scene_from_json(json.loads(json.dumps(svg_scene(imp))))
    (layer,) = scene.frame(0).layers
    (want,) = imp.layers()
    assert layer.compound == want.compound == (0, 0, 2)
    assert layer.styles == want.styles and layer.styles[0].fill_rule == "evenodd"
    assert np.allclose(layer.drawing.points, want.drawing.points, atol=1e-3)
    canvas = RasterCanvas(imp.canvas, (100, 100), background=WHITE)
    first = canvas.render(Frame(0, (layer,))).copy()
    assert np.array_equal(first, canvas.render(Frame(0, imp.layers())))
    # the scene out as SVG (the command), and in again
    scene_path = tmp_path / "s.json"
    scene_path.write_text(json.dumps(svg_scene(imp)), encoding="utf-8")
    out = tmp_path / "out.svg"
    done = run_cli("render", str(scene_path), "-o", str(out), "--frames", "1")
    assert done.returncode == 0, done.stderr
    assert 'fill-rule="evenodd"' in out.read_text()
    back = tmp_path / "back.json"
    done = run_cli("import", str(out), "--scene", "-o", str(back))
    assert done.returncode == 0, done.stderr
    (drawing,) = json.loads(back.read_text())["drawings"].values()
    assert [0, 1] in drawing["compound"]
    pixels = rendered(back, tmp_path / "back.png")
    assert grey(pixels, HOLE) == 255 and tuple(pixels[RING[1], RING[0]]) == (0x20, 0x40, 0x80)


def test_holes_in_a_scene_are_checked_with_located_errors(tmp_path: Path) -> None:
    doc = svg_scene(import_svg(write(tmp_path, f'<path fill="black" d="{DONUT}"/>')))
    (name,) = doc["drawings"]
    for runs, says in [
        ([[0, 2]], "consecutive"),
        ([[1, 2]], "does not exist"),
        ([[0]], "consecutive"),
        ([[0, 1], [0, 1]], "in two compound fills"),
    ]:
        doc["drawings"][name]["compound"] = runs
        with pytest.raises(FormatError, match=f"drawings.*{name}.*compound.*{says}"):
            scene_from_json(doc).frame(0)


def test_old_scene_files_without_holes_load_unchanged(tmp_path: Path) -> None:
    doc = svg_scene(import_svg(write(tmp_path, f'<path fill="black" d="{DONUT}"/>')))
    (name,) = doc["drawings"]
    del doc["drawings"][name]["compound"]
    for style in doc["styles"].values():
        style.pop("fill_rule", None)
    (layer,) = scene_from_json(doc).frame(0).layers
    assert layer.compound == ()  # filled each alone, as before


def test_keys_keep_the_holes_of_the_first_key(tmp_path: Path) -> None:
    ns = 'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"'
    body = (
        f'<g {ns} inkscape:groupmode="layer" inkscape:label="a">'
        f'<path fill="black" fill-rule="evenodd" d="{DONUT}"/></g>'
        f'<g {ns} inkscape:groupmode="layer" inkscape:label="b">'
        f'<path fill="black" fill-rule="evenodd" d="{DONUT}" transform="translate(5 0)"/></g>'
    )
    svg = tmp_path / "k.svg"
    svg.write_text(HEAD.replace("<svg ", f"<svg {ns} ") + body + "</svg>", encoding="utf-8")
    scene_path = tmp_path / "k.json"
    done = run_cli("import", str(svg), "--scene", "-o", str(scene_path))
    assert done.returncode == 0, done.stderr
    scene = scene_from_json(json.loads(scene_path.read_text()))
    middle = scene.frame(scene.frame_count // 2)
    (layer,) = middle.layers
    assert layer.compound == (0, 0)
    pixels = rendered(scene_path, tmp_path / "k.png")
    assert grey(pixels, HOLE) == 255 and grey(pixels, RING) == 0


def test_a_layer_compound_is_kept_when_carried_and_given_its_opacity() -> None:
    """The timeline's moved and finished layers keep the holes (frame.Layer.compound)."""
    from inbetweener.core.drawing import Drawing
    from inbetweener.scene.timeline import SceneLayer, _finish, _moved
    from inbetweener.style import Style

    ring = Drawing.from_rows(
        [(0, 0, "start"), (10, 0, "corner"), (10, 10, "corner"), (0, 10, "end"),
         (3, 3, "start"), (7, 3, "corner"), (7, 7, "corner"), (3, 7, "end")],
        closed=[0, 1],
    )  # fmt: skip
    layer = Layer(ring, (Style(fill_rule="evenodd"),) * 2, compound=(0, 0))
    assert _moved(layer, 2.0, 1.0).compound == (0, 0)
    owner = SceneLayer("x", (), opacity=0.5)
    finished = _finish(layer, owner)
    assert finished.compound == (0, 0) and finished.opacity == 0.5


# -- dashes, caps and joins -------------------------------------------------------------------

# A dashed line (dashes 10 long from x=10, gaps 10; width 6, scaled 2x by its group) and a
# wedge whose apex at (50, 60) is joined as the file says.
LINE = (
    '<g transform="scale(2)"><path d="M5 10 H45" stroke="black" stroke-width="3" fill="none" '
    'stroke-dasharray="5 5" stroke-linecap="{cap}"/></g>'
)
WEDGE = (
    '<path d="M10 120 L50 60 L90 120" stroke="black" stroke-width="10" fill="none" '
    'stroke-linejoin="{join}"/>'
)
TALL = HEAD.replace('height="100" viewBox="0 0 100 100"', 'height="130" viewBox="0 0 100 130"')


def scene_pixels(tmp_path: Path, body: str, name: str) -> tuple[NDArray[np.uint8], Path]:
    """The file imported as a scene and its first frame rendered (library calls), and the
    file (for a reference renderer)."""
    path = tmp_path / name
    path.write_text(TALL + body + "</svg>", encoding="utf-8")
    scene = scene_from_json(json.loads(json.dumps(svg_scene(import_svg(path, tolerance=0.1)))))
    canvas = RasterCanvas((100, 130), (100, 130), background=WHITE)
    return canvas.render(scene.frame(0)).copy(), path


@pytest.mark.parametrize("cap", ["butt", "square", "round"])
def test_dashes_and_caps_are_drawn_as_the_file_says(tmp_path: Path, cap: str) -> None:
    pixels, path = scene_pixels(tmp_path, LINE.format(cap=cap), f"{cap}.svg")
    row = pixels[20, :, :3].mean(axis=1)
    assert row[15] == 0 and row[35] == 0  # in the dashes (10..20, 30..40)
    assert row[25] == 255 and row[45] == 255  # in the gaps: a cap reaches 3 px (half-width)
    assert (row[21] == 255) == (cap == "butt")  # after a dash: its cap, if any
    assert (row[7] == 255) == (cap == "butt")  # before the first dash
    assert row[2] == 255
    theirs = reference_raster(path, (100, 130))[..., :3].astype(float)
    rms = float(np.sqrt(((pixels[..., :3].astype(float) - theirs) ** 2).mean()))
    assert rms < 8.0


@pytest.mark.parametrize("join", ["miter", "bevel", "round"])
def test_joins_are_drawn_as_the_file_says(tmp_path: Path, join: str) -> None:
    pixels, path = scene_pixels(tmp_path, WEDGE.format(join=join), f"{join}.svg")
    # the miter's tip is 9 px above the apex, a round join's top 5, a bevel's 2.8
    column = pixels[:, 50, :3].mean(axis=1)
    assert (column[53] < 128) == (join == "miter")
    assert (column[56] < 128) == (join != "bevel")
    theirs = reference_raster(path, (100, 130))[..., :3].astype(float)
    rms = float(np.sqrt(((pixels[..., :3].astype(float) - theirs) ** 2).mean()))
    assert rms < 8.0


def test_dashes_survive_the_scene_file_and_every_writer(tmp_path: Path) -> None:
    path = tmp_path / "d.svg"
    path.write_text(TALL + LINE.format(cap="square") + WEDGE.format(join="bevel") + "</svg>")
    doc = svg_scene(import_svg(path))
    styles = list(doc["styles"].values())
    assert {"dash": [10.0, 10.0], "cap": "square"}.items() <= styles[0].items()
    assert styles[1]["join"] == "bevel" and "dash" not in styles[1]
    scene_path = tmp_path / "d.json"
    scene_path.write_text(json.dumps(doc), encoding="utf-8")
    svg_out = tmp_path / "out.svg"
    done = run_cli("render", str(scene_path), "-o", str(svg_out), "--frames", "1")
    assert done.returncode == 0, done.stderr
    text = svg_out.read_text()
    assert 'stroke-dasharray="10 10"' in text and 'stroke-linecap="square"' in text
    assert 'stroke-linejoin="bevel"' in text
    from inbetweener.render.lottie import LottieOptions, lottie_document

    scene = scene_from_json(doc)
    lottie = lottie_document([scene.frame(0)], canvas=(100, 130), fps=12, options=LottieOptions())
    strokes = [
        item for group in lottie["layers"][0]["shapes"] for item in group["it"]
        if item["ty"] == "st"
    ]  # fmt: skip
    dashed = next(st for st in strokes if "d" in st)
    # The shape layer draws in its own units, scaled back to pixels by the layer's scale (%).
    unit = lottie["layers"][0]["ks"]["s"]["k"][0] / 100
    assert dashed["lc"] == 3
    assert [d["v"]["k"] * unit for d in dashed["d"]] == pytest.approx([10, 10, 0])
    assert any(st["lj"] == 3 for st in strokes)
