"""The drawing file format: exact round trip, located errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given

from inbetweener import Drawing, FormatError, load_drawing, save_drawing
from inbetweener.formats.drawing_json import parse_point_rows

from catalogue import CATALOGUE
from helpers import drawings


@given(drawings())
def test_round_trip_is_exact(d: Drawing) -> None:
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "d.json"
        save_drawing(d, path)
        back = load_drawing(path)
    assert back == d
    assert back.points.tobytes() == d.points.tobytes()
    assert back.closed == d.closed


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_catalogue_round_trips(name: str, tmp_path: Path) -> None:
    path = tmp_path / f"{name}.json"
    if np.abs(CATALOGUE[name].points).max() > 1e6:  # beyond what files hold: refused, clearly
        with pytest.raises(FormatError, match=r"point 0 at .* is more than 1e\+06 from the origin"):
            save_drawing(CATALOGUE[name], path)
        assert list(tmp_path.iterdir()) == []
        return
    save_drawing(CATALOGUE[name], path)
    assert load_drawing(path) == CATALOGUE[name]
    assert not [p for p in tmp_path.iterdir() if p.name != path.name]  # no temporary left


def write(tmp_path: Path, obj: object) -> Path:
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(obj) if not isinstance(obj, str) else obj)
    return path


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ('{"points": [[0, 0, "start"], [1, 0, "end"]', r"bad\.json:1:\d+: not valid JSON"),
        ({"points": [[0, 0, "start"], [1, "x", "end"]]}, r"points\[1\]\[1\]: expected a finite"),
        ({"points": [[0, 0, "start"], [1, 0, "fin"]]}, r"points\[1\]\[2\]: unknown point kind"),
        ({"points": [[0, 0, "start"], [1, 0]]}, r"points\[1\]: expected \[x, y, kind\]"),
        ({"points": [[0, 0, "smooth"], [1, 0, "end"]]}, r"points: point 0: 'smooth' outside"),
        ({"points": []}, r"points: expected a non-empty list"),
        ({"version": 7, "points": []}, r"version: this inbetweener reads version 1"),
        ({"format": "svg", "points": []}, r"format: expected 'inbetweener/drawing'"),
        ({"points": [[0, 0, "start"], [1, 0, "end"]], "colour": 1}, r"colour: unknown field"),
        ('{"points": [[NaN, 0, "start"], [1, 0, "end"]]}', r"NaN is not a number JSON allows"),
    ],
)
def test_errors_name_the_file_and_the_place(tmp_path: Path, content: object, message: str) -> None:
    path = write(tmp_path, content)
    with pytest.raises(FormatError, match=message) as info:
        load_drawing(path)
    assert str(path) in str(info.value)


@pytest.mark.parametrize(
    ("row", "message"),
    [
        ([True, 0, "end"], r"p\[2\]\[0\]: expected a finite number .* got true"),
        (["1", 0, "end"], r"p\[2\]\[0\]: expected a finite number .* got \"1\""),
        ([1, float("inf"), "end"], r"p\[2\]\[1\]: expected a finite number .* got Infinity"),
        ([1, 2e6, "end"], r"p\[2\]\[1\]: expected a finite number within 1e\+06"),
        ([1, 0, ["end"]], r"p\[2\]\[2\]: unknown point kind \[\"end\"\]"),
        ([1, 0, "end", 4, 5], r"p\[2\]: expected \[x, y, kind\]"),
        ([1, 0, "end", -1], r"p\[2\]\[3\]: expected a width factor, a number in 0 … 100"),
        ([1, 0, "end", "1"], r"p\[2\]\[3\]: expected a width factor"),
        ({"x": 1}, r"p\[2\]: expected \[x, y, kind\]"),
    ],
)
def test_rows_checked_a_column_at_a_time_still_name_the_first_bad_one(
    row: object, message: str
) -> None:
    rows = [[0, 0, "start"], [0.5, 1, "smooth"], row, [3, 3, "end"]]
    with pytest.raises(FormatError, match=message):
        parse_point_rows(rows, [], source="s", path=["p"])
    good = [[0, 0, "start"], [0.5, 1, "smooth"], (2, 1, "corner"), [3, 3, "end"]]
    d = parse_point_rows(good, [], source="s", path=["p"])
    assert d == Drawing.from_rows(good) and d.points.flags.c_contiguous


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(FormatError, match="no such file"):
        load_drawing(tmp_path / "nope.json")
