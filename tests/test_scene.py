"""Scene files: the examples, located errors, the shipped JSON Schema, the frames command."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import jsonschema
import numpy as np
import pytest

from inbetweener.formats.jsonio import FormatError
from inbetweener.scene import load_scene, scene_from_json
from inbetweener.scene.context import Parsed
from inbetweener.scene.model import scene_json_schema

from helpers import run_cli

EXAMPLES = Path(__file__).parent.parent / "examples"
SCHEMA = Path(__file__).parent.parent / "src" / "inbetweener" / "data" / "scene.schema.json"
SCENES = sorted(EXAMPLES.glob("*.json"))


# Every example says how the suite checks it: the frames compared with golden images, or
# rendered and checked (every example also loads, validates against the schema and renders
# in the wheel check of .ci/run).
GOLDEN_FRAMES = {
    "wave.json": (0, 10, 22),
    "glide.json": (20,),
    "figure10.json": (0, 3),
    "generators.json": (0,),
    "figure3.json": (0, 6, 12),
    "spirals.json": (8, 24),
    "obaq.json": (0, 11, 24),
    "rabbit_car.json": (20,),
    "head_turn.json": (0, 18, 44),
    "walk.json": (0, 9, 20, 40),
}


def test_every_example_is_declared_here() -> None:
    assert {p.name for p in SCENES} == set(GOLDEN_FRAMES)


@pytest.mark.parametrize(
    ("name", "frame"), [(n, f) for n, frames in GOLDEN_FRAMES.items() for f in frames]
)
def test_examples_match_their_goldens(name: str, frame: int, update_goldens: bool) -> None:
    from inbetweener.backends.raster import RasterCanvas

    from test_render import compare_golden

    scene = load_scene(EXAMPLES / name)
    canvas = RasterCanvas((scene.width, scene.height), (320, 180 if scene.width == 800 else 240),
                          background=scene.background)  # fmt: skip
    compare_golden(
        f"example_{name[:-5]}_{frame}", canvas.render(scene.frame(frame)), update_goldens
    )


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.stem)
def test_examples_load_and_validate_against_the_schema(path: Path) -> None:
    jsonschema.validate(json.loads(path.read_text()), json.loads(SCHEMA.read_text()))
    scene = load_scene(path)
    assert scene.frame_count > 0
    for frame in scene.frames():
        for layer in frame.layers:
            assert np.isfinite(layer.drawing.points).all()
            assert len(layer.styles) == len(layer.drawing.strokes)


def test_shipped_schema_is_the_generated_one() -> None:
    shipped = json.loads(SCHEMA.read_text())
    assert shipped == json.loads(json.dumps(scene_json_schema())), (
        "the shipped schema is stale: run python -m inbetweener.scene.model"
    )


def test_bundled_demo_scene_is_the_example() -> None:
    bundled = SCHEMA.parent / "examples" / "wave.json"
    assert bundled.read_text() == (EXAMPLES / "wave.json").read_text()


def test_wave_scene_structure() -> None:
    scene = load_scene(EXAMPLES / "wave.json")
    assert scene.frame_count == 4 + 13 + 12 + 6
    keys = [f.index for f in scene.frames() if f.is_key]
    assert keys[:3] == [0, 4, 16]
    # Chained keys: the shared key frame is not repeated, and frames 4 and 16 are the keys.
    down = scene.drawings["down"].points
    up_left = scene.drawings["up_left"].points
    np.testing.assert_allclose(scene.frame(4).layers[0].drawing.points, down, atol=1e-9)
    np.testing.assert_allclose(scene.frame(16).layers[0].drawing.points, up_left, atol=1e-9)


def minimal(**changes: Any) -> dict[str, Any]:
    scene: dict[str, Any] = {
        "drawings": {
            "a": {"points": [[0, 0, "start"], [10, 0, "smooth"], [20, 5, "end"]]},
            "wave_b": {"points": [[0, 0, "start"], [10, 3, "smooth"], [20, 9, "end"]]},
        },
        "paths": {
            "p": {"points": [[20, 5, "start"], [20, 9, "end"]]},
            "q": {"points": [[0, 0, "start"], [0, 0, "end"]]},
        },
        "shots": [
            {"kind": "hold", "drawing": "a", "frames": 2},
            {
                "kind": "type1",
                "keys": ["a", "wave_b"],
                "frames": 5,
                "parts": [
                    {"first": 0, "last": 2, "tip": 2, "base": 0, "tip_path": "p", "base_path": "q"}
                ],
            },
        ],
    }
    for dotted, value in changes.items():
        target: Any = scene
        keys = dotted.split("__")
        for k in keys[:-1]:
            target = target[int(k)] if k.isdigit() else target[k]
        last = keys[-1]
        target[int(last) if last.isdigit() else last] = value
    return scene


def test_minimal_scene_compiles() -> None:
    scene = scene_from_json(minimal(), source="s.json")
    assert scene.frame_count == 7


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        (
            {"shots__1__parts__0__tip": 57},
            "s.json: shots[1].parts[0].tip: point 57 does not exist; drawing 'a' has 3 points",
        ),
        (
            {"shots__1__keys": ["a", "nope"]},
            "s.json: shots[1].keys[1]: drawing 'nope' does not exist (drawings: a, wave_b)",
        ),
        (
            {"shots__1__parts__0__tip_path": "zz"},
            "s.json: shots[1].parts[0].tip_path: path 'zz' does not exist (paths: p, q)",
        ),
        (
            {"shots__0__kind": "dance"},
            "s.json: shots[0]: unknown shot kind 'dance'; expected one of type1, type2, hold",
        ),
        ({"shots__0__frames": 0}, "s.json: shots[0].frames: expected greater than or equal to 1"),
        ({"shots__0__frames": True}, "s.json: shots[0].frames: expected a valid integer, got true"),
        ({"shots__0__frames": "4"}, 's.json: shots[0].frames: expected a valid integer, got "4"'),
        (
            {"drawings__a__points__1__2": "smoth"},
            "s.json: drawings.a.points[1][2]: expected 'start', 'smooth', 'corner' or 'end', "
            'got "smoth"',
        ),
        (
            {"drawings__a__points__0__2": "smooth"},
            "s.json: drawings.a.points: point 0: 'smooth' outside any stroke",
        ),
        ({"version": 3}, "s.json: version: this inbetweener reads scene versions 1 and 2"),
        ({"canvas": {"width": 0}}, "s.json: canvas.width: expected greater than or equal to 1"),
        ({"canvas": {"background": "blue"}}, "s.json: canvas.background: expected a colour"),
        ({"canvas": {"fps": 1e400}}, "s.json: canvas.fps: expected a finite number"),
        (
            {"shots__1__timing": {"spacing": [0, 0.5, 0.9]}},
            "s.json: shots[1].timing.spacing: a spacing chart starts at 0 and ends at 1",
        ),
        (
            {"shots__1__timing": {"ease": "in_out", "family": "wobble"}},
            "s.json: shots[1].timing.family: expected 'sine', 'quad'",
        ),
        (
            {"drawings__a__style": "bold"},
            "s.json: drawings.a.style: style 'bold' does not exist (styles: none defined)",
        ),
        ({"colour": 1}, "s.json: colour: unknown field"),
    ],
)
def test_validation_errors_name_the_file_and_the_json_path(
    changes: dict[str, Any], message: str
) -> None:
    with pytest.raises(FormatError) as info:
        scene_from_json(minimal(**changes), source="s.json")
    assert message in str(info.value)


def test_a_compile_reuses_the_drawings_and_paths_that_did_not_change() -> None:
    parsed = Parsed()
    first = scene_from_json(minimal(), source="s.json", parsed=parsed)
    path = parsed.paths["p"][1]
    edited = minimal(drawings__wave_b__points__1__1=4)
    second = scene_from_json(edited, source="s.json", parsed=parsed)
    assert second.drawings["a"] is first.drawings["a"]  # unchanged: not parsed again
    assert second.drawings["wave_b"] is not first.drawings["wave_b"]
    assert parsed.paths["p"][1] is path
    fresh = scene_from_json(edited, source="s.json")
    for f in range(fresh.frame_count):
        a, b = fresh.frame(f).layers[0].drawing, second.frame(f).layers[0].drawing
        assert np.array_equal(a.points, b.points) and np.array_equal(a.codes, b.codes)
    # A drawing made wrong is parsed, and its error located, as without the reuse.
    with pytest.raises(FormatError, match=r"drawings\.a\.points: point 0: 'smooth' outside"):
        scene_from_json(minimal(drawings__a__points__0__2="smooth"), source="s.json", parsed=parsed)
    renamed = minimal()
    renamed["drawings"]["c"] = renamed["drawings"].pop("wave_b")
    renamed["shots"][1]["keys"] = ["a", "c"]
    scene_from_json(renamed, source="s.json", parsed=parsed)
    assert set(parsed.drawings) == {"a", "c"}  # what the document no longer has is let go


def test_keys_that_do_not_correspond_are_located() -> None:
    scene = minimal()
    scene["drawings"]["wave_b"]["points"].insert(1, [5, 1, "smooth"])
    with pytest.raises(
        FormatError,
        match=r"shots\[1\]\.keys\[1\]: key 'wave_b' \(4 points\) "
        r"does not correspond to key 'a' \(3 points\)",
    ):
        scene_from_json(scene, source="s.json")


def test_frames_command_writes_every_frame(tmp_path: Path) -> None:
    out = tmp_path / "frames.json"
    result = run_cli("frames", str(EXAMPLES / "wave.json"), "-o", str(out), "--smooth")
    assert result.returncode == 0, result.stderr
    doc = json.loads(out.read_text())
    assert doc["frame_count"] == 35 == len(doc["frames"])
    layer = doc["frames"][10]["layers"][0]
    assert layer["points"][0][2] == "start"
    assert len(layer["polylines"]) == sum(1 for p in layer["points"] if p[2] == "start")


def test_frames_command_reports_bad_input_without_traceback(tmp_path: Path) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(minimal(shots__1__parts__0__tip=57)))
    out = tmp_path / "out.json"
    result = run_cli("frames", str(bad), "-o", str(out))
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert "shots[1].parts[0].tip: point 57 does not exist" in result.stderr
    assert not out.exists()
    broken = tmp_path / "broken.json"
    broken.write_text('{"shots": [}')
    result = run_cli("frames", str(broken))
    assert result.returncode == 2 and "broken.json:1:" in result.stderr
