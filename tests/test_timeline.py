"""Scenes as layers on a timeline: compositing, starts, carrying, time at any rate (issue 9)."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from inbetweener.backends.raster import RasterCanvas
from inbetweener.formats.jsonio import FormatError
from inbetweener.scene import load_scene, scene_from_json
from inbetweener.scene.clips import _unique
from inbetweener.scene.upgrade import upgrade_v1

from helpers import run_cli

ROOT = Path(__file__).parent.parent
EXAMPLES = ROOT / "examples"
V1 = Path(__file__).parent / "data" / "v1"


def square(cx: float, cy: float, r: float) -> list[list[Any]]:
    pts = [(cx - r, cy - r), (cx + r, cy - r), (cx + r, cy + r), (cx - r, cy + r)]
    kinds = ["start", "corner", "corner", "end"]
    return [[x, y, k] for (x, y), k in zip(pts, kinds, strict=True)]


def layered(**changes: Any) -> dict[str, Any]:
    """A background held all along, a bar swinging by Type I, and a square on the bar."""
    doc: dict[str, Any] = {
        "format": "inbetweener/scene",
        "version": 2,
        "canvas": {"width": 200, "height": 100, "fps": 10, "background": "#ffffff"},
        "styles": {"fill": {"width": 2, "color": "#202020", "fill": "#3070c0"}},
        "drawings": {
            "ground": {"points": [[0, 90, "start"], [200, 90, "end"]]},
            "bar_a": {"points": [[50, 50, "start"], [70, 50, "smooth"], [90, 50, "end"]]},
            "bar_b": {"points": [[100, 50, "start"], [110, 33, "smooth"], [120, 16, "end"]]},
            "box": {"points": square(90, 50, 5), "closed": [0], "style": "fill"},
        },
        "paths": {
            "tip": {"points": [[90, 50, "start"], [120, 16, "end"]]},
            "base": {"points": [[50, 50, "start"], [100, 50, "end"]]},
        },
        "layers": [
            {"name": "ground", "shots": [{"kind": "hold", "drawing": "ground", "frames": 1}]},
            {
                "name": "bar",
                "shots": [
                    {
                        "kind": "type1",
                        "keys": ["bar_a", "bar_b"],
                        "frames": 11,
                        "parts": [
                            {
                                "name": "arm",
                                "first": 0,
                                "last": 2,
                                "tip": 2,
                                "base": 0,
                                "tip_path": "tip",
                                "base_path": "base",
                            }
                        ],
                    }
                ],
            },
            {
                "name": "box",
                "carried_by": {"layer": "bar", "part": "arm"},
                "shots": [{"kind": "hold", "drawing": "box", "frames": 11}],
            },
        ],
    }
    for key, value in changes.items():
        doc[key] = value
    return doc


def test_layers_composite_bottom_to_top_and_hold_after_their_end() -> None:
    scene = scene_from_json(layered())
    assert scene.frame_count == 11
    for frame in scene.frames():
        assert [layer.name for layer in frame.layers] == ["ground", "bar", "box"]
    # The ground (one frame) holds its last frame for the whole scene.
    assert scene.frame(10).layers[0].drawing == scene.frame(0).layers[0].drawing


def test_a_carried_layer_moves_with_its_part() -> None:
    scene = scene_from_json(layered())
    first = scene.frame(0).layers[2].drawing
    np.testing.assert_allclose(first.points, [p[:2] for p in square(90, 50, 5)], atol=1e-9)
    last = scene.frame(10)
    bar, box = last.layers[1].drawing, last.layers[2].drawing
    # The bar's tip went from (90, 50) to (120, 16), turning; the box sits on it, turned alike.
    tip, base = bar.points[2], bar.points[0]
    a = complex(*(tip - base)) / complex(40, 0)
    expected = [
        a * (complex(x, y) - complex(50, 50)) + complex(*base) for x, y, _ in square(90, 50, 5)
    ]
    np.testing.assert_allclose(box.points, np.c_[np.real(expected), np.imag(expected)], atol=1e-9)
    centre = box.points.mean(axis=0)
    np.testing.assert_allclose(centre, tip, atol=1e-9)


def test_carrying_by_points_equals_carrying_by_the_part() -> None:
    by_part = scene_from_json(layered())
    doc = layered()
    doc["layers"][2]["carried_by"] = {"layer": "bar", "tip": 2, "base": 0}
    by_points = scene_from_json(doc)
    for j in (0, 4, 10):
        np.testing.assert_array_equal(
            by_part.frame(j).layers[2].drawing.points, by_points.frame(j).layers[2].drawing.points
        )


def test_circular_carrying_is_refused_naming_the_circle() -> None:
    doc = layered()
    doc["layers"][1]["carried_by"] = {"layer": "box", "tip": 0, "base": 2}
    with pytest.raises(
        FormatError,
        match=r"layers carry each other in a circle \((bar -> box -> bar|box -> bar -> box)\)",
    ):
        scene_from_json(doc, source="s.json")


@pytest.mark.parametrize(
    ("carry", "message"),
    [
        (
            {"layer": "nope", "part": "arm"},
            "layers[2].carried_by.layer: layer 'nope' does not exist",
        ),
        (
            {"layer": "bar", "part": "leg"},
            "layers[2].carried_by.part: layer 'bar' has no part 'leg' (named parts: arm)",
        ),
        ({"layer": "bar", "tip": 7, "base": 0}, "point 7 does not exist in layer 'bar'"),
        ({"layer": "bar"}, "give either a part, or both tip and base"),
    ],
)
def test_bad_carrying_is_located(carry: dict[str, Any], message: str) -> None:
    doc = layered()
    doc["layers"][2]["carried_by"] = carry
    with pytest.raises(FormatError) as info:
        scene_from_json(doc, source="s.json")
    assert message in str(info.value)


def test_start_in_frames_or_seconds_and_hide_after_the_end() -> None:
    doc = layered()
    doc["layers"][2] = {
        "name": "late",
        "start": "0.5s",  # five frames at 10 fps
        "after": "hide",
        "shots": [{"kind": "hold", "drawing": "box", "frames": 3}],
    }
    scene = scene_from_json(doc)
    names = [[layer.name for layer in f.layers] for f in scene.frames()]
    assert ["late" in n for n in names] == [False] * 5 + [True] * 3 + [False] * 3
    doc["layers"][2]["start"] = 20
    assert scene_from_json(doc).frame_count == 23  # the longest layer sets the length


def test_layer_opacity_blends_the_layer_as_a_whole() -> None:
    doc = layered()
    doc["layers"][2]["opacity"] = 0.5
    scene = scene_from_json(doc)
    canvas = RasterCanvas((200, 100), (200, 100), background=scene.background)
    px = canvas.render(scene.frame(0))[:, :, :3].astype(int)
    inside = px[47, 93]  # inside the box, off the bar: its fill at half strength over white
    np.testing.assert_allclose(inside, (np.array([0x30, 0x70, 0xC0]) + 255) / 2, atol=3)


def test_hidden_layers_are_not_drawn() -> None:
    doc = layered()
    doc["layers"][0]["visible"] = False
    assert [layer.name for layer in scene_from_json(doc).frame(3).layers] == ["bar", "box"]


@pytest.mark.parametrize("name", ["wave", "obaq", "glide", "head_turn"])
def test_twice_the_rate_gives_twice_the_frames_every_other_one_the_same(name: str) -> None:
    scene = load_scene(EXAMPLES / f"{name}.json")
    fast = 2 * scene.fps
    assert scene.frame_count_at(fast) == 2 * scene.frame_count
    canvas = RasterCanvas((scene.width, scene.height), (160, 120), background=scene.background)
    for j in (0, 3, scene.frame_count // 2, scene.frame_count - 1):
        own = canvas.render(scene.frame(j)).copy()
        doubled = canvas.render(scene.frame(2 * j, fps=fast))
        assert np.abs(own.astype(int) - doubled.astype(int)).max() <= 1
        assert scene.frame(2 * j, fps=fast).time == pytest.approx(j / scene.fps)


def test_obaq_keeps_its_speed_at_another_rate() -> None:
    """The figure's pots are tracks in time: at 24 fps the hop peaks at the same second."""
    scene = load_scene(EXAMPLES / "obaq.json")
    at12 = [f.layers[0].drawing.points[:, 1].min() for f in scene.frames()]
    at24 = [f.layers[0].drawing.points[:, 1].min() for f in scene.frames(fps=24)]
    assert int(np.argmin(at24)) == 2 * int(np.argmin(at12))
    np.testing.assert_allclose(at24[::2], at12, atol=1e-9)


def test_frames_between_two_shots_hold_the_earlier_one() -> None:
    scene = scene_from_json(
        {
            "version": 2,
            "canvas": {"fps": 10},
            "drawings": {
                "a": {"points": [[0, 0, "start"], [10, 0, "end"]]},
                "b": {"points": [[0, 5, "start"], [10, 5, "end"]]},
            },
            "layers": [{"name": "l", "shots": [
                {"kind": "hold", "drawing": "a", "frames": 2},
                {"kind": "hold", "drawing": "b", "frames": 2},
            ]}],
        }
    )  # fmt: skip
    ys = [f.layers[0].drawing.points[0, 1] for f in scene.frames(fps=20)]
    assert ys == [0, 0, 0, 0, 5, 5, 5, 5]


def test_frames_are_made_only_when_asked() -> None:
    """A turn of 100,000 frames loads at once and renders its first frame alone."""
    doc = json.loads((EXAMPLES / "head_turn.json").read_text())
    doc["layers"][0]["shots"] = doc["layers"][0]["shots"][:1]
    doc["layers"][0]["shots"][0]["frames"] = 100_000
    scene = scene_from_json(doc)
    assert scene.frame_count == 100_000
    assert len(scene.frame(99_999).layers) == 1


# -- version 1 files ---------------------------------------------------------------------------


@pytest.mark.parametrize("path", sorted(V1.glob("*.json")), ids=lambda p: p.stem)
def test_version_1_files_mean_what_they_meant(path: Path) -> None:
    """A version 1 file and its upgrade give the same frames, and the same as its
    version 2 example while the examples keep the paper's generator."""
    doc = json.loads(path.read_text())
    old = scene_from_json(doc, source=str(path))
    new = scene_from_json(upgrade_v1(copy.deepcopy(doc), source=str(path)))
    assert old.frame_count == new.frame_count
    for j in range(0, old.frame_count, 5):
        a, b = old.frame(j), new.frame(j)
        assert len(a.layers) == len(b.layers) == 1
        np.testing.assert_array_equal(a.layers[0].drawing.points, b.layers[0].drawing.points)
        assert a.layers[0].styles == b.layers[0].styles
        assert a.is_key == b.is_key


def test_version_1_errors_keep_their_own_paths() -> None:
    doc = json.loads((V1 / "wave.json").read_text())
    doc["shots"][1]["parts"][0]["tip"] = 999
    with pytest.raises(FormatError, match=r"^w\.json: shots\[1\]\.parts\[0\]\.tip: point 999"):
        scene_from_json(doc, source="w.json")


def test_upgrade_command_writes_version_2_with_the_same_frames(tmp_path: Path) -> None:
    out = tmp_path / "wave2.json"
    result = run_cli("upgrade", str(V1 / "wave.json"), "-o", str(out))
    assert result.returncode == 0, result.stderr
    doc = json.loads(out.read_text())
    assert doc["version"] == 2 and [layer["name"] for layer in doc["layers"]] == ["main"]
    # One point per line: people read and diff these files.
    assert '[150.0, 148.0, "start"]' in out.read_text().replace(" [150.0, 148.0", "[150.0, 148.0")
    old, new = load_scene(V1 / "wave.json"), load_scene(out)
    np.testing.assert_array_equal(
        old.frame(10).layers[0].drawing.points, new.frame(10).layers[0].drawing.points
    )
    again = run_cli("upgrade", str(out), "-o", str(tmp_path / "x.json"))
    assert again.returncode == 2 and "already a version 2 scene" in again.stderr
    same = run_cli("upgrade", str(V1 / "wave.json"), "-o", str(V1 / "wave.json"))
    assert same.returncode == 2 and "is the scene being upgraded" in same.stderr


def test_check_command_summarises_the_scene() -> None:
    result = run_cli("check", str(EXAMPLES / "head_turn.json"))
    assert result.returncode == 0, result.stderr
    assert "48 frames, 4.00 s at 12 fps" in result.stdout
    assert "surfaces: head" in result.stdout
    info = json.loads(run_cli("check", str(EXAMPLES / "obaq.json"), "--json").stdout)
    assert info["figures"] == ["obaq"] and info["frames"] == 48
    bad = run_cli("check", str(EXAMPLES / "nope.json"))
    assert bad.returncode == 2 and "no such file" in bad.stderr and "Traceback" not in bad.stderr


@given(st.lists(st.sampled_from([0.0, 0.5, 1.0, 2.25, 47.0, -3.0]), max_size=40))
def test_distinct_positions_are_numpys_unique_with_its_inverse(values: list[float]) -> None:
    """Frames are made once per distinct position (the start-up avoids ``np.unique``)."""
    w = np.array(values, dtype=np.float64)
    distinct, inverse = _unique(w)
    expected, expected_inverse = np.unique(w, return_inverse=True)
    np.testing.assert_array_equal(distinct, expected)
    np.testing.assert_array_equal(inverse, expected_inverse)
    np.testing.assert_array_equal(distinct[inverse], w)
