"""Clip paths applied to the geometry, the drawings in the order the file paints them, and
what is still not drawn said one line per kind (issue 19, "SVG read as a browser reads it")."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

from inbetweener import FormatError, import_svg
from inbetweener.formats.svg_read import read_svg
from test_fuzz import in_folder, run_cli, svg_element, svg_text
from test_svg_browser import HEAD, ours, write
from test_svg_render import reference_raster

CIRCLE = '<defs><clipPath id="c"><circle cx="50" cy="50" r="30"/></clipPath></defs>'


def ends(path: Path) -> list[tuple[complex, complex, bool]]:
    """The subpaths of each stroked shape: first point, last point, closed."""
    doc = read_svg(path)
    return [
        (complex(c[0, 0]), complex(c[-1, 3]), closed)
        for s in doc.shapes
        if s.stroke is not None
        for c, closed in s.subpaths
    ]


def near(z: complex, want: complex) -> bool:
    return abs(z - want) < 1e-6


def ink_rows(pixels: NDArray[np.uint8], channel: int) -> NDArray[np.bool_]:
    """Pixels where ``channel`` is strong and the others are weak."""
    rgb = pixels[..., :3].astype(int)
    others = [k for k in range(3) if k != channel]
    out: NDArray[np.bool_] = (rgb[..., channel] > 200) & (rgb[..., others].max(axis=-1) < 80)
    return out


def test_a_fill_is_cut_to_its_clip_path_as_a_browser_draws_it(tmp_path: Path) -> None:
    path = write(
        tmp_path, CIRCLE + '<rect width="100" height="100" fill="#f00" clip-path="url(#c)"/>'
    )
    mine = ink_rows(ours(path), 0)
    theirs = ink_rows(reference_raster(path, (100, 100)), 0)
    assert mine.sum() == pytest.approx(math.pi * 30**2, rel=0.03)  # not the whole square
    assert (mine != theirs).sum() < 0.03 * theirs.sum()
    assert import_svg(path).warnings == ()


def test_a_stroke_keeps_the_pieces_of_its_line_inside_the_clip(tmp_path: Path) -> None:
    body = CIRCLE + (
        '<g clip-path="url(#c)" transform="translate(10 0)">'
        '<path d="M0 50 L100 50" stroke="black" stroke-width="4" fill="none"/></g>'
    )
    # the clip is in the group's user space: the circle's centre moves with it to (60, 50)
    ((a, b, closed),) = ends(write(tmp_path, body))
    assert near(a, 30 + 50j) and near(b, 90 + 50j) and not closed


def test_a_closed_stroke_cut_by_the_clip_is_one_piece_across_its_start(tmp_path: Path) -> None:
    # a square outline starting at its top left corner, clipped to the left half: one
    # open piece from (50, 80) round the left side to (50, 20), not two
    clip = '<defs><clipPath id="c"><rect width="50" height="100"/></clipPath></defs>'
    body = clip + '<path d="M20 20 H80 V80 H20 Z" stroke="black" fill="none" clip-path="url(#c)"/>'
    ((a, b, closed),) = ends(write(tmp_path, body))
    assert near(a, 50 + 80j) and near(b, 50 + 20j) and not closed


def test_a_shape_wholly_inside_its_clip_is_kept_as_it_is(tmp_path: Path) -> None:
    body = CIRCLE + '<path d="M40 40 H60 V60 H40 Z" stroke="black" fill="red" clip-path="url(#c)"/>'
    (shape,) = read_svg(write(tmp_path, body)).shapes
    assert shape.stroke is not None and shape.fill is not None
    ((ctrl, closed),) = shape.subpaths
    assert closed and len(ctrl) == 4


def test_nested_clips_intersect(tmp_path: Path) -> None:
    clips = (
        '<defs><clipPath id="l"><rect width="60" height="100"/></clipPath>'
        '<clipPath id="r"><rect x="40" width="60" height="100"/></clipPath></defs>'
    )
    body = clips + (
        '<g clip-path="url(#l)"><path d="M0 50 H100" stroke="black" clip-path="url(#r)"/></g>'
    )
    ((a, b, _),) = ends(write(tmp_path, body))
    assert near(a, 40 + 50j) and near(b, 60 + 50j)


coords = st.floats(min_value=5, max_value=95, allow_nan=False)


@settings(max_examples=25, deadline=None)
@given(coords, coords, coords, coords, st.floats(20, 45), st.floats(20, 45))
def test_a_clipped_segment_is_the_segment_inside_the_box(
    tmp_path_factory: pytest.TempPathFactory,
    x0: float,
    y0: float,
    x1: float,
    y1: float,
    w: float,
    h: float,
) -> None:
    box = (50 - w, 50 - h, 50 + w, 50 + h)
    p, q = complex(x0, y0), complex(x1, y1)
    assume(abs(q - p) >= 1)
    # on a side, inside and outside are a matter of rounding (a browser draws half of it)
    assume(all(abs(x - e) > 1e-2 for x in (x0, x1) for e in (box[0], box[2])))
    assume(all(abs(y - e) > 1e-2 for y in (y0, y1) for e in (box[1], box[3])))
    # where the segment is inside the box: 0 <= t <= 1 with every side's inequality
    lo, hi = 0.0, 1.0
    d = q - p
    for start, delta, low, high in (
        (p.real, d.real, box[0], box[2]),
        (p.imag, d.imag, box[1], box[3]),
    ):
        if abs(delta) < 1e-12:
            if not low <= start <= high:
                lo, hi = 1.0, 0.0
            continue
        ta, tb = sorted(((low - start) / delta, (high - start) / delta))
        lo, hi = max(lo, ta), min(hi, tb)
    clip = (
        f'<defs><clipPath id="c"><rect x="{box[0]!r}" y="{box[1]!r}" width="{2 * w!r}" '
        f'height="{2 * h!r}"/></clipPath></defs>'
    )
    line = f'd="M{x0!r} {y0!r} L{x1!r} {y1!r}" stroke="black" fill="none"'
    body = clip + f'<path {line} clip-path="url(#c)"/>'
    got = ends(write(tmp_path_factory.mktemp("seg"), body))
    if hi - lo < 1e-3:
        assert len(got) <= 1  # nothing, or a sliver where it grazes a side
        return
    ((a, b, _),) = got
    assert abs(a - (p + lo * d)) < 1e-3 and abs(b - (p + hi * d)) < 1e-3


def test_a_clip_path_referring_to_itself_is_applied_once(tmp_path: Path) -> None:
    body = (
        '<defs><clipPath id="c" clip-path="url(#c)">'
        '<rect width="50" height="100" clip-path="url(#c)"/></clipPath></defs>'
        '<path d="M0 50 H100" stroke="black" clip-path="url(#c)"/>'
    )
    ((a, b, _),) = ends(write(tmp_path, body))
    assert near(a, 50j) and near(b, 50 + 50j)


def test_a_clip_path_holding_a_use_of_what_it_clips_is_refused_or_read(tmp_path: Path) -> None:
    body = (
        '<g id="g" clip-path="url(#c)"><clipPath id="c"><use xlink:href="#g"/></clipPath>'
        '<path d="M0 50 H100" stroke="black"/></g>'
    )
    path = write(tmp_path, body)
    try:
        imp = import_svg(path)
    except FormatError as exc:  # a <use> cycle: refused in one line naming the file
        assert str(path) in str(exc) and "\n" not in str(exc)
    else:
        assert all(np.isfinite(d.points).all() for d in imp.drawings.values())


@pytest.mark.parametrize("ref", ["#nope", "#p", ""])
def test_a_clip_path_naming_no_clip_path_clips_nothing(tmp_path: Path, ref: str) -> None:
    body = (
        '<path id="p" d="M0 0 H10" stroke="black"/>'
        f'<path d="M0 50 H100" stroke="black" clip-path="url({ref})"/>'
    )
    path = write(tmp_path, body)
    assert (50j, 100 + 50j, False) in ends(path)
    assert import_svg(path).warnings == ()  # as browsers draw it: nothing is left out


def test_clip_paths_not_applied_are_said(tmp_path: Path) -> None:
    bbox = (
        '<defs><clipPath id="b" clipPathUnits="objectBoundingBox">'
        '<rect width="0.5" height="1"/></clipPath></defs>'
        '<path d="M0 50 H100" stroke="black" clip-path="url(#b)"/>'
    )
    (line,) = import_svg(write(tmp_path, bbox)).warnings
    assert "1 × clip paths in objectBoundingBox units (ignored: drawn unclipped)" in line


def test_the_copies_of_clip_paths_are_bounded(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import inbetweener.formats.svg_clip as svg_clip

    monkeypatch.setattr(svg_clip, "MAX_CLIP_COPIES", 5)
    body = (
        '<defs><clipPath id="c"><rect width="50" height="100"/><rect y="60" width="100" '
        'height="40"/></clipPath></defs>'
        + '<path d="M0 50 H100" stroke="black" clip-path="url(#c)"/>'
        * 3
    )
    path = write(tmp_path, body)
    (line,) = import_svg(path).warnings  # the first one's 3 elements fit, not the next ones'
    assert "2 × clip paths beyond the copies read (ignored: drawn unclipped)" in line
    assert len(ends(path)) == 3 and near(ends(path)[0][1], 50 + 50j)


def test_shapes_after_a_layer_paint_over_it(tmp_path: Path) -> None:
    ink = 'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"'
    text = HEAD.replace("<svg ", f"<svg {ink} ") + (
        '<path d="M2 2 H98 V98 H2 Z" fill="#00f"/>'
        '<g inkscape:groupmode="layer" inkscape:label="paper">'
        '<rect x="10" y="10" width="80" height="80" fill="#fff"/></g>'
        '<circle cx="50" cy="50" r="20" fill="#f00"/></svg>'
    )
    path = tmp_path / "card.svg"
    path.write_text(text, encoding="utf-8")
    imp = import_svg(path)
    assert list(imp.drawings) == ["card", "paper", "card 2"]  # as the file paints them
    pixels = ours(path)
    assert tuple(pixels[50, 50, :3]) == (255, 0, 0)  # the figure over the paper
    assert tuple(pixels[15, 15, :3]) == (255, 255, 255)
    assert tuple(pixels[5, 5, :3]) == (0, 0, 255)


def test_a_stroke_scaled_unevenly_is_as_wide_as_the_scales_average(tmp_path: Path) -> None:
    body = '<g transform="scale(4 1)"><path d="M5 50 H20" stroke="black" stroke-width="2"/></g>'
    imp = import_svg(write(tmp_path, body))
    ((style,),) = imp.styles.values()
    assert style.width == pytest.approx(2 * math.sqrt(4 * 1))  # the geometric mean
    (line,) = imp.warnings
    assert "1 × non-uniform scales of stroke widths (width averaged)" in line


def test_text_in_a_clip_path_clips_to_its_glyphs(tmp_path: Path) -> None:
    body = (
        '<defs><clipPath id="t"><text x="10" y="80" font-size="80" '
        'font-family="DejaVu Sans">I</text></clipPath></defs>'
        '<rect width="100" height="100" fill="#f00" clip-path="url(#t)"/>'
    )
    shapes = read_svg(write(tmp_path, body)).shapes
    assert len(shapes) == 1
    ((ctrl, _),) = shapes[0].subpaths
    assert ctrl.real.min() > 10 and ctrl.real.max() < 40  # the letter's bar, not the square


def test_inkscape_tspan_lines_are_drawn_where_each_says(tmp_path: Path) -> None:
    body = (
        '<text x="10" y="30" style="font-size:20px;font-family:DejaVu Sans;fill:#000">'
        '<tspan x="10" y="30">I</tspan><tspan x="60" y="80" style="fill:#f00">I</tspan></text>'
    )
    imp = import_svg(write(tmp_path, body), tolerance=0.1)
    (line,) = imp.warnings
    assert (
        line
        == f"{imp.source}: warning: not as drawn: 2 × text drawn as outlines in the fonts at hand"
    )
    (styles,) = imp.styles.values()
    assert {s.fill for s in styles} == {(0.0, 0.0, 0.0, 1.0), (1.0, 0.0, 0.0, 1.0)}
    (drawing,) = imp.drawings.values()
    xs, ys = drawing.points[:, 0], drawing.points[:, 1]
    assert xs.min() == pytest.approx(10, abs=4) and xs.max() == pytest.approx(66, abs=4)
    assert ys.min() == pytest.approx(30 - 15, abs=3) and ys.max() == pytest.approx(80, abs=1)


def test_a_tspan_placed_after_other_glyphs_is_left_out_and_said(tmp_path: Path) -> None:
    body = '<text x="5" y="50"><tspan x="5" y="50">a</tspan><tspan dx="3">b</tspan></text>'
    path = write(tmp_path, body + '<path d="M0 0L9 9" stroke="black"/>')
    (line,) = import_svg(path).warnings
    assert "1 × text with <tspan> or <textPath> placed by the glyphs before (left out)" in line


def test_lines_too_costly_to_clip_are_drawn_unclipped_and_said(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import inbetweener.formats.svg_clip as svg_clip

    body = CIRCLE + '<path d="M0 50 H100" stroke="black" clip-path="url(#c)"/>' * 2
    path = write(tmp_path, body)
    assert [near(a, 20 + 50j) and near(b, 80 + 50j) for a, b, _ in ends(path)] == [True] * 2
    monkeypatch.setattr(svg_clip, "MAX_CLIP_WORK", 1)  # not even one line's worth
    (line,) = import_svg(path).warnings
    assert "2 × clip paths too complex to apply (drawn unclipped)" in line
    assert [(near(a, 50j), near(b, 100 + 50j)) for a, b, _ in ends(path)] == [(True, True)] * 2


def test_a_clipped_element_drawn_by_use_is_drawn_unclipped_and_said(tmp_path: Path) -> None:
    body = CIRCLE + (
        '<defs><path id="p" d="M0 50 H100" stroke="black" clip-path="url(#c)"/></defs>'
        '<use xlink:href="#p"/><use xlink:href="#p" y="20"/>'
    )
    path = write(tmp_path, body)
    (line,) = import_svg(path).warnings
    assert "1 × clip paths of elements drawn by <use> (ignored: drawn unclipped)" in line
    assert sorted(a.imag for a, _, _ in ends(path)) == [50, 70]
    assert all(near(b - a, 100) for a, b, _ in ends(path))


def test_many_clipped_siblings_each_get_their_region(tmp_path: Path) -> None:
    clip = '<defs><clipPath id="c"><rect width="50" height="100"/></clipPath></defs>'
    lines = "".join(
        f'<path d="M0 {k / 5!r} H100" stroke="black" clip-path="url(#c)"/>' for k in range(500)
    )
    got = ends(write(tmp_path, clip + lines))
    assert len(got) == 500 and all(near(b - a, 50) for a, b, _ in got)


def test_clips_nested_as_deep_as_the_reader_allows_intersect(tmp_path: Path) -> None:
    from inbetweener.formats.svg_guard import MAX_DEPTH

    clip = '<defs><clipPath id="c"><rect width="50" height="100"/></clipPath></defs>'
    depth = MAX_DEPTH - 5
    body = (
        clip
        + '<g clip-path="url(#c)">' * depth
        + '<path d="M0 50 H100" stroke="black" fill="none"/>'
        + "</g>" * depth
    )
    ((a, b, _),) = ends(write(tmp_path, body))
    assert near(a, 50j) and near(b, 50 + 50j)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.lists(svg_element, min_size=1, max_size=3),
    st.lists(svg_element, min_size=1, max_size=3),
    st.sampled_from(["url(#a)", "url(#b)", "url(#)", "url(#a", "none", "url(#a) extra"]),
    st.sampled_from(["", "objectBoundingBox", "userSpaceOnUse"]),
)
def test_any_small_clipped_document_imports_or_is_refused_in_one_line(
    inside: list[Any], drawn: list[Any], ref: str, units: str
) -> None:
    clip = (
        "clipPath",
        {"id": "a", "clip-path": ref, **({"clipPathUnits": units} if units else {})},
        inside,
    )
    marked = [(tag, {**attrs, "clip-path": ref}, kids) for tag, attrs, kids in drawn]
    root = ("svg", {"xmlns": "http://www.w3.org/2000/svg", "width": "100", "height": "100"},
            [("defs", {}, [clip]), ("g", {"clip-path": ref, "id": "b"}, marked)])  # fmt: skip
    with in_folder(svg_text(root), "f.svg"):
        run_cli(["import", "f.svg", "-o", "f.json"], "f.svg")
