"""SVG import: typed points within the tolerance, layers, styles, scenes (formats/svg_import)."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from inbetweener import METHODS, FormatError, import_svg, smooth, svg_scene, write_import
from inbetweener.errors import OptionError
from inbetweener.formats.jsonio import dumps_readable
from inbetweener.scene import scene_from_json

from helpers import hausdorff

SVG_DIR = Path(__file__).parent / "svg"
HEAD = (
    '<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" '
    'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" width="300" height="200">'
)


def write(tmp_path: Path, body: str, name: str = "d.svg") -> Path:
    path = tmp_path / name
    path.write_text(HEAD + body + "</svg>", encoding="utf-8")
    return path


def dense_svg(path: Path) -> list[np.ndarray]:
    """Each subpath of the file densely sampled by svgelements itself (the reference)."""
    import svgelements as se

    out = []
    for elem in se.SVG.parse(str(path)).elements():
        if isinstance(elem, se.Shape):
            for sub in abs(se.Path(elem)).as_subpaths():
                p = se.Path(sub)
                if p.length() > 0:
                    t = np.linspace(0, 1, 4000)
                    out.append(np.array([[q[0], q[1]] for q in (p.point(float(x)) for x in t)]))
    return out


def test_point_kinds_follow_the_nodes(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        '<path d="M 10 10 L 110 10 L 110 110" fill="none" stroke="black"/>'
        '<rect x="150" y="20" width="80" height="50" fill="red"/>'
        '<circle cx="60" cy="150" r="40" fill="none" stroke="blue"/>',
    )
    imp = import_svg(path, tolerance=0.1)
    (d,) = imp.drawings.values()
    assert len(d.strokes) == 3
    assert d.closed == (False, True, True)
    line, rect, circle = (d.kinds[r.start : r.stop] for r in d.strokes)
    assert [k.value for k in line] == ["start", "corner", "end"]
    # A loop of corners repeats its first point as its end, which keeps the corner there.
    assert [k.value for k in rect] == ["start", "corner", "corner", "corner", "end"]
    rr = d.strokes[1]
    np.testing.assert_array_equal(d.points[rr.start], d.points[rr[-1]])
    assert {k.value for k in circle[1:-1]} == {"smooth"}
    assert imp.error <= 0.1


@pytest.mark.parametrize("method", METHODS)
def test_every_curve_redraws_the_file_within_the_tolerance(method: str) -> None:
    path = SVG_DIR / "beziers.svg"
    tol = 0.3
    imp = import_svg(path, tolerance=tol, method=method)
    (d,) = imp.drawings.values()
    assert imp.error <= tol
    assert all(s.curve == method for s in imp.styles["beziers"])
    # Checked independently: svgelements' own samples against our redraw.
    ours = smooth(d, method=method, tolerance=0.01)  # type: ignore[arg-type]
    for theirs, mine in zip(dense_svg(path), ours, strict=True):
        assert hausdorff(theirs, mine) <= tol * 1.05


def test_few_points_for_a_circle(tmp_path: Path) -> None:
    path = write(tmp_path, '<circle cx="150" cy="100" r="90" fill="none" stroke="black"/>')
    imp = import_svg(path, tolerance=0.5)
    (d,) = imp.drawings.values()
    # 12 evenly spaced points are the fewest that redraw a circle of radius 90 this well.
    assert len(d) <= 14
    assert imp.error <= 0.5


def test_layers_become_named_drawings_and_other_shapes_one_more(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        '<path d="M 0 0 L 10 10" stroke="black"/>'
        '<g inkscape:groupmode="layer" inkscape:label="Key A">'
        '<path d="M 10 10 L 90 10" stroke="black"/>'
        '<g inkscape:groupmode="layer" inkscape:label="arm">'
        '<path d="M 1 1 L 9 9" stroke="red"/></g>'
        "</g>"
        '<g inkscape:groupmode="layer" inkscape:label="Key A">'
        '<path d="M 5 5 L 50 5" stroke="black"/></g>'
        '<g inkscape:groupmode="layer" inkscape:label="empty"/>',
        name="keys.svg",
    )
    imp = import_svg(path)
    assert list(imp.drawings) == ["keys", "Key A", "Key A/arm", "Key A 2"]
    assert all(len(d.strokes) == 1 for d in imp.drawings.values())


def test_styles_carry_colour_width_fill_and_opacity(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        '<g transform="scale(2)"><path d="M 10 10 L 60 10 L 60 60 Z" stroke="#ff0000" '
        'stroke-width="3" fill="#0000ff" fill-opacity="0.5" opacity="0.5"/></g>'
        '<path d="M 10 100 Q 50 50 90 100" fill="none" stroke="rgb(0, 128, 0)"/>'
        '<path d="M 100 100 L 150 100 L 150 150" fill="#00ff00"/>',
    )
    imp = import_svg(path)
    (styles,) = imp.styles.values()
    tri, curve, open_fill = styles
    assert tri.width == pytest.approx(6.0)
    assert tri.color == pytest.approx((1.0, 0.0, 0.0, 0.5))
    assert tri.fill == pytest.approx((0.0, 0.0, 1.0, 0.25), abs=0.01)
    assert curve.fill is None and curve.width == pytest.approx(1.0)
    assert curve.color[:3] == pytest.approx((0.0, 128 / 255, 0.0))
    # An open filled subpath without a stroke is closed for the fill, drawn with no ink.
    assert open_fill.width == 0 and open_fill.fill == pytest.approx((0.0, 1.0, 0.0, 1.0))
    assert imp.drawings["d"].closed == (True, False, True)


def test_canvas_from_viewbox_width_and_height(tmp_path: Path) -> None:
    p1 = tmp_path / "a.svg"
    p1.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="50mm" viewBox="0 0 100 50">'
        '<path d="M 0 0 L 100 50" stroke="black"/></svg>'
    )
    imp = import_svg(p1)
    w, h = imp.canvas
    assert w == pytest.approx(100 * 96 / 25.4) and h == pytest.approx(50 * 96 / 25.4)
    assert imp.drawings["a"].points[-1] == pytest.approx([w, h])
    p2 = tmp_path / "b.svg"
    p2.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="-10 -10 40 20">'
        '<path d="M -10 -10 L 30 10" stroke="black"/></svg>'
    )
    assert import_svg(p2).canvas == (40.0, 20.0)
    p3 = tmp_path / "c.svg"
    p3.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg"><path d="M 5 5 L 70 30" stroke="black"/></svg>'
    )
    assert import_svg(p3).canvas == (70.0, 30.0)


def test_use_with_plain_href_and_text_as_outlines(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        '<defs><path id="p" d="M 0 0 L 10 0" stroke="black"/></defs>'
        '<use href="#p" x="20"/><use xlink:href="#p" y="20"/><text x="5" y="5">hello</text>',
    )
    imp = import_svg(path)
    d = imp.drawings["d"]
    # two lines, then the glyphs of "hello" (issue 19: text as outlines, said in the warning)
    assert len(d.strokes) > 2 + 5
    assert d.points[0] == pytest.approx([20, 0]) and d.points[2] == pytest.approx([0, 20])
    assert imp.skipped == {} and imp.approximated == {
        "text drawn as outlines in the fonts at hand": 1
    }


def test_bad_options_are_option_errors(tmp_path: Path) -> None:
    path = write(tmp_path, '<path d="M 0 0 L 10 0" stroke="black"/>')
    with pytest.raises(OptionError, match="tolerance"):
        import_svg(path, tolerance=0)
    with pytest.raises(OptionError, match="method: unknown curve 'bezier'"):
        import_svg(path, method="bezier")


def test_scene_holds_each_layer() -> None:
    imp = import_svg(SVG_DIR / "fills.svg")
    doc = svg_scene(imp, keys=False)
    assert doc["format"] == "inbetweener/scene" and doc["version"] == 2
    # the file's first rectangle fills the canvas: it is the paper (issue 19)
    assert doc["canvas"] == {"width": 200, "height": 200, "fps": 12, "background": "#fdf2e9"}
    assert [layer["name"] for layer in doc["layers"]] == ["fills"]
    d = doc["drawings"]["fills"]
    assert d["style"] in doc["styles"]
    assert all(s in doc["styles"] for s in d["stroke_styles"].values())
    assert doc["styles"][d["stroke_styles"].get("0", d["style"])]["fill"] == "#e67e2299"
    scene = scene_from_json(doc, source="fills.json")
    assert scene.frame_count == 12
    # Coordinates are written to 1/1000 of a unit.
    np.testing.assert_allclose(
        scene.drawings["fills"].points, imp.drawings["fills"].points, atol=6e-4
    )


def test_scene_with_layers_as_keys_inbetweens_them() -> None:
    imp = import_svg(SVG_DIR / "keys.svg", tolerance=0.25)
    doc = svg_scene(imp, keys=True)
    (layer,) = doc["layers"]
    (shot,) = layer["shots"]
    assert shot["kind"] == "type1" and shot["keys"] == ["key 1", "key 2"]
    a, b = (doc["drawings"][k]["points"] for k in shot["keys"])
    assert len(a) == len(b)
    assert [p[2] for p in a] == [p[2] for p in b]
    part = shot["parts"][0]
    # No paths drawn: Type I moves tip and base as the keys' similarity implies.
    assert "tip_path" not in part and "base_path" not in part and not doc["paths"]
    # The second key's strokes were drawn in the other order: the circle still meets the
    # ellipse (first stroke with first stroke), the mouth the mouth.
    first_a = np.array([p[:2] for p in a[: len(a) // 2]])
    assert first_a[:, 1].max() < 150  # stroke 0 of key 1 is the circle (upper half)
    scene = scene_from_json(doc, source="keys.json")
    assert scene.frame_count == 12
    mid = scene.frame(6).layers[0].drawing.points
    assert np.isfinite(mid).all()
    # The tip reaches each key on its frame.
    for frame, key in ((0, a), (12 - 1, b)):
        got = scene.frame(frame).layers[0].drawing.points[part["tip"]]
        np.testing.assert_allclose(got, key[part["tip"]][:2], atol=1e-6)


def test_readable_json_keeps_one_point_per_line() -> None:
    imp = import_svg(SVG_DIR / "lines.svg")
    text = dumps_readable(svg_scene(imp, keys=False))
    assert json.loads(text)["version"] == 2
    rows = [line.strip() for line in text.splitlines() if '"start"' in line or '"end"' in line]
    assert rows and all(r.startswith("[") and r.rstrip(",").endswith("]") for r in rows)
    assert all(line.startswith(" ") or line in "{}" for line in text.splitlines())
    with pytest.raises(ValueError):
        dumps_readable({"x": float("nan")})


def test_write_import_writes_a_drawing_or_a_scene(tmp_path: Path) -> None:
    out = tmp_path / "lines.json"
    summary = write_import(SVG_DIR / "lines.svg", out, tolerance=0.5)
    assert json.loads(out.read_text())["format"] == "inbetweener/drawing"
    assert summary.drawings["lines"][2] <= 0.5 and "lines:" in summary.lines()[0]
    from inbetweener import load_drawing

    assert len(load_drawing(out).strokes) == 3
    scene_out = tmp_path / "keys.json"
    summary = write_import(SVG_DIR / "keys.svg", scene_out, keys=True)
    assert summary.scene and set(summary.drawings) == {"key 1", "key 2"}
    assert json.loads(scene_out.read_text())["layers"][0]["shots"][0]["kind"] == "type1"
    with pytest.raises(OptionError, match=r"has 2 layers .* write a scene"):
        write_import(SVG_DIR / "keys.svg", tmp_path / "x.json")
    assert not (tmp_path / "x.json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keys.json", "lines.json"]


def test_keys_need_two_layers() -> None:
    with pytest.raises(FormatError, match="two or more layers; the file has 1"):
        svg_scene(import_svg(SVG_DIR / "lines.svg"), keys=True)


def test_importing_the_package_does_not_import_the_svg_parser() -> None:
    code = (
        "import sys, inbetweener; print('svgelements' in sys.modules, 'defusedxml' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


def test_round_off_segments_and_tiny_closing_lines(tmp_path: Path) -> None:
    # Drawn by other programs: a last line of 0.001 before Z, segments of round-off length.
    path = write(
        tmp_path,
        '<path d="M 10 10.001 L 10 1 L 20 1 L 20 10 L 10.000000000001 10 L 10 10.001 Z" '
        'fill="#888"/>'
        '<path d="M 50 50 C 60 40 70 40 80 50 L 80.0000000000001 50 C 90 60 100 60 110 50" '
        'fill="none" stroke="black"/>',
    )
    imp = import_svg(path, tolerance=0.25)
    assert imp.error <= 0.25
    d = imp.drawings["d"]
    square = d.kinds[d.strokes[0].start : d.strokes[0].stop]
    assert [k.value for k in square] == ["start", "corner", "corner", "corner", "end"]


def test_the_import_command_writes_a_drawing_or_a_scene(tmp_path: Path) -> None:
    from helpers import run_cli

    done = run_cli("import", str(SVG_DIR / "beziers.svg"), "-o", str(tmp_path / "b.json"))
    assert done.returncode == 0, done.stderr
    assert "error" in done.stderr and "(tolerance 0.5)" in done.stderr
    from inbetweener import load_drawing

    assert len(load_drawing(tmp_path / "b.json")) > 3
    keys = run_cli("import", str(SVG_DIR / "keys.svg"), "--scene", "-o", str(tmp_path / "k.json"))
    assert keys.returncode == 0 and "(scene, keys)" in keys.stderr
    scene = scene_from_json(json.loads((tmp_path / "k.json").read_text()))
    assert [s.kind for s in scene.model.layers[0].shots] == ["type1"]
    apart = run_cli("import", str(SVG_DIR / "keys.svg"), "--scene", "--layers", "-o",
                    str(tmp_path / "l.json"))  # fmt: skip
    assert apart.returncode == 0
    assert len(json.loads((tmp_path / "l.json").read_text())["layers"]) == 2
    two = run_cli("import", str(SVG_DIR / "keys.svg"), "-o", str(tmp_path / "x.json"))
    assert two.returncode == 2 and "write a scene" in two.stderr and "Traceback" not in two.stderr
    assert not (tmp_path / "x.json").exists()


def test_scene_keys_with_corners_in_one_key_only(tmp_path: Path) -> None:
    """Issue 19: a square in one key and a circle in the other (a loop), a zigzag and a
    smooth arc (open): the corners drawn in one key only are made smooth, through the
    command a user runs, whichever key has them."""
    from helpers import run_cli

    sharp = (
        '<path d="M 20 20 L 120 20 L 120 120 L 20 120 Z" fill="none" stroke="#000"/>'
        '<path d="M 20 160 L 50 140 L 80 160 L 110 140" fill="none" stroke="#000"/>'
    )
    round_ = (
        '<circle cx="220" cy="70" r="50" fill="none" stroke="#000"/>'
        '<path d="M 170 160 C 190 130 230 130 260 150" fill="none" stroke="#000"/>'
    )
    for first, second in ((sharp, round_), (round_, sharp)):
        svg = write(
            tmp_path,
            f'<g inkscape:groupmode="layer" inkscape:label="key 1">{first}</g>'
            f'<g inkscape:groupmode="layer" inkscape:label="key 2">{second}</g>',
        )
        out = tmp_path / "keys.json"
        done = run_cli("import", str(svg), "--scene", "-o", str(out))
        assert done.returncode == 0, done.stderr
        assert "(scene, keys)" in done.stderr
        doc = json.loads(out.read_text())
        for name in ("key 1", "key 2"):
            kinds = [row[2] for row in doc["drawings"][name]["points"]]
            assert "corner" not in kinds, (name, kinds)
            loop = doc["drawings"][name]["points"][: kinds.index("end") + 1]
            assert loop[0][:2] != loop[-1][:2]  # nor at the loop's start (a repeated point)
        scene = scene_from_json(doc)
        mid = scene.frame(6).layers[0].drawing.points
        assert np.isfinite(mid).all()
        assert mid[:, 0].min() > 0 and mid[:, 0].max() < 300  # between the two keys


def _star_path(turn: float, scale: float = 1.0) -> str:
    k = np.arange(10)
    z = np.where(k % 2 == 0, 80.0, 32.0) * np.exp(1j * (np.pi * k / 5 - np.pi / 2))
    z = 150 + 100j + scale * np.exp(1j * np.radians(turn)) * z
    return '<path d="M ' + " L ".join(f"{p.real:.3f} {p.imag:.3f}" for p in z) + ' Z"/>'


def test_import_scene_says_the_turn_and_takes_another(tmp_path: Path) -> None:
    """Issue 19: a star drawn turned by -22° is matched at -22° (the smallest of the turns
    that fit), the summary line says so and lists the rivals, and --turn picks one."""
    from helpers import run_cli

    svg = write(
        tmp_path,
        f'<g inkscape:groupmode="layer" inkscape:label="key 1">{_star_path(0)}</g>'
        f'<g inkscape:groupmode="layer" inkscape:label="key 2">{_star_path(-22, 1.1)}</g>',
    )
    done = run_cli("import", str(svg), "--scene", "-o", str(tmp_path / "s.json"))
    assert done.returncode == 0, done.stderr
    found = re.search(r"key 2: matched to key 1 turned (-?[\d.]+)° \(scale ([\d.]+)\)", done.stderr)
    assert found, done.stderr
    assert abs(float(found.group(1)) + 22) < 1 and abs(float(found.group(2)) - 1.1) < 0.01
    assert "-166.0°" in done.stderr and "--turn" in done.stderr
    other = run_cli("import", str(svg), "--scene", "--turn", "-160", "-o", str(tmp_path / "t.json"))
    assert other.returncode == 0, other.stderr
    assert "turned -166.0°" in other.stderr


def test_imported_keys_move_as_their_similarity_carried_evenly(tmp_path: Path) -> None:
    """Issue 19: keys drawn separately (a house turned -150° about a point beside it and
    scaled) move through ``import --scene`` as that similarity carried evenly, about its
    fixed point: the middle frame is the truth within 1% of the figure's size, where the
    centre moving straight (a rig's default) puts it far off the arc."""
    from helpers import run_cli

    house = np.array([0, 60, 60 - 40j, 30 - 70j, -40j]) + 100 + 160j
    pivot, mult = 170 + 130j, 1.1 * np.exp(1j * np.radians(-150))

    def polygon(z: np.ndarray) -> str:
        return '<path d="M ' + " L ".join(f"{p.real:.4f} {p.imag:.4f}" for p in z) + ' Z"/>'

    svg = write(
        tmp_path,
        f'<g inkscape:groupmode="layer" inkscape:label="key 1">{polygon(house)}</g>'
        f'<g inkscape:groupmode="layer" inkscape:label="key 2">'
        f"{polygon(pivot + mult * (house - pivot))}</g>",
    )
    out = tmp_path / "s.json"
    done = run_cli("import", str(svg), "--scene", "--turn", "-150", "-o", str(out))
    assert done.returncode == 0, done.stderr
    doc = json.loads(out.read_text())
    assert doc["layers"][0]["shots"][0]["paths_about"] == "fixed_point"
    half = pivot + np.sqrt(abs(mult)) * np.exp(0.5j * np.angle(mult)) * (house - pivot)
    size = float(np.ptp(house.real))

    def error(document: dict[str, object]) -> float:
        scene = scene_from_json(document, source="s.json")
        frames = doc["layers"][0]["shots"][0]["frames"]
        mid = scene.frame(frames - 1, fps=2 * doc["canvas"]["fps"]).layers[0].drawing
        z = mid.points @ np.array([1.0, 1j])
        return max(float(np.abs(z - h).min()) for h in half) / size

    assert error(doc) < 0.01
    doc["layers"][0]["shots"][0]["paths_about"] = "centre"
    assert error(doc) > 0.05


def test_keys_that_cannot_match_name_the_file_layers_and_layers_option(tmp_path: Path) -> None:
    from helpers import run_cli

    svg = write(
        tmp_path,
        '<g inkscape:groupmode="layer" inkscape:label="sky">'
        '<circle cx="50" cy="50" r="20"/><circle cx="150" cy="50" r="20"/></g>'
        '<g inkscape:groupmode="layer" inkscape:label="ground">'
        '<path d="M 0 150 L 300 150" stroke="#000"/></g>',
    )
    done = run_cli("import", str(svg), "--scene", "-o", str(tmp_path / "x.json"))
    assert done.returncode != 0 and "Traceback" not in done.stderr
    for part in (str(svg), "'sky' (2 strokes)", "'ground' (1 strokes)", "--layers"):
        assert part in done.stderr, done.stderr
    assert (
        run_cli(
            "import", str(svg), "--scene", "--layers", "-o", str(tmp_path / "y.json")
        ).returncode
        == 0
    )
