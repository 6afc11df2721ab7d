"""The analog curve generator: closed form and circuit simulation (SPEC section 3)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from inbetweener import analog_curve, analog_weights, simulate_analog_circuit
from inbetweener.core.curves import analog_tail_parameter

point = st.tuples(st.floats(-100, 100, allow_nan=False), st.floats(-100, 100, allow_nan=False)).map(
    np.array
)


def test_closed_form_matches_the_papers_formula() -> None:
    p1, q, p2 = np.array([1.0, 2.0]), np.array([4.0, 7.0]), np.array([9.0, 3.0])
    t = np.linspace(0, 12, 50)
    x = p2[0] + ((p1[0] - p2[0]) * (1 + t) + (q[0] - p2[0]) * (t**2 / 2 + t**3 / 6)) * np.exp(-t)
    y = p2[1] + ((p1[1] - p2[1]) * (1 + t) + (q[1] - p2[1]) * (t**2 / 2 + t**3 / 6)) * np.exp(-t)
    np.testing.assert_allclose(analog_curve(p1, q, p2, t), np.c_[x, y], atol=1e-12)


def test_weights_are_convex() -> None:
    t = np.linspace(0, 60, 2001)
    a, b, c = analog_weights(t)
    assert (a >= 0).all() and (b >= 0).all() and (c >= 0).all()
    np.testing.assert_allclose(a + b + c, 1.0, atol=1e-15)


@given(point, point, point)
def test_curve_starts_on_p1_and_tends_to_p2(p1: np.ndarray, q: np.ndarray, p2: np.ndarray) -> None:
    out = analog_curve(p1, q, p2, [0.0, 80.0])
    np.testing.assert_array_equal(out[0], p1)
    np.testing.assert_allclose(out[1], p2, atol=1e-9 * (1 + np.abs([p1, q, p2]).max()))


@given(point, point, point, st.lists(st.floats(0, 50), min_size=1, max_size=20))
def test_curve_stays_inside_the_triangle(
    p1: np.ndarray, q: np.ndarray, p2: np.ndarray, ts: list[float]
) -> None:
    pts = analog_curve(p1, q, p2, ts)
    # Barycentric coordinates with respect to P1 Q P2 are the (non-negative) weights.
    e1, e2 = p1 - p2, q - p2
    det = e1[0] * e2[1] - e1[1] * e2[0]
    if abs(det) < 1e-6 * (1 + np.abs([p1, q, p2]).max()) ** 2:
        return  # a flat triangle: "inside" is the segment, covered by the weights test
    rel = pts - p2
    a = (rel[:, 0] * e2[1] - rel[:, 1] * e2[0]) / det
    b = (e1[0] * rel[:, 1] - e1[1] * rel[:, 0]) / det
    eps = 1e-9 * (1 + np.abs([p1, q, p2]).max()) ** 2 / abs(det)
    assert (a >= -eps).all() and (b >= -eps).all() and (a + b <= 1 + eps).all()


@given(point, point, point)
def test_tangents_at_the_ends_follow_the_control_triangle(
    p1: np.ndarray, q: np.ndarray, p2: np.ndarray
) -> None:
    size = np.abs([p1 - q, p2 - q]).max()
    if np.hypot(*(q - p1)) < 1e-2 * size or np.hypot(*(p2 - q)) < 1e-2 * size or size < 1e-6:
        return
    start = analog_curve(p1, q, p2, [1e-5])[0] - p1
    # Near t = 0 the response is P1 + (t²/2)(Q − P1) + O(t³): it leaves along P1 -> Q.
    cos_start = start @ (q - p1) / (np.hypot(*start) * np.hypot(*(q - p1)))
    assert cos_start > 1 - 1e-6
    # Far along, B(t) − P2 ≈ b(t)(Q − P2) dominates: it arrives along Q -> P2. (P2 is moved
    # to the origin so that the tiny remaining distance is not lost to cancellation.)
    end = analog_curve(p1 - p2, q - p2, (0.0, 0.0), [400.0])[0]
    cos_end = end @ (q - p2) / (np.hypot(*end) * np.hypot(*(q - p2)))
    assert cos_end > 1 - 1e-4


@pytest.mark.parametrize(
    ("p1", "q", "p2"),
    [((0, 0), (1, 2), (3, 0)), ((5, -1), (5, 8), (-4, 2)), ((0, 0), (1, 0), (2, 0))],
)
def test_circuit_simulation_agrees_with_the_closed_form(
    p1: tuple[float, float], q: tuple[float, float], p2: tuple[float, float]
) -> None:
    t = np.linspace(0, 25, 101)
    sim = simulate_analog_circuit(p1, q, p2, t, step=1e-2)
    exact = analog_curve(p1, q, p2, t)
    size = np.abs(np.array([p1, q, p2]) - np.array(p2)).max()
    assert np.abs(sim - exact).max() <= 1e-6 * size


def test_circuit_rejects_negative_time() -> None:
    with pytest.raises(ValueError, match="t ≥ 0"):
        simulate_analog_circuit((0, 0), (1, 1), (2, 0), [-1.0])


@given(st.floats(1e-15, 0.5))
def test_tail_parameter_solves_the_remaining_distance(ratio: float) -> None:
    t = analog_tail_parameter(ratio)
    a, b, _ = analog_weights(t)
    assert float(a + b) == pytest.approx(ratio, rel=1e-6)
