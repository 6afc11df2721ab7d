"""Type I and Type II inbetweens, several parts, nesting, correspondence (SPEC section 4)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from inbetweener import (
    Drawing,
    DrawingError,
    MotionPath,
    Part,
    align,
    inbetween,
    smooth,
    type1,
    type2,
)

from helpers import drawings


def straight(a: np.ndarray, b: np.ndarray, frames: int) -> np.ndarray:
    u = np.linspace(0, 1, frames)[:, None]
    return np.asarray((1 - u) * a + u * b, dtype=np.float64)


def arc(center: complex, a: complex, b_angle: float, frames: int) -> np.ndarray:
    """Positions of point a turning about ``center`` by ``b_angle`` radians."""
    z = center + (a - center) * np.exp(1j * np.linspace(0, b_angle, frames))
    return np.asarray(np.c_[z.real, z.imag], dtype=np.float64)


def moved(d: Drawing, rot: float, k: float, shift: tuple[float, float]) -> Drawing:
    c, s = math.cos(rot), math.sin(rot)
    m = k * np.array([[c, -s], [s, c]])
    return d.with_points(d.points @ m.T + shift)


def ring(n: int, r: float = 50.0, cx: float = 0.0, cy: float = 0.0) -> Drawing:
    rows = []
    for i in range(n):
        a = 2 * math.pi * i / n
        kind = "start" if i == 0 else "end" if i == n - 1 else "smooth"
        rows.append(
            (cx + r * math.cos(a) * (1 + 0.3 * math.cos(3 * a)), cy + r * math.sin(a), kind)
        )
    return Drawing.from_rows(rows, closed=[0])


def far_apart(d: Drawing) -> tuple[int, int]:
    p = d.points
    dist = np.hypot(*(p[:, None, :] - p[None, :, :]).transpose(2, 0, 1))
    i, j = np.unravel_index(int(np.argmax(dist)), dist.shape)
    return int(i), int(j)


frames_st = st.integers(2, 12)


@given(drawings(), st.floats(-3, 3), st.floats(0.3, 3), st.floats(-50, 50), frames_st)
def test_type1_endpoint_frames_are_the_keys(
    d: Drawing, rot: float, k: float, dx: float, m1: int
) -> None:
    tip, base = far_apart(d)
    assume(np.hypot(*(d.points[tip] - d.points[base])) > 1e-2)
    e = moved(d, rot, k, (dx, -dx))
    tp = straight(d.points[tip], e.points[tip], m1)
    bp = straight(d.points[base], e.points[base], m1)
    frames = type1(d, e, tip=tip, base=base, tip_path=tp, base_path=bp)
    assert len(frames) == m1
    scale = 1 + np.abs(d.points).max() * 3 + 50
    np.testing.assert_allclose(frames[0].points, d.points, atol=1e-9 * scale)
    np.testing.assert_allclose(frames[-1].points, e.points, atol=1e-9 * scale)
    assert frames[m1 // 2].same_structure(d)  # kinds travel with the points


@given(drawings(), st.floats(-3, 3), st.floats(0.2, 4), st.floats(-50, 50), frames_st)
def test_type2_keeps_every_distance_ratio(
    d: Drawing, rot: float, k: float, dx: float, m1: int
) -> None:
    assume(len(d) >= 3)
    start = np.array([0.0, 0.0])
    tip_path = arc(0j, 10 + 0j, rot, m1) * np.linspace(1, k, m1)[:, None] + [dx, 0]
    base_path = np.tile(start, (m1, 1)) + [dx, 0]
    frames = type2(d, tip=(10.0, 0.0), base=(0.0, 0.0), tip_path=tip_path, base_path=base_path)
    p0 = d.points
    d0 = np.hypot(*(p0[:, None] - p0[None]).transpose(2, 0, 1))
    assume(d0.max() > 1e-3)
    for f in frames:
        dj = np.hypot(*(f.points[:, None] - f.points[None]).transpose(2, 0, 1))
        ratio = dj[d0 > 1e-6 * d0.max()] / d0[d0 > 1e-6 * d0.max()]
        np.testing.assert_allclose(ratio, ratio[0], rtol=1e-7)


@given(drawings(), frames_st, st.floats(-50, 50), st.floats(-50, 50))
def test_type1_of_a_drawing_with_itself_on_straight_paths_is_type2(
    d: Drawing, m1: int, dx: float, dy: float
) -> None:
    tip, base = far_apart(d)
    assume(np.hypot(*(d.points[tip] - d.points[base])) > 1e-2)
    tp = straight(d.points[tip], d.points[tip] + [dx, dy], m1)
    bp = straight(d.points[base], d.points[base] + [dy, dx], m1)
    a = type1(d, d, tip=tip, base=base, tip_path=tp, base_path=bp)
    b = type2(d, tip=tip, base=base, tip_path=tp, base_path=bp)
    scale = 1 + np.abs(d.points).max() + 100
    np.testing.assert_allclose(a.points, b.points, atol=1e-9 * scale)


@given(drawings(), st.floats(-3, 3), st.floats(0.3, 3), st.floats(-20, 20), frames_st)
def test_type1_commutes_with_a_similarity_of_keys_and_paths(
    d: Drawing, rot: float, k: float, dx: float, m1: int
) -> None:
    tip, base = far_apart(d)
    assume(np.hypot(*(d.points[tip] - d.points[base])) > 1e-2)
    e = moved(d, 0.7, 1.3, (30, 5))
    tp = arc(0j, complex(*d.points[tip]), 0.5, m1)
    tp[-1] = e.points[tip]
    bp = straight(d.points[base], e.points[base], m1)
    frames = type1(d, e, tip=tip, base=base, tip_path=tp, base_path=bp)
    c, s = math.cos(rot), math.sin(rot)
    mat = k * np.array([[c, -s], [s, c]])

    def t(p: np.ndarray) -> np.ndarray:
        return p @ mat.T + [dx, 2 * dx]

    frames_t = type1(
        d.with_points(t(d.points)),
        e.with_points(t(e.points)),
        tip=tip,
        base=base,
        tip_path=t(tp),
        base_path=t(bp),
    )
    scale = (1 + np.abs(frames.points).max()) * (k + 1) + 50
    np.testing.assert_allclose(
        frames_t.points,
        t(frames.points.reshape(-1, 2)).reshape(frames.points.shape),
        atol=1e-8 * scale,
    )


def polygon_area(p: np.ndarray) -> float:
    x, y = p[:, 0], p[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def test_rotation_without_shrinking_and_linear_collapse() -> None:
    """A key and its copy turned 180°: Type I along arcs keeps size; the plain blend collapses."""
    d = ring(12, r=50.0, cx=100.0, cy=0.0)
    e = moved(d, math.pi, 1.0, (0.0, 0.0))  # about the origin
    tip, base = 0, 6
    m1 = 25
    tp = arc(0j, complex(*d.points[tip]), math.pi, m1)
    bp = arc(0j, complex(*d.points[base]), math.pi, m1)
    sim = type1(d, e, tip=tip, base=base, tip_path=tp, base_path=bp)
    lin = type1(d, e, tip=tip, base=base, tip_path=tp, base_path=bp, method="linear")
    key_line = smooth(d, tolerance=0.01)[0]
    mid_line = smooth(sim[m1 // 2], tolerance=0.01)[0]

    def length(p: np.ndarray) -> float:
        return float(np.hypot(*np.diff(p, axis=0).T).sum())

    assert abs(length(mid_line) / length(key_line) - 1) < 0.01
    assert abs(polygon_area(mid_line) / polygon_area(key_line) - 1) < 0.01
    lin_mid = smooth(lin[m1 // 2], tolerance=0.01)[0]
    assert polygon_area(lin_mid) < 0.05 * polygon_area(key_line)


def body_and_arm() -> tuple[Drawing, Drawing]:
    body = [(0, 0, "start"), (20, 0, "smooth"), (20, 40, "smooth"), (0, 40, "end")]
    arm_a = [(20, 10, "start"), (35, 12, "smooth"), (50, 15, "end")]
    arm_b = [(20, 10, "start"), (30, -2, "smooth"), (38, -14, "end")]
    a = Drawing.from_rows(body + arm_a, closed=[0])
    b = Drawing.from_rows(body + arm_b, closed=[0])
    return a, b


def test_parts_sharing_a_representative_point_stay_connected() -> None:
    # A chain of two segments: part 0 is points 0-2, part 1 is points 2-4; point 2 is shared.
    a = Drawing.from_rows(
        [(0, 0, "start"), (5, 0, "smooth"), (10, 0, "smooth"), (15, 0, "smooth"), (20, 0, "end")]
    )
    b = a.with_points(a.points + [0, 10])
    m1 = 9
    joint = arc(10 + 10j, 10 + 0j, 1.0, m1)
    joint[-1] = b.points[2]
    p0 = straight(a.points[0], b.points[0], m1)
    p4 = arc(20 + 10j, 20 + 0j, -1.0, m1)
    p4[-1] = b.points[4]
    parts = [
        Part(0, 2, tip=2, base=0, tip_path=joint, base_path=p0),
        Part(2, 4, tip=4, base=2, tip_path=p4, base_path=joint),
    ]
    frames = inbetween(a, b, parts=parts)
    np.testing.assert_allclose(frames.points[:, 2], joint, atol=1e-12)
    # Each part alone would put its side of the joint in the same place.
    alone0 = inbetween(a, b, parts=parts[:1]).points[:, 2]
    alone1 = inbetween(a, b, parts=parts[1:]).points[:, 2]
    np.testing.assert_allclose(alone0, alone1, atol=1e-12)
    bad = [parts[0], Part(2, 4, tip=4, base=2, tip_path=p4, base_path=joint + 1.0)]
    with pytest.raises(
        DrawingError,
        match="point 2 is a representative point of part 0 and part 1 but follows a different path",
    ):
        inbetween(a, b, parts=bad)
    overlap = [parts[0], Part(1, 4, tip=4, base=2, tip_path=p4, base_path=joint)]
    with pytest.raises(DrawingError, match="overlap at point 1"):
        inbetween(a, b, parts=overlap)


def test_points_in_no_part_blend_linearly_or_hold() -> None:
    a, b = body_and_arm()
    m1 = 5
    arm = Part(
        4,
        6,
        tip=6,
        base=4,
        tip_path=straight(a.points[6], b.points[6], m1),
        base_path=straight(a.points[4], b.points[4], m1),
    )
    f1 = inbetween(a, b, parts=[arm])
    np.testing.assert_allclose(f1.points[2, :4], a.points[:4])  # body is the same in both keys
    f2 = inbetween(a, None, parts=[arm])
    for f in f2:
        np.testing.assert_array_equal(f.points[:4], a.points[:4])


def test_nested_part_moves_relative_to_its_parent() -> None:
    a, b0 = body_and_arm()
    shift = np.array([100.0, 30.0])
    b = b0.with_points(b0.points + shift)  # the whole figure moves, and the arm lifts
    m1 = 11
    body = Part(
        0,
        6,
        tip=0,
        base=3,
        tip_path=straight(a.points[0], b.points[0], m1),
        base_path=straight(a.points[3], b.points[3], m1),
    )
    # The arm's paths are drawn relative to the body, as it stands in the first key.
    wrist = arc(complex(*a.points[4]), complex(*a.points[6]), -1.2, m1)
    wrist[-1] = b0.points[6]
    arm = Part(
        4, 6, tip=6, base=4, tip_path=wrist, base_path=np.tile(a.points[4], (m1, 1)), parent=0
    )
    frames = inbetween(a, b, parts=[body, arm])
    np.testing.assert_allclose(frames[0].points, a.points, atol=1e-9)
    np.testing.assert_allclose(frames[-1].points, b.points, atol=1e-9)
    # Mid-way the shoulder is carried by the body and the arm has turned about it.
    j = m1 // 2
    body_move = straight(np.zeros(2), shift, m1)[j]
    np.testing.assert_allclose(frames[j].points[4], a.points[4] + body_move, atol=1e-9)
    np.testing.assert_allclose(frames[j].points[6], wrist[j] + body_move, atol=1e-9)


def test_keys_that_do_not_correspond_are_refused_with_counts() -> None:
    a = Drawing.from_rows(
        [(0, 0, "start"), (1, 1, "smooth"), (2, 0, "end"), (0, 5, "start"), (2, 5, "end")]
    )
    b = Drawing.from_rows(
        [
            (0, 0, "start"),
            (1, 1, "smooth"),
            (2, 0, "end"),
            (0, 5, "start"),
            (1, 6, "smooth"),
            (2, 5, "end"),
        ]
    )
    with pytest.raises(
        DrawingError,
        match=r"first has 5 points, the second 6; stroke 1 has 2 "
        r"points in one and 3 in the other.*align",
    ):
        type1(a, b, tip=0, base=2, tip_path=np.zeros((3, 2)) + [[0, 0]], base_path=np.ones((3, 2)))


def test_align_resamples_and_keeps_corners_ends_and_representative_points() -> None:
    a = Drawing.from_rows(
        [(0, 0, "start"), (10, 10, "smooth"), (20, 0, "corner"), (30, 10, "smooth"), (40, 0, "end")]
    )
    b = Drawing.from_rows(
        [
            (0, 0, "start"),
            (5, 6, "smooth"),
            (10, 8, "smooth"),
            (15, 6, "smooth"),
            (20, 0, "corner"),
            (40, 0, "end"),
        ]
    )
    al = align(a, b, keep=[])
    assert al.start.same_structure(al.end)
    assert len(al.start) == 7
    for old, new in enumerate(al.start_index):
        if new >= 0:
            np.testing.assert_array_equal(al.start.points[new], a.points[old])
    assert al.start_index[2] == al.end_index[4]  # the corners correspond
    assert al.start.kinds[al.start_index[2]].value == "corner"
    frames = type1(
        al.start,
        al.end,
        tip=int(al.start_index[4]),
        base=0,
        tip_path=straight(a.points[4], b.points[5], 4),
        base_path=straight(a.points[0], b.points[0], 4),
    )
    np.testing.assert_allclose(frames[-1].points, al.end.points, atol=1e-9)
    two_corners = Drawing.from_arrays(
        b.points, ["start", "smooth", "corner", "smooth", "corner", "end"]
    )
    with pytest.raises(DrawingError, match=r"stroke 0: it has 3 anchors .* and 4 in the second"):
        align(a, two_corners)


def test_coincident_tip_and_base_is_an_error_naming_the_points() -> None:
    a = Drawing.from_rows([(0, 0, "start"), (5, 5, "smooth"), (0, 0, "end")])
    with pytest.raises(
        DrawingError,
        match=r"tip point 2 and base point 0 coincide in the first "
        r"key \(both at \(0, 0\)\)",
    ):
        type1(a, a, tip=2, base=0, tip_path=np.zeros((3, 2)) + [1, 0], base_path=np.zeros((3, 2)))
    b = Drawing.from_rows([(0, 0, "start"), (5, 5, "smooth"), (9, 0, "end")])
    tp = np.array([[9, 0], [7, 1], [4, 2], [2, 2], [1, 1]], dtype=float)
    bp = np.array([[0, 0], [2, 1], [4, 2], [5, 5], [6, 6]], dtype=float)
    with pytest.raises(DrawingError, match=r"frame 2: the tip and base paths meet at \(4, 2\)"):
        type1(b, b, tip=2, base=0, tip_path=tp, base_path=bp)
    with pytest.raises(DrawingError, match="frame 1: position must be finite"):
        type2(
            b,
            tip=2,
            base=0,
            tip_path=np.array([[0, 0], [np.nan, 1]]),
            base_path=np.array([[1, 1], [2, 2]]),
        )
    with pytest.raises(
        DrawingError,
        match=r"different frame counts \(part 0: tip_path has 3, part 0: base_path has 4\)",
    ):
        type2(b, tip=2, base=0, tip_path=np.ones((3, 2)), base_path=np.zeros((4, 2)))


def test_motion_paths_with_timing() -> None:
    from inbetweener import Ease, Linear, ReadPoints, SpacingChart, TimingError

    path = MotionPath(Drawing.from_rows([(0, 0, "start"), (50, 0, "smooth"), (100, 0, "end")]))
    lin = path.positions(5, Linear())
    np.testing.assert_allclose(lin[:, 0], [0, 25, 50, 75, 100], atol=1e-6)
    eased = path.positions(5, Ease("in_out", "cubic"))
    steps = np.diff(eased[:, 0])
    assert steps[0] < steps[1] and steps[-1] < steps[-2]  # slow in, slow out
    chart = path.positions(4, SpacingChart.of([0, 0.1, 0.5, 1]))
    np.testing.assert_allclose(chart[:, 0], [0, 10, 50, 100], atol=1e-6)
    read = path.positions(3, ReadPoints())
    np.testing.assert_array_equal(read, path.drawing.points)
    with pytest.raises(TimingError, match="path has 3 points but the motion has 5 frames"):
        path.positions(5, ReadPoints())
    with pytest.raises(TimingError, match="must start at 0 and end at 1"):
        SpacingChart.of([0.1, 0.5, 1])
    with pytest.raises(TimingError, match="spacing chart has 4 entries but the motion has 6"):
        path.positions(6, SpacingChart.of([0, 0.1, 0.5, 1]))
    back = path.positions(9, Ease("out", "back"))
    assert back[:, 0].max() > 100  # overshoots past the end, along the end tangent


def test_frames_are_a_lazy_sequence_over_one_array() -> None:
    a, b = body_and_arm()
    m1 = 6
    frames = type1(
        a,
        b,
        tip=6,
        base=0,
        tip_path=straight(a.points[6], b.points[6], m1),
        base_path=np.tile(a.points[0], (m1, 1)),
    )
    assert frames.points.shape == (m1, len(a), 2)
    assert isinstance(frames[2], Drawing)
    assert len(frames[1:4]) == 3
    assert [f.closed for f in frames] == [a.closed] * m1


# -- timing moves shapes and points together; nested parts stay joined (issue 9) -------------


def _body_and_arm(deform: float) -> tuple[Drawing, Drawing]:
    """A body (points 0-5) whose second key is deformed, and an arm (points 5-8) on it:
    point 5 (the shoulder) belongs to both."""
    rows_a = [(0, 0, "start"), (20, -5, "smooth"), (40, 0, "smooth"), (45, 20, "smooth"),
              (30, 40, "smooth"), (10, 40, "smooth"), (0, 60, "smooth"), (-10, 80, "smooth"),
              (-5, 100, "end")]  # fmt: skip
    a = Drawing.from_rows(rows_a)
    pts = a.points.copy()
    pts[:6] += deform * np.array([[0, 0], [3, 8], [-4, 6], [5, -7], [2, 9], [-6, 3]])
    pts[6:] += [[15, 5], [25, 0], [40, -10]]
    return a, a.with_points(pts)


@pytest.mark.parametrize("family", ["sine", "cubic", "back", "expo"])
def test_nested_part_stays_on_a_deforming_parent_under_easing(family: str) -> None:
    from inbetweener import Ease

    a, b = _body_and_arm(1.0)
    body_tip = MotionPath(
        Drawing.from_rows([(0, 0, "start"), (60, -30, "smooth"), (120, 0, "end")])
    )
    body_base = MotionPath(
        Drawing.from_rows([(10, 40, "start"), (70, 20, "smooth"), (130, 40, "end")])
    )
    wrist = MotionPath(
        Drawing.from_rows([(-5, 100, "start"), (20, 110, "smooth"), (35, 90, "end")])
    )
    ease = Ease("in_out", family)
    parts = [
        Part(0, 8, tip=0, base=5, tip_path=body_tip, base_path=body_base, timing=ease),
        Part(5, 8, tip=8, base=5, tip_path=wrist, base_path=None, timing=ease, parent=0),
    ]
    fr = inbetween(a, b, parts=parts, frames=17)
    body_only = inbetween(a, b, parts=parts[:1], frames=17)
    # The shoulder is where the body alone puts it, in every frame.
    np.testing.assert_allclose(fr.points[:, 5], body_only.points[:, 5], atol=1e-9)
    np.testing.assert_allclose(fr[0].points, a.points, atol=1e-9)


def test_a_drawn_shoulder_path_stays_shared_when_timings_agree() -> None:
    """With the parent's blend following its own timing, a straight shoulder path (the
    wave example's way) keeps the shoulder on the body under easing too."""
    from inbetweener import Ease

    a, b = _body_and_arm(0.0)
    b = b.with_points(np.r_[a.points[:6], b.points[6:]])  # the body keeps its shape
    shoulder = a.points[5]
    body_tip = MotionPath(
        Drawing.from_rows([(0, 0, "start"), (60, -30, "smooth"), (120, 0, "end")])
    )
    body_base = MotionPath(
        Drawing.from_rows([(10, 40, "start"), (70, 20, "smooth"), (130, 40, "end")])
    )
    still = MotionPath(Drawing.from_rows([(*shoulder, "start"), (*shoulder, "end")]))
    wrist = MotionPath(Drawing.from_rows([(-5, 100, "start"), (35, 90, "end")]))
    ease = Ease("in_out", "cubic")
    parts = [
        Part(0, 8, tip=0, base=5, tip_path=body_tip, base_path=body_base, timing=ease),
        Part(5, 8, tip=8, base=5, tip_path=wrist, base_path=still, timing=ease, parent=0),
    ]
    fr = inbetween(a, b, parts=parts, frames=13)
    np.testing.assert_allclose(fr.points[:, 5], body_base.positions(13, ease), atol=1e-9)


def test_three_levels_of_nesting_compose_every_parent() -> None:
    """A hand on an arm on a body: the hand follows both."""
    rows = [(float(x), 0.0, "smooth") for x in range(0, 70, 10)]
    rows[0] = (0.0, 0.0, "start")
    rows[-1] = (60.0, 0.0, "end")
    a = Drawing.from_rows(rows)

    def fixed(p: tuple[float, float]) -> np.ndarray:
        return np.repeat([p], 9, axis=0)

    turn = arc(0j, 60 + 0j, math.pi / 2, 9)  # the body turns a quarter about point 0
    parts = [
        Part(0, 6, tip=6, base=0, tip_path=turn, base_path=fixed((0, 0))),
        Part(2, 6, tip=6, base=2, tip_path=fixed((60, 0)), base_path=None, parent=0),
        Part(4, 6, tip=6, base=4, tip_path=fixed((60, 0)), base_path=None, parent=1),
    ]
    fr = inbetween(a, a, parts=parts, frames=9)
    # Nothing moves relative to its parent: the whole stroke turns with the body.
    np.testing.assert_allclose(fr[-1].points, np.c_[np.zeros(7), np.arange(0, 70, 10)], atol=1e-9)


def test_part_without_tip_and_base_uses_its_first_and_last_points() -> None:
    a = ring(10)
    b = moved(a, 0.5, 1.2, (30, 5))
    tip_path = straight(a.points[0], b.points[0], 7)
    base_path = straight(a.points[9], b.points[9], 7)
    explicit = inbetween(
        a, b, parts=[Part(0, 9, tip=0, base=9, tip_path=tip_path, base_path=base_path)]
    )
    implied = inbetween(a, b, parts=[Part(0, 9, tip_path=tip_path, base_path=base_path)])
    np.testing.assert_array_equal(explicit.complex, implied.complex)


def test_frames_between_whole_frames_follow_the_same_motion() -> None:
    from inbetweener import Ease

    a = ring(9)
    b = moved(a, 1.0, 0.8, (40, -10))
    path = MotionPath(
        Drawing.from_rows([(*a.points[0], "start"), (80, -60, "smooth"), (*b.points[0], "end")])
    )
    other = MotionPath(Drawing.from_rows([(*a.points[4], "start"), (*b.points[4], "end")]))
    kw = dict(
        tip=0, base=4, tip_path=path, base_path=other, frames=9, timing=Ease("in_out", "quad")
    )
    whole = type1(a, b, **kw)  # type: ignore[arg-type]
    halves = type1(a, b, at=np.arange(17) / 2, **kw)  # type: ignore[arg-type]
    np.testing.assert_allclose(halves.complex[::2], whole.complex, atol=1e-9)
    # Half-way frames fall between their neighbours: no step is larger than a whole one.
    half_steps = np.abs(np.diff(halves.complex, axis=0)).max()
    whole_steps = np.abs(np.diff(whole.complex, axis=0)).max()
    assert half_steps < 0.75 * whole_steps


def test_the_blend_follows_the_timing() -> None:
    """At a frame where the timing is a quarter of the way, so is the blend of the shapes."""
    from inbetweener import SpacingChart

    a = ring(8)
    b = a.with_points(a.points * [1.0, 2.0] + [30, 0])  # another shape, elsewhere
    pos = MotionPath(Drawing.from_rows([(*a.points[0], "start"), (*b.points[0], "end")]))
    other = MotionPath(Drawing.from_rows([(*a.points[4], "start"), (*b.points[4], "end")]))
    chart = SpacingChart.of([0.0, 0.25, 1.0])
    fr = type1(a, b, tip=0, base=4, tip_path=pos, base_path=other, frames=3, timing=chart,
               method="linear")  # fmt: skip
    np.testing.assert_allclose(fr[1].points, 0.75 * a.points + 0.25 * b.points, atol=1e-9)
