"""Smooth polylines through drawings (SPEC section 3)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from inbetweener import METHODS, Drawing, analog_curve, smooth
from inbetweener.core.tangents import drawn_segments

from catalogue import CATALOGUE
from helpers import drawings, hausdorff, point_to_polyline


def exact_curve(d: Drawing, method: str) -> np.ndarray:
    """A dense reference sampling of the exact curve (analog and quadratic methods)."""
    seg = drawn_segments(d)
    parts = []
    for z1, zq, z2 in zip(seg.p1, seg.q, seg.p2, strict=True):
        p1, q, p2 = (np.array([z.real, z.imag]) for z in (z1, zq, z2))
        if method == "analog":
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
    st.sampled_from(["analog", "quadratic"]),
    st.floats(1e-3, 1.0),
)
def test_polyline_is_within_tolerance_of_the_exact_curve(
    d: Drawing, method: str, tol: float
) -> None:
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
