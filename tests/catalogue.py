"""A catalogue of standard and degenerate drawings, run through every public function."""

from __future__ import annotations

import math

from inbetweener import Drawing

Rows = list[tuple[float, float, str]]


def _circle(n: int, r: float = 1.0, cx: float = 0.0, cy: float = 0.0) -> Rows:
    rows: Rows = []
    for i in range(n):
        a = 2 * math.pi * i / n
        kind = "start" if i == 0 else "end" if i == n - 1 else "smooth"
        rows.append((cx + r * math.cos(a), cy + r * math.sin(a), kind))
    return rows


CATALOGUE: dict[str, Drawing] = {
    "two_points": Drawing.from_rows([(0, 0, "start"), (3, 4, "end")]),
    "two_point_strokes": Drawing.from_rows(
        [(0, 0, "start"), (1, 0, "end"), (0, 1, "start"), (1, 1, "end")]
    ),
    "collinear": Drawing.from_rows(
        [(0, 0, "start"), (1, 0, "smooth"), (2, 0, "smooth"), (3, 0, "smooth"), (4, 0, "end")]
    ),
    "collinear_backtrack": Drawing.from_rows(
        [(0, 0, "start"), (2, 0, "smooth"), (1, 0, "smooth"), (3, 0, "end")]
    ),
    "repeated_points": Drawing.from_rows(
        [(0, 0, "start"), (1, 1, "smooth"), (1, 1, "smooth"), (2, 0, "smooth"), (2, 0, "end")]
    ),
    "hairpin": Drawing.from_rows([(0, 0, "start"), (1, 1, "smooth"), (0, 0, "end")]),
    "projects_onto_chord_end": Drawing.from_rows(
        [(0, 0, "start"), (2, 1, "smooth"), (2, 0, "end")]
    ),
    "projects_beyond_chord_end": Drawing.from_rows(
        [(0, 0, "start"), (2.5, 1, "smooth"), (2, 0, "smooth"), (4, 0.5, "end")]
    ),
    # A middle point projecting just short of its chord's end: the paper's tangent meets run
    # thousands of segment lengths away (|Q| ≈ 2,500 and 5,000 in drawings 20 units across).
    "nearly_collinear": Drawing.from_rows(
        [(0, 0, "start"), (10, 0.05, "smooth"), (10.0001, 0, "smooth"), (20, 0.03, "end")]
    ),
    "nearly_doubled_back": Drawing.from_rows(
        [(0, 0, "start"), (10, 0, "smooth"), (0.00005, 1, "smooth"), (-10, 1.2, "end")]
    ),
    "nearly_collinear_closed": Drawing.from_rows(
        [(0, 0, "start"), (10, 0.05, "smooth"), (10.0001, 0, "smooth"), (20, 0.03, "end")],
        closed=[0],
    ),
    "adjacent_corners": Drawing.from_rows(
        [(0, 0, "start"), (1, 1, "corner"), (2, 1, "corner"), (3, 0, "smooth"), (4, 1, "end")]
    ),
    "corner_next_to_end": Drawing.from_rows(
        [(0, 0, "start"), (1, 2, "smooth"), (3, 2, "corner"), (4, 0, "end")]
    ),
    "corner_next_to_start": Drawing.from_rows(
        [(0, 0, "start"), (1, 2, "corner"), (3, 2, "smooth"), (4, 0, "end")]
    ),
    "circle_open": Drawing.from_rows(_circle(8)),
    "circle_closed": Drawing.from_rows(_circle(8), closed=[0]),
    "closed_triangle": Drawing.from_rows(
        [(0, 0, "start"), (4, 0, "smooth"), (2, 3, "end")], closed=[0]
    ),
    "closed_with_corner": Drawing.from_rows(
        [(0, 0, "start"), (4, 0, "corner"), (4, 4, "smooth"), (0, 4, "end")], closed=[0]
    ),
    "huge": Drawing.from_rows(_circle(7, r=1e12, cx=3e12)),
    "tiny": Drawing.from_rows(_circle(7, r=1e-12, cx=-1e-12)),
    "mixed_strokes": Drawing.from_rows(
        [*_circle(6), (5, 5, "start"), (6, 5, "corner"), (6, 6, "end"), *_circle(5, 2, 9, 9)],
        closed=[2],
    ),
}
