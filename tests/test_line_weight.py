"""Line weight (issue 20): width factors on the points and tapered ends, blended between keys
like the points, drawn as a filled outline by the raster and SVG backends, as a centre line
by the plotter."""

from __future__ import annotations

import base64
import json
import logging
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
import skia
from hypothesis import given, settings
from hypothesis import strategies as st

from inbetweener.backends.pen import Transform, stroke_polylines
from inbetweener.backends.plotter import PlotterSetup, hpgl
from inbetweener.backends.raster import RasterCanvas
from inbetweener.backends.svg import frame_svg
from inbetweener.backends.weight import stroke_weights, taper, weight_outline
from inbetweener.core.drawing import Drawing, DrawingError
from inbetweener.core.inbetween import Part, inbetween, type2
from inbetweener.core.timing import Ease
from inbetweener.formats.drawing_json import load_drawing, save_drawing
from inbetweener.frame import Frame, Layer
from inbetweener.scene import load_scene
from inbetweener.style import Style

from test_render import compare_golden

WHITE = (1.0, 1.0, 1.0, 1.0)
factor = st.floats(min_value=0.2, max_value=3.0, allow_nan=False)


def frame_of(drawing: Drawing, style: Style) -> Frame:
    return Frame(0, (Layer(drawing, (style,) * len(drawing.strokes)),))


def ink(pixels: np.ndarray) -> np.ndarray:
    """How much ink each pixel holds, 0 … 1 (the default ink, #1a1a1a, on white)."""
    out: np.ndarray = (255.0 - pixels[:, :, :3].astype(np.float64).mean(axis=2)) / (255.0 - 0x1A)
    return out


WAVE = [(20, 60, "start"), (70, 20, "smooth"), (120, 70, "corner"), (170, 30, "end")]


# -- the model ----------------------------------------------------------------------------


def test_rows_may_carry_a_width_factor_and_files_keep_it(tmp_path: Path) -> None:
    d = Drawing.from_rows([(0, 0, "start", 0.5), (10, 0, "smooth"), (20, 5, "end", 2)])
    assert d.width_factors.tolist() == [0.5, 1.0, 2.0]
    save_drawing(d, tmp_path / "d.json")
    back = load_drawing(tmp_path / "d.json")
    assert back == d and back.widths is not None
    assert json.loads((tmp_path / "d.json").read_text())["points"][0] == [0.0, 0.0, "start", 0.5]
    plain = Drawing.from_rows([(0, 0, "start"), (10, 0, "smooth"), (20, 5, "end")])
    assert plain.widths is None and plain != d
    save_drawing(plain, tmp_path / "p.json")  # files without factors are written as before
    assert json.loads((tmp_path / "p.json").read_text())["points"][0] == [0.0, 0.0, "start"]
    # the factors survive the interpolations' new positions
    assert plain.with_widths([1, 1, 1]) == plain
    assert d.with_points(d.points + 1).widths is d.widths
    with pytest.raises(
        DrawingError, match=r"point 1: width factor -1.0 is not a number in 0 … 100"
    ):
        Drawing.from_rows([(0, 0, "start"), (1, 0, "end", -1)])


# -- the profile --------------------------------------------------------------------------


@settings(max_examples=30, deadline=None)
@given(ys=st.lists(st.integers(-40, 40), min_size=2, max_size=6), width=st.floats(0.5, 20))
def test_a_profile_of_ones_is_the_style_width_everywhere(ys: list[int], width: float) -> None:
    rows = [(20.0 * i, float(y), "smooth") for i, y in enumerate(ys)]
    rows[0], rows[-1] = (*rows[0][:2], "start"), (*rows[-1][:2], "end")
    d = Drawing.from_rows(rows).with_widths(np.ones(len(rows)))
    style = Style(width=width)
    (line,) = stroke_polylines(Layer(d, (style,)), tolerance=0.05)
    assert np.allclose(stroke_weights(line, d, 0, style), width, rtol=0, atol=1e-12)


@settings(max_examples=12, deadline=None)
@given(ys=st.lists(st.integers(-25, 25), min_size=2, max_size=5), width=st.floats(1.5, 12))
def test_a_stroke_with_a_profile_of_ones_draws_as_todays_stroke(
    ys: list[int], width: float
) -> None:
    rows = [(15 + 30.0 * i, 60.0 + y, "smooth") for i, y in enumerate(ys)]
    rows[0], rows[-1] = (*rows[0][:2], "start"), (*rows[-1][:2], "end")
    plain = Drawing.from_rows(rows)
    ones = plain.with_widths(np.ones(len(rows)))
    canvas = RasterCanvas((200, 120), (200, 120), background=WHITE)
    before = ink(canvas.render(frame_of(plain, Style(width=width))).copy())
    after = ink(canvas.render(frame_of(ones, Style(width=width))).copy())
    # the same shape; only the antialiasing of its edges differs (a round pen's outline
    # against skia's stroker, which may differ by half a pixel's ink where a sampled curve
    # turns sharply): in all, a few hundredths of a pixel's ink
    assert abs(before.sum() - after.sum()) <= 0.02 * before.sum() + 2
    assert np.abs(before - after).max() < 0.6
    assert np.count_nonzero(np.abs(before - after) > 0.2) <= 12  # at the round ends
    assert np.sqrt(np.mean((before - after) ** 2)) < 0.03


@settings(max_examples=20, deadline=None)
@given(factors=st.lists(factor, min_size=3, max_size=3), width=st.floats(4, 16))
def test_the_outline_is_width_times_factor_at_each_point(
    factors: list[float], width: float
) -> None:
    """A straight stroke: the ink in the pixel column through each point is its width."""
    rows = [(40, 100, "start"), (200, 100, "smooth"), (360, 100, "end")]
    d = Drawing.from_rows([(*r, f) for r, f in zip(rows, factors, strict=True)])
    canvas = RasterCanvas((400, 200), (400, 200), background=WHITE)
    covered = ink(canvas.render(frame_of(d, Style(width=width, curve="polyline"))))
    for (x, _, _), f in zip(rows[1:], factors[1:], strict=True):
        col = covered[:, int(x) - 1 : int(x) + 1].sum(axis=0) / 1  # the pixels either side
        assert abs(col.mean() - width * f) < 1.0, (x, col, width * f)
    # the first point is the centre of the round end: the column there holds the disc
    assert abs(covered[:, 39:41].sum(axis=0).mean() - width * factors[0]) < 1.0


def test_tapers_go_to_nothing_at_the_ends_and_are_full_between() -> None:
    u = np.linspace(0, 1, 101)
    t = taper(u, start=0.25, end=0.1)
    assert t[0] == 0 and t[-1] == 0 and np.all(t[26:89] == 1)
    assert np.all(np.diff(t[:26]) > 0) and np.all(np.diff(t[90:]) < 0)
    assert np.array_equal(taper(u, start=0, end=0), np.ones_like(u))


def test_the_outline_pieces_all_turn_one_way() -> None:
    rng = np.random.default_rng(7)
    line = np.cumsum(rng.normal(size=(200, 2)) * 5, axis=0)
    widths = rng.uniform(0, 6, size=200)
    discs, hulls = weight_outline(line, widths)
    x, y = hulls[:, :, 0], hulls[:, :, 1]
    area = (x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y).sum(axis=1)
    assert len(hulls) > 150 and np.all(area <= 1e-9)
    assert np.allclose(discs[:, 2], widths / 2)


# -- blending -----------------------------------------------------------------------------


@settings(max_examples=30, deadline=None)
@given(
    ws=st.lists(factor, min_size=4, max_size=4),
    we=st.lists(factor, min_size=4, max_size=4),
    family=st.sampled_from(["sine", "cubic", "back"]),
)
def test_the_keys_profiles_blend_by_the_points_own_fractions(
    ws: list[float], we: list[float], family: str
) -> None:
    a = Drawing.from_rows([(*r, w) for r, w in zip(WAVE, ws, strict=True)])
    b = Drawing.from_rows([(x + 30, y * 1.2, k) for x, y, k in WAVE]).with_widths(we)
    timing = Ease(kind="in_out", family=family)
    frames = inbetween(
        a, b, parts=[Part(0, 3, tip=3, base=0, timing=timing)], frames=9, method="linear"
    )
    assert frames.widths is not None
    lam = timing.fractions(8)
    # the points' own blend, read back from point 0's x: (1 − λ)·20 + λ·50
    assert np.allclose((frames.points[:, 0, 0] - 20) / 30, lam)
    expected = (1 - lam)[:, None] * np.array(ws) + lam[:, None] * np.array(we)
    assert np.allclose(frames.widths, expected, rtol=0, atol=1e-12)
    assert np.allclose(frames[4].width_factors, expected[4])


def test_a_key_without_factors_blends_as_ones_and_type_ii_carries_its_own() -> None:
    a = Drawing.from_rows([(*r, 3.0) for r in WAVE])
    b = Drawing.from_rows([(x, y + 10, k) for x, y, k in WAVE])
    frames = inbetween(a, b, parts=[], frames=5)  # points in no part: linear in time
    assert frames.widths is not None
    assert np.allclose(frames.widths[:, 0], [3.0, 2.5, 2.0, 1.5, 1.0])
    moved = type2(a, tip=3, base=0, tip_path=[[170, 30], [200, 60]], base_path=[[20, 60], [50, 90]])
    assert all(np.array_equal(f.width_factors, a.widths) for f in moved)  # type: ignore[arg-type]
    assert inbetween(b, b, parts=[], frames=3).widths is None  # no factors: none made


# -- the backends -------------------------------------------------------------------------


def tapered_frame() -> Frame:
    d = Drawing.from_rows([(*r, f) for r, f in zip(WAVE, [0.6, 1.6, 1.0, 0.8], strict=True)])
    return frame_of(d, Style(width=10, taper_start=0.3, taper_end=0.15))


def test_a_tapered_stroke_matches_its_golden_image(update_goldens: bool) -> None:
    canvas = RasterCanvas((190, 90), (380, 180), background=WHITE)
    pixels = canvas.render(tapered_frame())
    compare_golden("line_weight_tapered", pixels, update_goldens, tol=4.0)
    covered = ink(pixels)
    assert covered[118, 38:44].max() < 0.5  # the tip, tapered to nothing, hardly inked
    assert covered[:, 120].sum() > 25  # where the pressure was high: over twice the width


def test_svg_draws_the_outline_as_one_filled_path_that_reads_as_the_raster() -> None:
    frame = tapered_frame()
    svg = frame_svg(frame, size=(190, 90), transform=Transform(), background=WHITE, tolerance=0.1)
    paths = [e for e in ET.fromstring(svg).iter() if e.tag.endswith("path")]
    assert len(paths) == 1
    (p,) = paths
    assert p.get("class") == "weighted" and p.get("fill") == "#1a1a1a"
    assert p.get("stroke") is None and p.get("fill-rule") == "nonzero"
    assert " A" in p.get("d", "") and p.get("d", "").count("Z") > 50
    # read back by skia's own SVG renderer: the same picture as the raster backend
    stream = skia.MemoryStream(svg.encode("utf-8"), True)
    dom = skia.SVGDOM.MakeFromStream(stream)
    surface = skia.Surface(380, 180)
    canvas = surface.getCanvas()
    canvas.clear(skia.ColorWHITE)
    canvas.scale(2, 2)
    dom.render(canvas)
    read = ink(surface.makeImageSnapshot().toarray()[:, :, [2, 1, 0, 3]])
    raster = ink(RasterCanvas((190, 90), (380, 180), background=WHITE).render(frame))
    assert read.sum() > 1000
    assert abs(read.sum() - raster.sum()) < 0.01 * raster.sum()
    assert np.sqrt(np.mean((read - raster) ** 2)) < 0.03


def test_strokes_without_a_profile_are_drawn_as_before() -> None:
    plain = frame_of(Drawing.from_rows(WAVE), Style(width=6))
    svg = frame_svg(plain, size=(190, 90), transform=Transform(), background=WHITE, tolerance=0.1)
    assert 'class="weighted"' not in svg and 'stroke-width="6"' in svg


def test_the_plotter_draws_the_centre_line() -> None:
    weighted = hpgl([tapered_frame()] * 2, canvas=(190, 90), setup=PlotterSetup())
    plain = hpgl(
        [frame_of(Drawing.from_rows(WAVE), Style(width=10))] * 2,
        canvas=(190, 90),
        setup=PlotterSetup(),
    )
    assert weighted == plain  # the same centre line, pen down and up as before


def test_the_plotters_warning_is_given_once(caplog: pytest.LogCaptureFixture) -> None:
    from inbetweener.backends import plotter

    plotter._say_no_weight.cache_clear()
    with caplog.at_level(logging.WARNING, logger="inbetweener.backends.plotter"):
        hpgl([tapered_frame()] * 3, canvas=(190, 90), setup=PlotterSetup())
    said = [r for r in caplog.records if "cannot vary its width" in r.getMessage()]
    assert len(said) == 1


# -- scenes -------------------------------------------------------------------------------


def test_a_scene_with_factors_and_tapers_renders_its_inbetweens_blended(tmp_path: Path) -> None:
    scene = {
        "format": "inbetweener/scene",
        "version": 2,
        "canvas": {"width": 200, "height": 100, "fps": 12},
        "styles": {"brush": {"width": 8, "taper_start": 0.2, "taper_end": 0.2}},
        "drawings": {
            "a": {"points": [[*r, 0.5] for r in WAVE], "style": "brush"},
            "b": {"points": [[x, y + 5, k, 2.0] for x, y, k in WAVE], "style": "brush"},
        },
        "layers": [{"name": "ink", "shots": [{"kind": "type1", "keys": ["a", "b"], "frames": 5}]}],
    }
    path = tmp_path / "weight.json"
    path.write_text(json.dumps(scene))
    s = load_scene(path)
    layer = s.frame(2).layers[0]
    assert layer.styles[0].taper_start == 0.2
    assert np.allclose(layer.drawing.width_factors, 1.25)
    canvas = RasterCanvas((200, 100), (200, 100), background=WHITE)
    sums = [ink(canvas.render(s.frame(j)).copy()).sum() for j in (0, 2, 4)]
    assert sums[0] < sums[1] < sums[2]  # heavier as the factor grows from 0.5 to 2
    # The PNG sequence and the SVG frames the render command writes draw them so too.
    from PIL import Image

    from inbetweener.render import SequenceOptions, render

    render(s, tmp_path / "png", options=SequenceOptions("png"), frames=[0, 4])
    pngs = sorted((tmp_path / "png").glob("*.png"))
    drawn = [ink(np.asarray(Image.open(p).convert("RGBA"))).sum() for p in pngs]
    assert np.allclose(drawn, [sums[0], sums[2]], rtol=0.01)
    render(s, tmp_path / "svg", options=SequenceOptions("svg"), frames=[0])
    (svg,) = (tmp_path / "svg").glob("*.svg")
    assert 'class="weighted"' in svg.read_text()


def test_the_studio_receives_each_profiled_strokes_widths() -> None:
    from inbetweener.studio.geometry import encode_layer

    frame = tapered_frame()
    layer = frame.layers[0]
    enc = encode_layer(layer, tolerance=0.25)
    (line,) = stroke_polylines(layer, tolerance=0.25)
    got = np.frombuffer(base64.b64decode(enc["weights"]["0"]), dtype="<f4")
    assert np.allclose(got, stroke_weights(line, layer.drawing, 0, layer.styles[0]), atol=1e-4)
    plain = encode_layer(Layer(Drawing.from_rows(WAVE), (Style(),)), tolerance=0.25)
    assert "weights" not in plain


@pytest.mark.parametrize(
    ("row", "message"),
    [
        ([10, 0, "end", -2], r"points\[1\]\[3\]: expected greater than or equal to 0, got -2"),
        ([10, 0, "end", "x"], r"points\[1\]\[3\]: expected a valid number"),
        ([10, 0, "end", 1e9], r"points\[1\]\[3\]: expected less than or equal to 100"),
        ([10, 0, "end", 1, 2], r"points\[1\]: tuple should have at most 3 items"),
    ],
)
def test_a_scenes_bad_width_factor_is_named(
    tmp_path: Path, row: list[object], message: str
) -> None:
    from inbetweener.formats.jsonio import FormatError

    scene = {
        "format": "inbetweener/scene",
        "version": 2,
        "drawings": {"a": {"points": [[0, 0, "start"], row]}},
        "layers": [{"name": "l", "shots": [{"kind": "hold", "drawing": "a", "frames": 2}]}],
    }
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(scene))
    with pytest.raises(FormatError, match=r"drawings\.a\." + message):
        load_scene(path)


@settings(max_examples=25, deadline=None)
@given(
    fa=st.lists(factor, min_size=4, max_size=4),
    fb=st.lists(factor, min_size=5, max_size=5),
    auto=st.booleans(),
)
def test_an_alignment_carries_the_width_factors(
    fa: list[float], fb: list[float], auto: bool
) -> None:
    """Resampled keys keep each anchor's factor, and between anchors the factors run between
    their section's own (linear along the curve)."""
    from inbetweener.core.align import align

    a = Drawing.from_rows([(*r, f) for r, f in zip(WAVE, fa, strict=True)])
    rows_b = [(20, 65, "start"), (45, 40, "smooth"), (70, 25, "smooth"), (120, 75, "corner")]
    b = Drawing.from_rows([(*r, f) for r, f in zip([*rows_b, (170, 35, "end")], fb, strict=True)])
    al = align(a, b, auto=auto)
    assert al.start.widths is not None and al.end.widths is not None
    for d, own, index in ((a, fa, al.start_index), (b, fb, al.end_index)):
        new = al.start if d is a else al.end
        for i, j in enumerate(index.tolist()):
            if j >= 0:
                assert new.width_factors[j] == pytest.approx(own[i])
        assert np.all(new.width_factors >= min(own) - 1e-9)
        assert np.all(new.width_factors <= max(own) + 1e-9)
    plain = align(Drawing.from_rows(WAVE), Drawing.from_rows([*rows_b, (170, 35, "end")]))
    assert plain.start.widths is None and plain.end.widths is None


def test_the_frames_json_carries_the_blended_factors(tmp_path: Path) -> None:
    from inbetweener.render.frames_json import frames_document

    scene = {
        "format": "inbetweener/scene",
        "version": 2,
        "drawings": {
            "a": {"points": [[*r, 1.0] for r in WAVE]},
            "b": {"points": [[x, y + 5, k, 3.0] for x, y, k in WAVE]},
            "c": {"points": [list(r) for r in WAVE]},
        },
        "layers": [
            {"name": "ink", "shots": [{"kind": "type1", "keys": ["a", "b"], "frames": 3}]},
            {"name": "plain", "shots": [{"kind": "hold", "drawing": "c", "frames": 3}]},
        ],
    }
    path = tmp_path / "s.json"
    path.write_text(json.dumps(scene))
    doc = frames_document(load_scene(path))
    ink, plain = doc["frames"][1]["layers"]
    assert [r[3] for r in ink["points"]] == [2.0] * 4
    assert all(len(r) == 3 for r in plain["points"])
