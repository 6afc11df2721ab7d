"""align(): named correspondences (pairs=) and automatic correspondence (auto=True)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from inbetweener import Drawing, DrawingError, align, type1

from align_scenario import Motion, chamfer, dense, keys
from helpers import hausdorff


def test_pairs_match_points_in_each_drawings_own_numbering() -> None:
    a = Drawing.from_rows(
        [
            (0, 0, "start"),
            (10, 10, "smooth"),
            (20, 12, "smooth"),
            (30, 10, "smooth"),
            (40, 0, "end"),
        ]
    )
    b = Drawing.from_rows(
        [(0, 0, "start"), (8, 9, "smooth"), (15, 12, "smooth"), (22, 12, "smooth"),
         (28, 11, "smooth"), (34, 8, "smooth"), (40, 0, "end")]
    )  # fmt: skip
    al = align(a, b, pairs=[(2, 3)])
    assert al.start_index[2] == al.end_index[3] >= 0
    np.testing.assert_array_equal(al.start.points[al.start_index[2]], a.points[2])
    np.testing.assert_array_equal(al.end.points[al.end_index[3]], b.points[3])
    assert al.start.same_structure(al.end)
    # Without the pair, the points at index 2 are merely resampled.
    plain = align(a, b)
    assert plain.start_index[2] == -1


def test_bad_pairs_are_refused_with_the_reason() -> None:
    a = Drawing.from_rows(
        [(0, 0, "start"), (5, 5, "smooth"), (9, 0, "end"), (20, 0, "start"), (30, 0, "end")]
    )
    with pytest.raises(DrawingError, match=r"pairs\[0\] \(second drawing\): point 9 does not"):
        align(a, a, pairs=[(1, 9)])
    with pytest.raises(DrawingError, match=r"pairs\[0\]: point 1 is in stroke 0 .* stroke 1"):
        align(a, a, pairs=[(1, 3)])


def test_aligning_corresponding_keys_changes_nothing() -> None:
    a, _, _ = keys(Motion(), np.random.default_rng(1))
    al = align(a, a)
    assert al.start == a and al.end == a
    np.testing.assert_array_equal(al.start_index, np.arange(len(a)))


def test_auto_finds_shuffled_reversed_restarted_strokes() -> None:
    motion = Motion()
    a, b, _ = keys(motion, np.random.default_rng(7))
    al = align(a, b, auto=True)
    assert al.start.same_structure(al.end)
    # Every stroke of the result is the moved stroke of the first key.
    for s, (ra, rb) in enumerate(zip(al.start.strokes, al.end.strokes, strict=True)):
        moved = motion(al.start.points[ra.start : ra.stop], 1.0)
        # (the second key is also bent a little: a wrong pairing is off by tens of units)
        assert hausdorff(moved, al.end.points[rb.start : rb.stop]) < 5.0, s
    # The result says which stroke of the second key went where, in its own numbering.
    for s, c in enumerate(al.end_strokes):
        rb, out = b.strokes[c], al.end.strokes[s]
        if not b.closed[c]:  # open strokes keep their ends (a loop is restarted)
            ends = [int(al.end_index[rb.start]), int(al.end_index[rb[-1]])]
            assert ends == ([out[-1], out.start] if al.end_reversed[s] else [out.start, out[-1]])


def test_auto_names_unmatched_strokes() -> None:
    a, b, _ = keys(Motion(), np.random.default_rng(3))
    fewer = Drawing.from_polylines(
        [b.points[r.start : r.stop] for r in b.strokes[:-1]],
        closed=[s for s in range(len(b.strokes) - 1) if b.closed[s]],
    )
    with pytest.raises(DrawingError, match=r"first drawing has 6 strokes, the second 5; "
                       r"strokes \[\d\] of the first have no partner"):  # fmt: skip
        align(a, fewer, auto=True)


def test_auto_with_pairs_in_the_original_numbering() -> None:
    a, b, motion = keys(Motion(), np.random.default_rng(11))
    al0 = align(a, b, auto=True)
    # Name a point of the second key in its own numbering: a smooth point of the head.
    head_b = b.strokes[al0.end_strokes[0]]
    ib = head_b.start + 3
    target = b.points[ib]
    za = motion(a.points[list(a.strokes[0])], 1.0)
    ia = int(np.argmin(np.hypot(*(za - target).T)))
    al = align(a, b, auto=True, pairs=[(ia, ib)])
    assert al.start_index[ia] == al.end_index[ib] >= 0


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4])
def test_type1_along_true_paths_stays_within_1_percent(seed: int) -> None:
    motion = Motion()
    a, b, _ = keys(motion, np.random.default_rng(seed))
    al = align(a, b, auto=True)
    start, end = al.start, al.end
    base = 0
    tip = int(np.argmax(np.hypot(*(start.points - start.points[0]).T)))
    m = 12
    lams = np.arange(m + 1) / m
    tip_path = np.array([motion(start.points[[tip]], lam)[0] for lam in lams])
    base_path = np.array([motion(start.points[[base]], lam)[0] for lam in lams])
    frames = type1(start, end, tip=tip, base=base, tip_path=tip_path, base_path=base_path)
    linear = type1(
        start, end, tip=tip, base=base, tip_path=tip_path, base_path=base_path, method="linear"
    )
    size = 200.0  # the head's diameter
    worst, worst_linear = 0.0, 0.0
    for j, lam in enumerate(lams):
        truth = dense(start.with_points(motion(start.points, lam)))
        worst = max(worst, chamfer(dense(frames[j]), truth)[0] / (size * motion.scale**lam))
        worst_linear = max(worst_linear, chamfer(dense(linear[j]), truth)[0] / size)
    assert worst < 0.01
    assert worst_linear > 5 * worst  # a linear blend shrinks the turning face


@st.composite
def tame_drawings(draw: st.DrawFn) -> Drawing:
    """Drawings a person would draw: loops that are star-shaped polygons around a centre
    (no slivers, no figure eights, no symmetry of turns), open strokes that wander with
    bounded turns."""
    parts, closed = [], []
    for s in range(draw(st.integers(1, 3))):
        n = draw(st.integers(4, 7))
        centre = np.array([draw(st.integers(-300, 300)), draw(st.integers(-300, 300))], float)
        size = float(draw(st.integers(20, 120)))
        if draw(st.booleans()):
            gaps = np.array([draw(st.floats(0.5, 1.5)) for _ in range(n)])
            angles = 2 * np.pi * np.cumsum(gaps) / gaps.sum()
            radii = size * np.array([draw(st.floats(0.6, 1.4)) for _ in range(n)])
            # One spike: no loop turns into itself (a square matches itself four ways).
            radii[0] = 1.8 * size
            pts = centre + np.c_[radii * np.cos(angles), radii * np.sin(angles)]
            closed.append(s)
        else:
            heading = draw(st.floats(0, 2 * np.pi))
            pts = [centre]
            for _ in range(n - 1):
                heading += np.radians(draw(st.floats(-100, 100)))
                step = size * draw(st.floats(0.3, 1.0))
                pts.append(pts[-1] + step * np.array([np.cos(heading), np.sin(heading)]))
            pts = np.array(pts)
        parts.append(np.round(pts, 2))
    return Drawing.from_polylines(parts, closed=closed)


@st.composite
def moved_copies(draw: st.DrawFn) -> tuple[Drawing, Drawing, complex, complex]:
    d = draw(tame_drawings())
    angle = draw(st.floats(0, 2 * np.pi))
    scale = draw(st.floats(0.5, 2.0))
    w = scale * np.exp(1j * angle)
    t = complex(draw(st.floats(-200, 200)), draw(st.floats(-200, 200)))
    order = draw(st.permutations(range(len(d.strokes))))
    parts, closed = [], []
    for new, s in enumerate(order):
        r = d.strokes[s]
        z = (d.points[r.start : r.stop] @ np.array([1, 1j])) * w + t
        if draw(st.booleans()):
            z = z[::-1]
        if d.closed[s]:
            z = np.roll(z, draw(st.integers(0, len(z) - 1)))
            closed.append(new)
        parts.append(np.c_[z.real, z.imag])
    return d, Drawing.from_polylines(parts, closed=closed), w, t


def spread(d: Drawing) -> float:
    return float(np.ptp(d.points, axis=0).max())


@settings(max_examples=40, deadline=None)
@given(moved_copies())
def test_auto_alignment_of_a_moved_copy_reproduces_the_copy(
    case: tuple[Drawing, Drawing, complex, complex],
) -> None:
    a, b, w, t = case
    # Well-conditioned drawings: no repeated points, not vanishingly small (a loop of
    # coincident points on the 0.01 grid has no shape to match).
    pts = a.points
    assume(spread(a) >= 1.0)
    assume(all(len(np.unique(pts[r.start : r.stop], axis=0)) == len(r) for r in a.strokes))
    # Every point of a moved copy is smooth: give a the same kinds, so the anchors agree.
    a = Drawing.from_polylines([a.points[r.start : r.stop] for r in a.strokes], closed=a.closed)
    try:  # the curve tolerance is in the drawing's units: a small share of its size
        al = align(a, b, auto=True, tolerance=max(spread(a), 0.01) * 1e-3)
    except DrawingError as exc:  # strokes of zero length, or loops of coincident points
        assert "cannot" in str(exc)
        return
    assert al.start.same_structure(al.end)
    moved = al.start.points @ np.array([1, 1j]) * w + t
    # The copy is found up to the drawing's own symmetries: as a whole picture it is there.
    got = dense(al.end)
    want = dense(al.end.with_points(np.c_[moved.real, moved.imag]))
    assert chamfer(got, want)[1] <= 0.02 * max(spread(a) * abs(w), 1.0)
    # These drawings have no symmetry of their own, so point by point too.
    diff = np.abs(al.end.points @ np.array([1, 1j]) - moved)
    assert diff.max() <= 0.02 * max(spread(a) * abs(w), 1.0)


def test_a_corner_drawn_in_one_key_only_becomes_smooth() -> None:
    """Keys drawn separately may break at different numbers of places: the corners pair up
    by where they lie along the stroke, and the one left over turns smooth."""
    a = Drawing.from_rows([(0, 0, "start"), (10, 8, "corner"), (20, 0, "smooth"), (30, 8, "end")])
    b = Drawing.from_rows([(0, 1, "start"), (9, 9, "corner"), (21, 1, "corner"), (30, 9, "end")])
    with pytest.raises(DrawingError, match="anchors"):
        align(a, b)
    al = align(a, b, auto=True)
    assert al.start.same_structure(al.end)
    corners = [i for i, k in enumerate(al.start.kinds) if k.value == "corner"]
    assert len(corners) == 1
    np.testing.assert_array_equal(al.start.points[corners[0]], [10, 8])
    np.testing.assert_array_equal(al.end.points[corners[0]], [9, 9])


def test_the_example_flower_keys_import_and_inbetween() -> None:
    from pathlib import Path

    from inbetweener import import_svg, svg_scene
    from inbetweener.scene import scene_from_json

    keys = Path(__file__).parent.parent / "examples" / "keys.svg"
    scene = scene_from_json(svg_scene(import_svg(keys), keys=True))
    assert scene.frame_count == 12
    for j in range(12):
        assert np.isfinite(scene.frame(j).layers[0].drawing.points).all()


def test_corners_in_one_key_only_loops_and_open_strokes() -> None:
    """Issue 19: corners in one key and none in its partner (an empty list of corners was
    once used as an index). A square (a corner at its start too, repeated as its end)
    against a smooth loop, both ways round: every corner made smooth, and every point of
    the originals still says where it went."""
    t = np.linspace(0, 2 * np.pi, 9, endpoint=False)
    ring = np.c_[60 + 50 * np.cos(t), 60 + 50 * np.sin(t)]
    square = Drawing.from_rows(
        [(10, 10, "start"), (110, 10, "corner"), (110, 110, "corner"), (10, 110, "corner"),
         (10, 10, "end")],
        closed=[0],
    )  # fmt: skip
    smooth_loop = Drawing.from_polylines([ring], closed=[0])
    for a, b in ((square, smooth_loop), (smooth_loop, square)):
        al = align(a, b, auto=True)
        assert al.start.same_structure(al.end)
        assert not any(k.value == "corner" for k in al.start.kinds)
        for stroke in (al.start, al.end):  # no corner at the loop's start either
            assert not np.array_equal(stroke.points[0], stroke.points[-1])
        # Every point that kept its place (-1: resampled away) says where it went.
        ia, ib = al.start_index >= 0, al.end_index >= 0
        assert ia[0] or ib.any()
        np.testing.assert_array_equal(al.start.points[al.start_index[ia]], a.points[ia])
        np.testing.assert_array_equal(al.end.points[al.end_index[ib]], b.points[ib])


def _star(turn: float, *, points: int = 5, scale: float = 1.0, shift: complex = 0j) -> Drawing:
    """A star of ``points`` tips (corners) turned by ``turn`` degrees about its centre."""
    k = np.arange(2 * points)
    z = np.where(k % 2 == 0, 100.0, 40.0) * np.exp(1j * (np.pi * k / points - np.pi / 2))
    z = 200 + 200j + scale * np.exp(1j * np.radians(turn)) * z + shift
    pts = np.c_[z.real, z.imag]
    rows = [(x, y, "corner") for x, y in pts] + [(pts[0, 0], pts[0, 1], "end")]
    rows[0] = (pts[0, 0], pts[0, 1], "start")
    return Drawing.from_rows(rows, closed=[0])


def _redrawn_star(turn: float, rng: np.random.Generator, **kw: Any) -> Drawing:
    """The star turned, its loop restarted at another tip and run the other way."""
    d = _star(turn, **kw)
    z = d.points[:-1]
    z = np.roll(z[::-1], int(rng.integers(0, len(z))), axis=0)
    rows = [(x, y, "corner") for x, y in z] + [(z[0, 0], z[0, 1], "end")]
    rows[0] = (z[0, 0], z[0, 1], "start")
    return Drawing.from_rows(rows, closed=[0])


def test_a_symmetric_star_turned_is_matched_at_its_own_turn() -> None:
    """Issue 19: a five-pointed star turned by -22° fits itself turned by -22 + 72k about
    equally well; the smallest turn is taken (it was -166°), the rivals are listed, and
    ``turn=`` picks another."""
    rng = np.random.default_rng(19)
    a, b = _star(0.0), _redrawn_star(-22.0, rng, scale=1.1)
    al = align(a, b, auto=True)
    assert al.turn is not None and abs(al.turn + 22.0) < 1.0
    assert al.scale is not None and abs(al.scale - 1.1) < 0.01
    rivals = sorted(deg for deg, _ in al.rivals)
    np.testing.assert_allclose(rivals, [-166, -94, 50, 122], atol=1.0)
    # The middle of a Type I shot along the similarity is the star turned by -11°, not a
    # star shrunk through a small size.
    np.testing.assert_allclose(
        al.end.points, _star(-22.0, scale=1.1).points[: len(al.end)], atol=0.5
    )
    other = align(a, b, turn=-160.0)
    assert other.turn is not None and abs(other.turn + 166.0) < 1.0


@settings(max_examples=25, deadline=None)
@given(
    st.integers(3, 8),
    st.floats(-0.45, 0.45),
    st.floats(0.7, 1.4),
    st.integers(0, 2**32 - 1),
)
def test_symmetric_stars_are_matched_at_the_smallest_turn(
    points: int, share: float, scale: float, seed: int
) -> None:
    """A star of k tips turned by less than half its symmetry (360/k/2) is matched at that
    turn within a degree; asking for the same turn plus one symmetry step gets that."""
    step = 360.0 / points
    turn = share * step
    rng = np.random.default_rng(seed)
    a = _star(0.0, points=points)
    b = _redrawn_star(turn, rng, points=points, scale=scale, shift=complex(rng.normal(0, 5)))
    al = align(a, b, auto=True)
    assert al.turn is not None and abs(al.turn - turn) < 1.0
    wanted = ((turn + step + 180.0) % 360.0) - 180.0
    other = align(a, b, turn=wanted)
    assert other.turn is not None
    assert abs(((other.turn - wanted + 180.0) % 360.0) - 180.0) < 1.0


def test_keys_drawn_separately_with_equal_counts_still_correspond_along_the_curve() -> None:
    """Two fits made separately of one curve may have the same point count by chance, with
    their points at other places: they correspond along the curve, not index by index
    (issue 19: the 20-figure set's spiral and leaf lost ground when a new generator moved
    the fitted points of one key). A copy spaced alike keeps its points."""
    from inbetweener.core.align import align

    def arc(shares: list[float], turn: float = 0.0) -> Drawing:
        z = 100 * np.exp(1j * (np.array(shares) * np.pi + turn))
        kinds = ["start"] + ["smooth"] * (len(shares) - 2) + ["end"]
        return Drawing.from_rows([(p.real, p.imag, k) for p, k in zip(z, kinds, strict=True)])

    a, b = arc([0, 0.1, 0.5, 0.9, 1]), arc([0, 0.4, 0.5, 0.6, 1])
    got = align(a, b, auto=True)
    assert np.abs(got.start.points - got.end.points).max() < 3.0  # was 64 (index by index)
    assert np.abs(align(a, b).start.points - align(a, b).end.points).max() > 50  # as asked
    copy = arc([0, 0.1, 0.5, 0.9, 1], turn=0.3)
    kept = align(a, copy, auto=True)
    assert np.array_equal(kept.start.points, a.points)  # spaced alike: points kept
    assert np.array_equal(kept.end.points, copy.points)
