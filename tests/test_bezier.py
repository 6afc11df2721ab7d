"""Smoothed strokes as cubic Bézier pieces within the tolerance (backends/bezier.py, issue 19)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from inbetweener import METHODS, Drawing, smooth
from inbetweener.backends.bezier import fit_stroke, fit_strokes, split_to, stroke_breaks

from helpers import drawings, point_to_polyline


def dense(ctrls: list[np.ndarray], n: int = 200) -> np.ndarray:
    """The pieces sampled densely (each at ``n`` parameters), one polyline."""
    u = np.linspace(0.0, 1.0, n)[:, None]
    basis = [(1 - u) ** 3, 3 * u * (1 - u) ** 2, 3 * u**2 * (1 - u), u**3]
    return np.concatenate([sum(b * c[j] for j, b in enumerate(basis)) for c in ctrls])


Stroke = tuple[np.ndarray, np.ndarray, np.ndarray, bool]


def strokes(d: Drawing, method: str, tolerance: float) -> list[Stroke]:
    lines = smooth(d, method=method, tolerance=tolerance)  # type: ignore[arg-type]
    out = []
    for s, line in enumerate(lines):
        st_ = d.strokes[s]
        closed = bool(d.closed[s])
        breaks, corners = stroke_breaks(line, d.points[st_], d.codes[st_], closed=closed)
        out.append((line, breaks, corners, closed))
    return out


@settings(max_examples=30, deadline=None)
@given(drawings(), st.sampled_from(METHODS), st.sampled_from([0.1, 0.5]))
def test_the_pieces_stay_within_the_tolerance_of_the_polyline_both_ways(
    d: Drawing, method: str, tolerance: float
) -> None:
    given_ = strokes(d, method, tolerance / 2)
    for (line, breaks, _, _), (ctrls, counts) in zip(
        given_, fit_strokes(given_, tolerance=tolerance), strict=True
    ):
        curve = dense(ctrls)
        # the curve's samples against the polyline (a lower bound of the true distance), and
        # the polyline's points against the densely sampled curve (whose chords sag by less
        # than a thousandth of the tolerance here)
        assert point_to_polyline(curve, line).max() <= tolerance * 1.0001
        assert point_to_polyline(line, curve).max() <= tolerance * 1.001 + 1e-9
        # a vertex at every typed point: the pieces of each span start on its typed point
        ends = np.array([c[0] for c in ctrls] + [ctrls[-1][3]])
        for i in breaks:
            assert np.hypot(*(ends - line[i]).T).min() < 1e-9
        assert sum(counts) == len(ctrls) or len(ctrls) == 1


def test_a_vertex_per_typed_point_not_per_sample() -> None:
    """A smooth closed stroke of eight typed points, densely sampled, is a few pieces a span
    (the walk's head outline was 131 vertices in every frame, issue 19)."""
    t = np.linspace(0, 2 * np.pi, 9)[:-1]
    rows = [(200 * np.cos(a), 120 * np.sin(a), "start" if k == 0 else "smooth")
            for k, a in enumerate(t)]  # fmt: skip
    rows[-1] = (*rows[-1][:2], "end")
    d = Drawing.from_rows(rows, closed=[0])
    ((line, breaks, corners, closed),) = strokes(d, "analog", 0.01)
    ctrls, counts = fit_stroke(line, breaks, corners, closed=closed, tolerance=0.1)
    assert len(line) > 200 and len(counts) == 8
    assert len(ctrls) <= 3 * 8 and len(ctrls) < len(line) / 10


@settings(max_examples=15, deadline=None)
@given(drawings(max_strokes=3))
def test_strokes_fitted_together_are_each_fitted_alone(d: Drawing) -> None:
    given_ = strokes(d, "analog", 0.05)
    together = fit_strokes(given_, tolerance=[0.1, 0.3, 0.05][: len(given_)])
    for (line, breaks, corners, closed), (ctrls, counts), tol in zip(
        given_, together, [0.1, 0.3, 0.05], strict=False
    ):
        alone, alone_counts = fit_stroke(line, breaks, corners, closed=closed, tolerance=tol)
        assert counts == alone_counts
        assert np.allclose(np.array(ctrls), np.array(alone), rtol=0, atol=1e-9)


def test_a_straight_run_of_samples_is_one_piece_and_a_corner_is_kept() -> None:
    line = np.array([[0.0, 0.0], [1, 0], [2, 0], [3, 0], [4, 0], [4, 1], [4, 2], [4, 3]])
    ctrls, counts = fit_stroke(line, np.array([0, 4, 7]), np.array([False, True, False]),
                               closed=False, tolerance=0.01)  # fmt: skip
    assert counts == [1, 1]
    assert np.allclose(ctrls[0][3], [4, 0]) and np.allclose(ctrls[1][0], [4, 0])
    # the corner keeps each side's own direction: along x into it, along y out of it
    assert abs(ctrls[0][2][1]) < 1e-12 and abs(ctrls[1][1][0] - 4) < 1e-12


def test_splitting_pieces_keeps_the_curve() -> None:
    ctrls = [np.array([[0.0, 0.0], [10, 20], [30, 20], [40, 0]]),
             np.array([[40.0, 0.0], [45, -5], [50, -5], [52, 0]])]  # fmt: skip
    more = split_to(ctrls, 5)
    assert len(more) == 5
    assert point_to_polyline(dense(more), dense(ctrls, 4000)).max() < 1e-3
    assert point_to_polyline(dense(ctrls), dense(more, 4000)).max() < 1e-3


def test_an_svg_frame_is_cubic_paths_within_the_tolerance_of_the_curve() -> None:
    """SVG frames as Bézier paths (C commands), each within the tolerance of its stroke's
    curve both ways (the curve sampled 20 times finer than the tolerance)."""
    import re
    from pathlib import Path

    from inbetweener.backends.pen import Transform, stroke_polylines
    from inbetweener.backends.svg import frame_svg
    from inbetweener.scene import load_scene

    scene = load_scene(Path(__file__).parent.parent / "examples" / "wave.json")
    frame = scene.frame(10)
    (layer,) = frame.layers
    assert not layer.compound and all(s.width > 0 for s in layer.styles)
    text = frame_svg(frame, size=(scene.width, scene.height), transform=Transform(),
                     background=scene.background, tolerance=0.2)  # fmt: skip
    paths = re.findall(r'<path d="([^"]*)"', text)
    fine = stroke_polylines(layer, tolerance=0.01)
    assert len(paths) == len(fine)
    for d, line in zip(paths, fine, strict=True):
        assert "C" in d and "L" not in d
        nums = [float(v) for v in re.findall(r"-?\d+(?:\.\d+)?", d)]
        xy = np.array(nums).reshape(-1, 2)
        ctrls = [xy[k : k + 4] for k in range(0, len(xy) - 1, 3)]
        curve = dense(ctrls)
        # 0.2 from the exact curve, the fine polyline 0.01 from it, coordinates to 0.001
        assert point_to_polyline(curve, line).max() <= 0.2 + 0.01 + 0.001
        assert point_to_polyline(line, curve).max() <= 0.2 + 0.01 + 0.001
        assert len(ctrls) < len(line) / 4  # pieces, not samples
