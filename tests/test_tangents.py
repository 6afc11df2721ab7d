"""Tangents by parabolic approximation (SPEC section 2)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from inbetweener import Drawing, closing_controls, tangent_controls
from inbetweener.core.tangents import HAIRPIN_BAND, REACH, drawn_segments

from catalogue import CATALOGUE
from helpers import drawings


def circle_rows(n: int, step_deg: float = 45.0) -> list[tuple[float, float, str]]:
    rows = []
    for i in range(n):
        a = math.radians(step_deg * i)
        kind = "start" if i == 0 else "end" if i == n - 1 else "smooth"
        rows.append((math.cos(a), math.sin(a), kind))
    return rows


def test_check_value_eight_points_on_the_unit_circle() -> None:
    q = tangent_controls(Drawing.from_rows(circle_rows(8)))
    r = np.hypot(q[:, 0], q[:, 1])
    assert r[0] == pytest.approx(1.0607, abs=1e-4)
    assert r[-1] == pytest.approx(1.0607, abs=1e-4)
    np.testing.assert_allclose(r[1:-1], 1.0592, atol=1e-4)
    # The exact circle tangents would meet at 1/cos(22.5°) = 1.0824: the paper's method sits inside.
    assert np.all(r < 1.0824)
    # Each interior Q lies on the bisector of its segment, by symmetry.
    mid_angles = np.radians(45.0 * np.arange(1, 6) + 22.5)
    turn = np.angle(np.exp(1j * (np.arctan2(q[1:-1, 1], q[1:-1, 0]) - mid_angles)))
    np.testing.assert_allclose(turn, 0.0, atol=1e-12)


def test_one_parabola_gives_its_own_intersection() -> None:
    """A three-point stroke: each segment has only one usable parabola (the shared one)."""
    d = Drawing.from_rows([(-1, 1, "start"), (0, 0, "smooth"), (1, 1, "end")])
    q = tangent_controls(d)
    # Parabola v = a u (u - 1) through (-1,1),(0,0),(1,1) is y = x²: tangents at -1 and 0
    # meet at x = -1/2, y = 0; at 0 and 1 they meet at (1/2, 0).
    np.testing.assert_allclose(q, [[-0.5, 0.0], [0.5, 0.0]], atol=1e-12)


def test_two_point_run_is_straight() -> None:
    q = tangent_controls(Drawing.from_rows([(0, 0, "start"), (4, 2, "end")]))
    np.testing.assert_array_equal(q, [[2.0, 1.0]])


def test_corners_cut_the_runs() -> None:
    pts = [(0, 0, "start"), (1, 1, "smooth"), (2, 1, "corner"), (3, 0, "smooth"), (4, 1, "end")]
    d = Drawing.from_rows(pts)
    smooth_version = Drawing.from_rows(
        [(x, y, "smooth" if k == "corner" else k) for x, y, k in pts]
    )
    q_corner, q_smooth = tangent_controls(d), tangent_controls(smooth_version)
    # The segment 1 -> 2 uses only the parabola centred on point 1 when point 2 is a corner.
    lone = Drawing.from_rows([(0, 0, "start"), (1, 1, "smooth"), (2, 1, "end")])
    np.testing.assert_allclose(q_corner[1], tangent_controls(lone)[1])
    assert not np.allclose(q_corner[1], q_smooth[1])


def test_straight_between_two_corners() -> None:
    d = Drawing.from_rows([(0, 0, "start"), (1, 3, "corner"), (4, 3, "corner"), (5, 0, "end")])
    q = tangent_controls(d)
    np.testing.assert_allclose(q, [[0.5, 1.5], [2.5, 3.0], [4.5, 1.5]])


def test_pen_up_gaps_are_nan_and_only_there() -> None:
    d = CATALOGUE["mixed_strokes"]
    q = tangent_controls(d)
    gaps = d.codes[:-1] == 3
    assert np.isnan(q[gaps]).all()
    assert np.isfinite(q[~gaps]).all()


def test_closed_stroke_wraps_around() -> None:
    d = Drawing.from_rows(circle_rows(8), closed=[0])
    r = np.hypot(*tangent_controls(d).T)
    # Every segment of a closed regular octagon (the closing one too) is interior.
    np.testing.assert_allclose(r, 1.0592, atol=1e-4)
    closing = closing_controls(d)
    assert closing.shape == (1, 2)
    assert np.hypot(*closing[0]) == pytest.approx(1.0592, abs=1e-4)
    assert np.isnan(closing_controls(Drawing.from_rows(circle_rows(8)))).all()


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_degenerate_catalogue_gives_no_nan_or_error(name: str) -> None:
    d = CATALOGUE[name]
    q = tangent_controls(d)
    assert q.shape == (len(d) - 1, 2)
    gaps = d.codes[:-1] == 3
    assert np.isfinite(q[~gaps]).all(), name
    closing = closing_controls(d)
    assert np.isfinite(closing[np.array(d.closed)]).all()


DEGENERATE = [
    "collinear",
    "collinear_backtrack",
    "hairpin",
    "projects_onto_chord_end",
    "projects_beyond_chord_end",
    "nearly_collinear",
    "nearly_doubled_back",
    "nearly_collinear_closed",
]


@pytest.mark.parametrize("name", DEGENERATE)
def test_degenerate_parabolas_fall_back_to_straight_or_the_other(name: str) -> None:
    d = CATALOGUE[name]
    q = tangent_controls(d)
    p = d.points
    scale = np.abs(p).max() + 1
    # The control never flies off to infinity: it stays near its segment.
    assert np.all(np.hypot(*(q - 0.5 * (p[:-1] + p[1:])).T) < 10 * scale)


def test_collinear_points_give_controls_on_the_line() -> None:
    q = tangent_controls(CATALOGUE["collinear"])
    np.testing.assert_allclose(q[:, 1], 0.0, atol=1e-15)
    np.testing.assert_allclose(q[:, 0], [0.5, 1.5, 2.5, 3.5])


def test_repeated_point_segment_has_its_point_as_control() -> None:
    d = CATALOGUE["repeated_points"]
    q = tangent_controls(d)
    np.testing.assert_array_equal(q[1], [1.0, 1.0])
    np.testing.assert_array_equal(q[3], [2.0, 0.0])


angles = st.floats(min_value=-math.pi, max_value=math.pi)
scales = st.floats(min_value=1e-3, max_value=1e3)
shifts = st.floats(min_value=-1e3, max_value=1e3)


@given(drawings(), angles, scales, shifts, shifts)
def test_tangents_commute_with_similarities(
    d: Drawing, angle: float, k: float, dx: float, dy: float
) -> None:
    rot = k * np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    moved = Drawing.from_arrays(d.points @ rot.T + [dx, dy], d.kinds, closed=d.closed)
    q, q_moved = tangent_controls(d), tangent_controls(moved)
    ok = np.isfinite(q).all(axis=1)
    expected = q[ok] @ rot.T + [dx, dy]
    # Round-off grows with the size of the picture and of the controls themselves.
    scale = (np.abs(d.points).max() + np.abs(q[ok]).max() + 1) * k + abs(dx) + abs(dy)
    assert np.all(np.hypot(*(q_moved[ok] - expected).T) <= 1e-7 * scale)


def meet(
    left: complex, mid: complex, right: complex, *, into: bool
) -> tuple[complex, float] | None:
    """The paper's tangent meet of the parabola through left, mid, right (SPEC section 2),
    for the segment into ``mid`` or out of it, and our hairpin fade of it (1 while ``mid``
    projects HAIRPIN_BAND of the chord away from both ends, 0 at an end); None where the
    parabola is not used."""
    chord = right - left
    if chord == 0:
        return None
    w = (mid - left) / chord
    s, h = w.real, w.imag
    if not 1e-9 < s < 1 - 1e-9:
        return None  # on or beyond a chord end
    u = complex(0.5 * s, h / (2 * (1 - s))) if into else complex(0.5 * (s + 1), h / (2 * s))
    return left + chord * u, min(max(min(s, 1 - s) / HAIRPIN_BAND, 0.0), 1.0)


def reference_controls(d: Drawing) -> list[complex]:
    """The rule segment by segment, written plainly: the parabolas' meets, each faded out
    between REACH and 2·REACH segment lengths from the midpoint, then combined."""
    z = d.points[:, 0] + 1j * d.points[:, 1]
    out = []
    for k in range(len(z) - 1):
        if d.codes[k] == 3:
            continue
        a, b = z[k], z[k + 1]
        mid, length = 0.5 * (a + b), abs(b - a)
        pull, weights = 0j, 0.0
        for ok, m in (
            (d.codes[k] == 1, meet(z[k - 1], a, b, into=False) if k else None),
            (d.codes[k + 1] == 1, meet(a, b, z[k + 2], into=True) if k + 2 < len(z) else None),
        ):
            if ok and m is not None and length > 0:
                at, edge = m
                w = min(max(2.0 - abs(at - mid) / (REACH * length), 0.0), 1.0) * edge
                pull, weights = pull + w * (at - mid), weights + w
        out.append(mid + pull / max(weights, 1.0))
    return out


@given(drawings())
def test_controls_follow_the_rule_written_plainly(d: Drawing) -> None:
    open_strokes = Drawing.from_arrays(d.points, d.codes)
    q = tangent_controls(open_strokes)
    q = q[np.isfinite(q).all(axis=1)]
    expected = np.array(reference_controls(open_strokes))
    scale = np.abs(d.points).max() + 1
    np.testing.assert_allclose(q[:, 0] + 1j * q[:, 1], expected, rtol=0, atol=1e-9 * scale)


@pytest.mark.parametrize("name", ["nearly_collinear", "nearly_doubled_back"])
def test_runaway_meets_are_bounded(name: str) -> None:
    """The paper's meets for these are thousands of segment lengths away: a spike."""
    d = CATALOGUE[name]
    z = d.points[:, 0] + 1j * d.points[:, 1]
    raw = [meet(z[k - 1], z[k], z[k + 1], into=into) for k in (1, 2) for into in (True, False)]
    seg_len = np.abs(np.diff(z)).max()
    assert max(abs(m[0]) for m in raw if m is not None) > 100 * seg_len
    seg = drawn_segments(d)
    lengths = np.abs(seg.p2 - seg.p1)
    assert np.all(np.abs(seg.q - 0.5 * (seg.p1 + seg.p2)) <= 2 * REACH * lengths + 1e-12)


@given(drawings())
def test_every_control_is_within_twice_the_reach_of_its_segment(d: Drawing) -> None:
    seg = drawn_segments(d)
    lengths = np.abs(seg.p2 - seg.p1)
    far = np.abs(seg.q - 0.5 * (seg.p1 + seg.p2))
    assert np.all(far <= 2 * REACH * lengths * (1 + 1e-12) + 1e-12)


def test_the_bound_fades_continuously() -> None:
    """As a middle point slides towards its chord's end, its meet runs away; Q follows it out
    to REACH segment lengths, then comes back smoothly to the straight segment's midpoint."""
    qs = []
    for x in np.linspace(9.0, 10.0 - 1e-7, 4001):
        d = Drawing.from_rows([(0, 0, "start"), (x, 1.0, "smooth"), (10.0, 0, "end")])
        qs.append(complex(*tangent_controls(d)[0]))
    q = np.array(qs)
    steps = np.abs(np.diff(q))
    length = math.hypot(9.5, 1.0)
    assert steps.max() < 0.01 * length  # no jump anywhere
    far = np.abs(q - np.array([complex(x / 2, 0.5) for x in np.linspace(9.0, 10.0 - 1e-7, 4001)]))
    # Out towards REACH segment lengths, then back as the hairpin fade takes it.
    assert 0.25 * REACH * length < far.max() <= REACH * length * 1.02
    assert far[-1] < 1e-3 * length  # faded out: the midpoint, a straight segment


@pytest.mark.parametrize("closed", [False, True])
def test_rough_drawings_mended_in_blocks_as_one_by_one(
    monkeypatch: pytest.MonkeyPatch, closed: bool
) -> None:
    """A drawing with many segments to mend (a random walk: nearly collinear and doubled-back
    triples, repeated points) is mended densely in blocks; the result is the one-by-one
    mending's, to rounding, and the paper's mean bit for bit where both parabolas count."""
    from inbetweener.core import tangent_mend, tangents

    rng = np.random.default_rng(22)
    n = 20_000  # more than two blocks
    pts = np.cumsum(rng.normal(0.0, 4.0, (n, 2)), axis=0).round(0)
    pts[500:505] = pts[500]  # repeated points
    codes = np.ones(n, dtype=np.int8)
    codes[::5000], codes[4999::5000] = 0, 3
    codes[rng.integers(0, n, 200)] = 2
    codes[::5000], codes[4999::5000] = 0, 3
    d = Drawing.from_arrays(pts, codes, closed=(True, False, True, False) if closed else ())
    few = tangent_mend._FEW
    # The dense path is the one taken: most segments need mending.
    par = tangents._point_parabolas(d)
    assert np.mean(~(par.tame[:-1] & par.tame[1:])) > 2 * few
    dense = tangent_controls(d), closing_controls(d), drawn_segments(d).q
    monkeypatch.setattr(tangent_mend, "_FEW", 1.0)  # every drawing mended one by one
    gathered = tangent_controls(d), closing_controls(d), drawn_segments(d).q
    scale = np.abs(pts).max()
    for a, b in zip(dense, gathered, strict=True):
        assert np.array_equal(np.isnan(a), np.isnan(b))
        np.testing.assert_allclose(np.nan_to_num(a), np.nan_to_num(b), rtol=0, atol=1e-12 * scale)
    both_tame = par.tame[:-1] & par.tame[1:] & (codes[:-1] != 3)
    assert both_tame.any()
    mean = 0.5 * (d.points[:-1] + d.points[1:])
    assert not np.allclose(dense[0][both_tame], mean[both_tame])  # curved, not straight
    np.testing.assert_array_equal(dense[0][both_tame], gathered[0][both_tame])


@pytest.mark.parametrize("closed", [(), (True, False, True), (False, True, True)])
def test_blocked_controls_are_the_drawn_segments_controls(closed: tuple[bool, ...]) -> None:
    """tangent_controls works block by block (parabolas and mend fused in reused buffers);
    drawn_segments works on whole arrays. They agree bit for bit, across block boundaries,
    at stroke ends and beside closed strokes' wrapped parabolas."""
    from inbetweener.core import parabolas

    rng = np.random.default_rng(2217)
    n = 2 * parabolas._BLOCK + 3  # a point on each side of every block boundary
    pts = np.cumsum(rng.normal(0.0, 4.0, (n, 2)), axis=0)
    pts[100:103] = pts[100]  # repeated points
    codes = np.ones(n, dtype=np.int8)
    codes[rng.integers(0, n, 300)] = 2
    starts = [0, parabolas._BLOCK - 2, parabolas._BLOCK + 1]  # a short stroke at a boundary
    ends = [s - 1 for s in starts[1:]] + [n - 1]
    codes[starts], codes[ends] = 0, 3
    d = Drawing.from_arrays(pts, codes, closed=closed)
    q = tangent_controls(d)
    seg = drawn_segments(d)
    open_rows = seg.b == seg.a + 1
    np.testing.assert_array_equal(
        q[seg.a[open_rows]], seg.q[open_rows].view(np.float64).reshape(-1, 2)
    )
    gaps = codes[:-1] == 3
    assert np.isnan(q[gaps]).all() and np.isfinite(q[~gaps]).all()
