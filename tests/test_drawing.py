"""Drawings as series of typed points (SPEC section 1)."""

from __future__ import annotations

import numpy as np
import pytest

from inbetweener import Drawing, DrawingError, PointKind


def test_point_kind_is_a_str_enum_with_the_papers_four_kinds() -> None:
    assert [k.value for k in PointKind] == ["start", "smooth", "corner", "end"]
    assert PointKind.START.value == "start"
    assert PointKind("corner") is PointKind.CORNER
    assert isinstance(PointKind.CORNER, str)


def test_from_rows_builds_points_kinds_and_strokes() -> None:
    d = Drawing.from_rows(
        [(0, 0, "start"), (1, 2, "smooth"), (2, 0, "end"), (5, 5, "start"), (6, 5, "end")]
    )
    assert d.points.shape == (5, 2) and d.points.dtype == np.float64
    assert d.kinds[1] is PointKind.SMOOTH
    assert d.strokes == (range(0, 3), range(3, 5))
    assert d.closed == (False, False)


def test_drawings_are_immutable() -> None:
    d = Drawing.from_rows([(0, 0, "start"), (1, 0, "end")])
    with pytest.raises(ValueError, match="read-only"):
        d.points[0, 0] = 5.0
    with pytest.raises(AttributeError):
        d.closed = (True,)  # type: ignore[misc]


def test_input_arrays_are_copied() -> None:
    pts = np.array([[0.0, 0.0], [1.0, 0.0]])
    d = Drawing.from_arrays(pts, ["start", "end"])
    pts[0, 0] = 99
    assert d.points[0, 0] == 0.0


def test_closed_strokes_are_marked_by_index_or_flags() -> None:
    rows = [(0, 0, "start"), (1, 0, "smooth"), (0, 1, "end")]
    assert Drawing.from_rows(rows, closed=[0]).closed == (True,)
    assert Drawing.from_rows(rows, closed=[True]).closed == (True,)


@pytest.mark.parametrize(
    ("rows", "closed", "message"),
    [
        ([], (), "empty drawing"),
        ([(0, 0, "smooth"), (1, 0, "end")], (), r"point 0: 'smooth' outside any stroke"),
        ([(0, 0, "start"), (1, 0, "start"), (2, 0, "end")], (), r"point 1: 'start' right after"),
        (
            [(0, 0, "start"), (1, 0, "smooth"), (2, 0, "start"), (3, 0, "end")],
            (),
            r"point 2: 'start' while the stroke begun at point 0",
        ),
        ([(0, 0, "start")], (), r"point 0: the stroke begun here has only one point"),
        ([(0, 0, "start"), (1, 0, "smooth")], (), r"point 1: the drawing ends inside"),
        (
            [(0, 0, "start"), (1, 0, "end"), (2, 0, "corner"), (3, 0, "end")],
            (),
            r"point 2: 'corner' outside any stroke \(the stroke before ended at point 1\)",
        ),
        ([(0, 0, "start"), (1, 0, "end"), (2, 0, "end")], (), r"point 2: 'end' outside"),
        ([(0, 0, "start"), (float("nan"), 0, "end")], (), r"point 1: coordinates must be finite"),
        ([(0, 0, "start"), (float("inf"), 0, "end")], (), r"point 1: coordinates must be finite"),
        ([(0, 0, "start"), (1, 0, "begin")], (), r"point 1: unknown point kind 'begin'"),
        ([(0, 0, "start"), (1, 0, "end")], [0], r"closed stroke 0 has 2 points"),
        ([(0, 0, "start"), (1, 0, "end")], [3], r"closed: stroke 3 does not exist"),
        ([(0, 0), (1, 0, "end")], (), r"point 0: expected a row \(x, y, kind\)"),
        ([("a", 0, "start"), (1, 0, "end")], (), r"point 0: coordinates must be numbers"),
    ],
)
def test_bad_drawings_name_the_point_and_the_rule(
    rows: list[tuple[object, ...]], closed: list[int], message: str
) -> None:
    with pytest.raises(DrawingError, match=message):
        Drawing.from_rows(rows, closed=closed)


def test_drawing_error_is_a_value_error() -> None:
    assert issubclass(DrawingError, ValueError)


def test_with_points_keeps_the_structure() -> None:
    d = Drawing.from_rows([(0, 0, "start"), (1, 1, "corner"), (2, 0, "end")])
    moved = d.with_points(d.points + 5)
    assert moved.same_structure(d)
    assert moved.points[0].tolist() == [5.0, 5.0]
    with pytest.raises(DrawingError, match="expected shape"):
        d.with_points(np.zeros((2, 2)))


def test_equality_is_by_value() -> None:
    rows = [(0, 0, "start"), (1, 1, "end")]
    assert Drawing.from_rows(rows) == Drawing.from_rows(rows)
    assert Drawing.from_rows(rows) != Drawing.from_rows([(0, 0, "start"), (1, 2, "end")])


def test_integer_code_arrays_are_checked_at_once() -> None:
    import numpy as np

    from inbetweener.core.drawing import DrawingError

    d = Drawing.from_arrays([[0, 0], [1, 0], [2, 1]], np.array([0, 1, 3], dtype=np.int64))
    assert d.kinds[1].value == "smooth" and d.codes.dtype == np.int8
    with pytest.raises(DrawingError, match="point 1: kind code 7"):
        Drawing.from_arrays([[0, 0], [1, 0], [2, 1]], np.array([0, 7, 3]))
    with pytest.raises(DrawingError, match="2 kinds given for 3 points"):
        Drawing.from_arrays([[0, 0], [1, 0], [2, 1]], np.array([0, 3]))


def test_with_points_keeps_the_strokes_and_checks_only_the_points() -> None:
    d = Drawing.from_rows([(0, 0, "start"), (1, 0, "smooth"), (1, 1, "end")], closed=[0])
    moved = d.with_points(d.points + 2.0)
    assert moved.same_structure(d) and moved.strokes == d.strokes
    np.testing.assert_array_equal(moved.points, d.points + 2.0)
    assert not moved.points.flags.writeable
    with pytest.raises(DrawingError, match=r"point 1: coordinates must be finite"):
        d.with_points(np.array([[0, 0], [np.inf, 0], [1, 1]]))
    with pytest.raises(DrawingError, match=r"expected shape \(3, 2\)"):
        d.with_points([[0, 0], [1, 1]])
