"""Smooth polylines through drawings (SPEC section 3)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from inbetweener import METHODS, Drawing, analog_curve, smooth
from inbetweener.core.joints import HAIRPIN_SUM, shared_tangent_triangles, shared_triangles
from inbetweener.core.tangents import drawn_segments

from catalogue import CATALOGUE
from helpers import drawings, hausdorff, point_to_polyline


def exact_curve(d: Drawing, method: str) -> np.ndarray:
    """A dense reference sampling of the exact curve (analog, analog_smooth, quadratic)."""
    tri = shared_tangent_triangles(d) if method == "analog_smooth" else drawn_segments(d)
    parts = []
    for z1, zq, z2 in zip(tri.p1, tri.q, tri.p2, strict=True):
        p1, q, p2 = (np.array([z.real, z.imag]) for z in (z1, zq, z2))
        if method in ("analog", "analog_smooth"):
            # Dense where the response moves fast (small t), reaching far into its tail.
            parts.append(analog_curve(p1, q, p2, 60.0 * np.linspace(0, 1, 6000) ** 2))
        else:
            s = np.linspace(0, 1, 2000)[:, None]
            parts.append((1 - s) ** 2 * p1 + 2 * s * (1 - s) * q + s * s * p2)
    return np.concatenate(parts)


@given(drawings(), st.sampled_from(METHODS))
def test_every_curve_passes_through_every_point(d: Drawing, method: str) -> None:
    lines = smooth(d, method=method, tolerance=0.05)  # type: ignore[arg-type]
    assert len(lines) == len(d.strokes)
    for stroke, line, closed in zip(d.strokes, lines, d.closed, strict=True):
        pts = d.points[list(stroke)]
        np.testing.assert_array_equal(line[0], pts[0])
        np.testing.assert_array_equal(line[-1], pts[0] if closed else pts[-1])
        # Every point appears, exactly, in order along the polyline (a point drawn twice
        # appears twice: each is looked for after the one before).
        at = 0
        for p in pts:
            found = np.flatnonzero((line[at:] == p).all(axis=1))
            assert len(found), f"point {p} is not on the polyline after sample {at}"
            at += int(found[0])


@given(
    drawings(max_strokes=2, max_points=5),
    st.sampled_from(["analog", "analog_smooth", "quadratic"]),
    st.floats(1e-3, 1.0),
)
def test_polyline_is_within_tolerance_of_the_exact_curve(
    d: Drawing, method: str, tol: float
) -> None:
    if method == "analog_smooth":
        # A segment in the band between one triangle and two is a blend of both curves
        # (tests/test_line.py); the exact curve here is the two triangles'.
        w = shared_triangles(d).weight
        assume(not np.any((w > 0) & (w < 1)))
    line = np.concatenate(smooth(d, method=method, tolerance=tol))  # type: ignore[arg-type]
    ref = exact_curve(d, method)
    assert point_to_polyline(ref, line).max() <= tol
    assert point_to_polyline(line, ref).max() <= tol * 1.01 + 1e-9


def test_sampling_is_dense_where_it_bends_and_sparse_where_straight() -> None:
    gentle = Drawing.from_rows([(0, 0, "start"), (5, 0.2, "smooth"), (10, 0, "end")])
    sharp = Drawing.from_rows([(0, 0, "start"), (5, 4, "smooth"), (10, 0, "end")])
    for method in METHODS:
        n_gentle = len(smooth(gentle, method=method, tolerance=0.01)[0])
        n_sharp = len(smooth(sharp, method=method, tolerance=0.01)[0])
        assert n_sharp > 2 * n_gentle, method
    # Within one drawing: a bent segment gets more samples per unit length than a flat one.
    mixed = Drawing.from_rows(
        [(0, 0, "start"), (10, 0.1, "corner"), (15, 4, "smooth"), (20, 0, "end")]
    )
    line = smooth(mixed, method="analog", tolerance=0.01)[0]
    k = int(np.flatnonzero((line == mixed.points[1]).all(axis=1))[0])
    flat_density = k / 10.0
    bent_density = (len(line) - k) / float(np.hypot(*np.diff(line[k:], axis=0).T).sum())
    assert bent_density > 3 * flat_density


def test_straight_segments_between_corners_stay_straight() -> None:
    d = Drawing.from_rows([(0, 0, "start"), (1, 3, "corner"), (4, 3, "corner"), (5, 0, "end")])
    for method in METHODS:
        line = smooth(d, method=method, tolerance=1e-4)[0]
        np.testing.assert_array_equal(line, d.points)


def test_tolerance_controls_the_density() -> None:
    d = CATALOGUE["circle_closed"]
    counts = [len(smooth(d, tolerance=tol)[0]) for tol in (1e-2, 1e-3, 1e-4)]
    assert counts[0] < counts[1] < counts[2]
    # Chord error ~ h², so ten times finer needs about sqrt(10) times more samples.
    assert 2 < counts[2] / counts[1] < 5


@pytest.mark.parametrize("method", ["analog", "quadratic"])
def test_segments_leave_along_p1_q_and_arrive_along_q_p2(method: str) -> None:
    d = Drawing.from_rows([(0, 0, "start"), (4, 6, "smooth"), (10, 0, "end")])
    seg = drawn_segments(d)
    line = smooth(d, method=method, tolerance=1e-6)[0]  # type: ignore[arg-type]
    for i in range(2):
        p1, q, p2 = (np.array([z.real, z.imag]) for z in (seg.p1[i], seg.q[i], seg.p2[i]))
        k1 = int(np.flatnonzero((line == p1).all(axis=1))[0])
        k2 = int(np.flatnonzero((line == p2).all(axis=1))[0])
        first, last = line[k1 + 1] - p1, p2 - line[k2 - 1]

        def angle(u: np.ndarray, v: np.ndarray) -> float:
            return math.acos(min(1.0, float(u @ v / (np.hypot(*u) * np.hypot(*v)))))

        assert angle(first, q - p1) < 0.02
        assert angle(last, p2 - q) < 0.02


@pytest.mark.parametrize("method", ["cubic", "catmull_rom"])
def test_modern_methods_are_tangent_continuous_at_smooth_points(method: str) -> None:
    d = CATALOGUE["circle_open"]
    line = smooth(d, method=method, tolerance=1e-7)[0]  # type: ignore[arg-type]
    for p in d.points[1:-1]:
        k = int(np.flatnonzero((line == p).all(axis=1))[0])
        u, v = line[k] - line[k - 1], line[k + 1] - line[k]
        cos = u @ v / (np.hypot(*u) * np.hypot(*v))
        assert cos > 1 - 1e-4
    # The paper's own method bends a little at each point (its tangents differ before/after).
    line = smooth(d, method="analog", tolerance=1e-7)[0]
    k = int(np.flatnonzero((line == d.points[3]).all(axis=1))[0])
    u, v = line[k] - line[k - 1], line[k + 1] - line[k]
    assert u @ v / (np.hypot(*u) * np.hypot(*v)) < 1 - 1e-6


angles = st.floats(min_value=-math.pi, max_value=math.pi)


@given(
    drawings(max_strokes=2, max_points=5),
    st.sampled_from(METHODS),
    angles,
    st.floats(0.1, 10.0),
    st.floats(-50, 50),
    st.floats(-50, 50),
)
def test_smoothing_commutes_with_similarities(
    d: Drawing, method: str, angle: float, k: float, dx: float, dy: float
) -> None:
    tol = 0.05
    rot = k * np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    moved = Drawing.from_arrays(d.points @ rot.T + [dx, dy], d.kinds, closed=d.closed)
    a = smooth(moved, method=method, tolerance=tol * k)  # type: ignore[arg-type]
    b = [line @ rot.T + [dx, dy] for line in smooth(d, method=method, tolerance=tol)]  # type: ignore[arg-type]
    for la, lb in zip(a, b, strict=True):
        # Both are within tol·k of the same exact curve.
        assert hausdorff(la, lb) <= 2 * tol * k + 1e-9 * (1 + np.abs(lb).max())


@pytest.mark.parametrize("name", sorted(CATALOGUE))
@pytest.mark.parametrize("method", METHODS)
def test_degenerate_catalogue_smooths_cleanly(name: str, method: str) -> None:
    d = CATALOGUE[name]
    size = float(np.ptp(d.points, axis=0).max())
    lines = smooth(d, method=method, tolerance=max(size, 1e-300) * 1e-3)  # type: ignore[arg-type]
    assert len(lines) == len(d.strokes)
    for line in lines:
        assert np.isfinite(line).all()
        assert len(line) >= 2


def test_bad_options_are_clear_errors() -> None:
    d = CATALOGUE["two_points"]
    with pytest.raises(ValueError, match="method: unknown method 'bezier'"):
        smooth(d, method="bezier")  # type: ignore[arg-type]
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="tolerance: must be a positive number"):
            smooth(d, tolerance=bad)


def _unit(z: complex) -> complex:
    return z / abs(z) if z != 0 else 0j


def joint_turns(d: Drawing) -> list[float]:
    """The turn (radians) of the analog_smooth curve at every smooth joint and at every joint
    inside a split segment, from its control triangles: the analog response leaves P1 along
    P1 -> Q and arrives at P2 along Q -> P2 (SPEC section 3), so the turn at a joint is the
    angle from the arriving triangle's Q -> P2 to the leaving triangle's P1 -> Q. Skipped:
    corners and stroke ends, hairpins (the paper's two tangents there cancel) and repeated
    points (no direction on one side)."""
    seg = drawn_segments(d)
    tri = shared_tangent_triangles(d)
    # Map the triangles back onto the segments: one each, or two for a split segment.
    rows: list[list[int]] = []
    k = 0
    for i in range(len(seg.p1)):
        assert tri.p1[k] == seg.p1[i]
        if tri.p2[k] == seg.p2[i]:
            rows.append([k])
            k += 1
        else:
            assert tri.p2[k + 1] == seg.p2[i] and tri.p1[k + 1] == tri.p2[k]
            rows.append([k, k + 1])
            k += 2
    assert k == len(tri.p1)
    arrive = [_unit(tri.p2[r] - tri.q[r]) for r in range(k)]
    leave = [_unit(tri.q[r] - tri.p1[r]) for r in range(k)]
    turns: list[float] = []
    firsts = [0, *(np.flatnonzero(seg.last_in_stroke)[:-1] + 1)]
    for i, r in enumerate(rows):
        if len(r) == 2 and arrive[r[0]] != 0 and leave[r[1]] != 0:
            turns.append(abs(float(np.angle(leave[r[1]] / arrive[r[0]]))))
        if seg.last_in_stroke[i]:
            if not seg.fwd_ok[i]:
                continue  # an open stroke's end
            nxt = max(f for f in firsts if f <= i)  # a closed stroke wraps to its start
        else:
            nxt = i + 1
        if not seg.fwd_ok[i]:
            continue  # a corner
        u = _unit(seg.p2[i] - seg.q[i]) + _unit(seg.q[nxt] - seg.p1[nxt])
        a, b = arrive[r[-1]], leave[rows[nxt][0]]
        if abs(u) < HAIRPIN_SUM or a == 0 or b == 0:
            continue  # a hairpin: the shared direction fades out there (joints.HAIRPIN_SUM)
        turns.append(abs(float(np.angle(b / a))))
    return turns


@given(drawings())
def test_analog_smooth_does_not_turn_at_smooth_joints(d: Drawing) -> None:
    turns = joint_turns(d)
    assert max(turns, default=0.0) < 1e-6


def polyline_turns(d: Drawing, method: str, tol: float) -> list[float]:
    """The turn (degrees) at each smooth point of a one-stroke closed drawing, read off the
    polylines: the direction leaving each point, on the stroke and on the stroke drawn
    backwards (the analog response converges fast where it leaves a point, slowly where it
    arrives; a stroke and its reverse have the same tangent lines at the points)."""
    back = Drawing.from_rows(
        [(x, y, {"start": "end", "end": "start"}.get(k, k)) for x, y, k in d.rows()[::-1]],
        closed=[0],
    )
    fwd_line = smooth(d, method=method, tolerance=tol)[0]  # type: ignore[arg-type]
    back_line = smooth(back, method=method, tolerance=tol)[0]  # type: ignore[arg-type]

    def leaving(line: np.ndarray, p: np.ndarray) -> complex:
        k = int(np.flatnonzero((line == p).all(axis=1))[0])
        return _unit(complex(*(line[k + 1] - line[k])))

    return [
        abs(math.degrees(np.angle(leaving(fwd_line, p) / -leaving(back_line, p)))) for p in d.points
    ]


def test_a_regular_octagon_read_smooth_turns_nowhere() -> None:
    d = CATALOGUE["circle_closed"]
    assert max(polyline_turns(d, "analog_smooth", 1e-9)) < 1.0
    assert max(joint_turns(d)) < 1e-12
    # The paper's rule turns by about 6° at every point of it (issue 12).
    assert min(polyline_turns(d, "analog", 1e-9)) > 5.5
    # The shared tangents of a regular polygon are the circle's: Q sits where the exact
    # circle tangents meet, 1/cos(22.5°) from the centre.
    tri = shared_tangent_triangles(d)
    np.testing.assert_allclose(np.abs(tri.q), 1 / math.cos(math.radians(22.5)), rtol=1e-12)


def test_analog_smooth_is_analog_where_the_papers_tangents_agree() -> None:
    """Three points: both segments use the one parabola, whose tangent at the middle is
    shared already; the paper's curve has no kink there and is kept."""
    d = Drawing.from_rows([(0, 0, "start"), (3, 2, "smooth"), (7, 1, "end")])
    a = smooth(d, method="analog", tolerance=1e-3)[0]
    b = smooth(d, method="analog_smooth", tolerance=1e-3)[0]
    assert a.shape == b.shape
    np.testing.assert_allclose(a, b, atol=1e-12)


def test_an_s_shaped_segment_is_drawn_as_two_triangles() -> None:
    """Tangents to the same side of the chord at both ends (an inflection between two
    smooth points) cannot share one Q: the segment is split, smoothly."""
    d = Drawing.from_rows([(0, 0, "start"), (2, 2, "smooth"), (6, -2, "smooth"), (8, 0, "end")])
    shared = shared_triangles(d)
    assert shared.weight[1] == 0.0  # the S: two triangles, no blend with one
    assert list(shared.segment).count(1) == 2
    assert max(joint_turns(d)) < 1e-12
    line = smooth(d, method="analog_smooth", tolerance=1e-4)[0]
    # The curve stays between the drawing's extremes (no loop, no spike).
    assert np.abs(line[:, 1]).max() < 2.5


@pytest.mark.parametrize(
    "name",
    [n for n in CATALOGUE if n.startswith(("nearly", "project"))]
    + ["hairpin", "collinear_backtrack"],
)
@pytest.mark.parametrize("method", METHODS)
def test_degenerate_points_draw_no_spike(name: str, method: str) -> None:
    """Nearly collinear or doubled-back points and hairpins: every sample stays within the
    drawing's bounding box grown by its size (the paper's meets are up to 125 sizes away)."""
    d = CATALOGUE[name]
    lo, hi = d.points.min(axis=0), d.points.max(axis=0)
    size = float((hi - lo).max())
    pts = np.concatenate(smooth(d, method=method, tolerance=1e-3 * size))  # type: ignore[arg-type]
    outside = np.maximum(np.maximum(lo - pts, pts - hi), 0.0).max()
    assert outside <= size


def test_curves_at_the_float_range_end_and_runaway_tolerances() -> None:
    """Coordinates near 1e308 smooth as they do at any scale (issue 13); a tolerance that
    would take more samples than fit is refused, saying how many."""
    from inbetweener.errors import OptionError

    d = Drawing.from_rows(
        [(0, 0, "start"), (40, 30, "smooth"), (90, 20, "corner"), (120, 60, "end")]
    )
    small = smooth(d, tolerance=0.05)
    for k in (2.0**900, 2.0**1000):
        big = smooth(d.with_points(d.points * k), tolerance=0.05 * k)
        assert [len(b) for b in big] == [len(s) for s in small]
        for b, s in zip(big, small, strict=True):
            np.testing.assert_allclose(b / k, s, rtol=1e-12, atol=1e-12)
    with pytest.raises(OptionError, match=r"would take [\d,]+ samples"):
        smooth(Drawing.from_rows([(0, 0, "start"), (500, 900, "smooth"), (1000, 0, "end")]),
               tolerance=1e-12)  # fmt: skip
    with pytest.raises(OptionError, match="tolerance: must be a positive number"):
        smooth(d, tolerance=float("nan"))


def _along_one(z: np.ndarray, m: int) -> np.ndarray:
    """The per-polyline resampling that the band blend did in a loop (issue 23)."""
    s = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(z)))])
    if s[-1] <= 0:
        return np.full(m, z[0])
    u = np.linspace(0.0, s[-1], m)
    out: np.ndarray = np.interp(u, s, z.real) + 1j * np.interp(u, s, z.imag)
    return out


@given(
    st.lists(
        st.tuples(
            st.lists(st.tuples(st.integers(-4, 4), st.floats(-1e3, 1e3)), min_size=1, max_size=12),
            st.integers(0, 6),
        ),
        min_size=1,
        max_size=8,
    )
)
def test_resampling_all_polylines_at_once_is_each_one_exactly(
    polylines: list[tuple[list[tuple[int, float]], int]],
) -> None:
    """Repeated points (zero steps), one-point polylines and as many outputs as points or
    more (as the blend asks): the batched ``_along`` gives each polyline's numbers bit for bit."""
    from inbetweener.core.bands import _along

    zs = [np.array([complex(x, y) for x, y in pts]) for pts, _ in polylines]
    m = np.array(
        [max(len(z) + extra - 3, len(z), 1) for z, (_, extra) in zip(zs, polylines, strict=True)]
    )
    got = _along(np.concatenate(zs), np.array([len(z) for z in zs]), m)
    want = np.concatenate([_along_one(z, int(k)) for z, k in zip(zs, m, strict=True)])
    assert got.tobytes() == want.tobytes()


@given(
    st.lists(drawings(max_strokes=3, max_points=7), min_size=1, max_size=5),
    st.lists(st.sampled_from(METHODS), min_size=1, max_size=3),
    st.floats(1e-3, 1.0),
)
def test_layers_smoothed_together_are_the_layers_smoothed_alone(
    ds: list[Drawing], methods: list[str], tol: float
) -> None:
    """The renderer's one smoothing for many layers (backends.pen.layers_polylines) gives
    each stroke the samples its own layer's smoothing gives, but for rounding."""
    from inbetweener.backends.pen import layers_polylines, stroke_polylines
    from inbetweener.frame import Layer
    from inbetweener.style import Style

    k = 0
    layers = []
    for d in ds:
        styles = []
        for _ in d.strokes:
            styles.append(Style(curve=methods[k % len(methods)]))  # type: ignore[arg-type]
            k += 1
        layers.append(Layer(d, tuple(styles)))
    together = layers_polylines(layers, tolerance=tol)
    for layer, got in zip(layers, together, strict=True):
        own = stroke_polylines(layer, tolerance=tol)
        assert len(got) == len(own)
        scale = max(1.0, float(np.abs(layer.drawing.points).max()))
        for a, b in zip(got, own, strict=True):
            assert a.shape == b.shape
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-9 * scale)


@given(
    st.lists(drawings(max_strokes=1, max_points=7), min_size=1, max_size=6),
    st.lists(st.sampled_from(METHODS), min_size=1, max_size=3),
    st.floats(1e-3, 1.0),
)
def test_motion_paths_made_together_are_the_paths_made_alone(
    ds: list[Drawing], methods: list[str], tol: float
) -> None:
    """A scene's motion paths smoothed in one go (core.paths.motion_paths) run where each
    path smoothed alone runs, but for rounding, so every frame's position is the same."""
    from inbetweener.core.paths import MotionPath, motion_paths

    chosen = [methods[k % len(methods)] for k in range(len(ds))]
    together = motion_paths(ds, methods=chosen, tolerance=tol)  # type: ignore[arg-type]
    for d, method, path in zip(ds, chosen, together, strict=True):
        alone = MotionPath(d, method=method, tolerance=tol)  # type: ignore[arg-type]
        scale = max(1.0, float(np.abs(d.points).max()))
        assert path.line.shape == alone.line.shape
        np.testing.assert_allclose(path.line, alone.line, rtol=0, atol=1e-9 * scale)
        np.testing.assert_allclose(path.length, alone.length, rtol=1e-12, atol=1e-9 * scale)
