"""The line a person sees (issue 18): no hook at a smooth point, no pop when a point moves."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from inbetweener import Drawing, smooth, tangent_controls
from inbetweener.core.measure import visible_turns
from inbetweener.scene import load_scene, scene_from_json

from helpers import hausdorff

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def ball_scene(radius: float) -> dict[str, object]:
    """A version 2 scene naming no curve: a closed ball of four smooth points."""
    points = [
        [320 + radius * math.cos(k * math.pi / 2), 240 + radius * math.sin(k * math.pi / 2), kind]
        for k, kind in enumerate(["start", "smooth", "smooth", "end"])
    ]
    return {
        "format": "inbetweener/scene",
        "version": 2,
        "canvas": {"width": 640, "height": 480, "fps": 12},
        "drawings": {"ball": {"points": points, "closed": [0]}},
        "layers": [{"name": "ball", "shots": [{"kind": "hold", "drawing": "ball", "frames": 1}]}],
    }


def test_a_ball_in_a_scene_naming_no_curve_shows_no_turn_at_its_points() -> None:
    for radius in (20.0, 50.0, 150.0):
        scene = scene_from_json(ball_scene(radius), source="ball.json")
        layer = scene.frame(0).layers[0]
        assert layer.styles[0].curve == "analog_landed"
        turns = visible_turns(layer.drawing, method=layer.styles[0].curve)
        assert len(turns) == 4
        assert max(t.excess for t in turns) <= 2.0, (radius, turns)
        # The paper's response hooks into every point: the measure sees it.
        paper = visible_turns(layer.drawing, method="analog")
        assert min(t.excess for t in paper) > 20.0


def test_pips_elbow_is_rounded_not_folded() -> None:
    """examples/wave.json, frame index 16, point 53: the shared tangents meet 1.6 px past the
    elbow; analog_smooth folds there (38 degrees), the default rounds it."""
    frame = list(load_scene(EXAMPLES / "wave.json").frames())[16]
    drawing = frame.layers[0].drawing
    elbow = {m: next(t for t in visible_turns(drawing, method=m) if t.point == 53) for m in
             ("analog_smooth", "analog_landed")}  # fmt: skip
    assert elbow["analog_smooth"].excess > 20.0
    assert elbow["analog_landed"].excess <= 2.0


def test_analog_landed_turns_less_than_analog_smooth_over_every_example() -> None:
    """The largest visible turn over every frame of the examples with typed points."""
    worst = {"analog_smooth": 0.0, "analog_landed": 0.0}
    for name in ("wave", "walk", "glide", "generators"):
        doc = json.loads((EXAMPLES / f"{name}.json").read_text())
        scene = scene_from_json(doc, source=f"{name}.json")
        for frame in list(scene.frames())[::4]:
            for layer in frame.layers:
                keep = [k for k, s in enumerate(layer.styles) if s.curve != "polyline"]
                for method in worst:
                    for t in visible_turns(layer.drawing, method=method, strokes=keep):  # type: ignore[arg-type]
                        worst[method] = max(worst[method], t.excess)
    assert worst["analog_landed"] < 10.0  # 9.7 at the smallest circles (5 px segments)
    assert worst["analog_landed"] < 0.5 * worst["analog_smooth"]


# -- continuity: a small move of a point makes a small change of the curve ---------------


@st.composite
def near_hairpins(draw: st.DrawFn) -> tuple[Drawing, int, complex]:
    """L, M, R, B with M projecting near an end of the chord LR (the hairpin rule's
    threshold, s = 0 or 1, and its fade band), and a direction to move M in."""
    s = draw(st.one_of(st.floats(-0.05, 0.15), st.floats(0.85, 1.05), st.floats(0.0, 1.0)))
    h = draw(st.floats(2.0, 15.0)) * draw(st.sampled_from([-1.0, 1.0]))
    bx, by = draw(st.floats(12.0, 25.0)), draw(st.floats(-8.0, 8.0))
    angle = draw(st.floats(0.0, 2 * math.pi))
    closed = draw(st.booleans())
    rows = [(0.0, 0.0, "start"), (10.0 * s, h, "smooth"), (10.0, 0.0, "smooth"), (bx, by, "end")]
    if closed:
        rows.insert(3, (bx, by - 20.0, "smooth"))
    d = Drawing.from_rows(rows, closed=[0] if closed else [])
    return d, 1, complex(math.cos(angle), math.sin(angle))


def moved(d: Drawing, index: int, by: complex) -> Drawing:
    pts = d.points.copy()
    pts[index] += [by.real, by.imag]
    return d.with_points(pts)


EPS = 1e-6


@settings(max_examples=25)
@given(near_hairpins(), st.sampled_from(["analog", "quadratic", "cubic", "catmull_rom"]))
def test_a_point_moved_a_little_moves_the_curve_a_little(
    case: tuple[Drawing, int, complex], method: str
) -> None:
    d, index, direction = case
    tol = 1e-4
    before = np.concatenate(smooth(d, method=method, tolerance=tol))  # type: ignore[arg-type]
    after = np.concatenate(smooth(moved(d, index, EPS * direction), method=method, tolerance=tol))  # type: ignore[arg-type]
    # Before the hairpin rule faded, 2e-6 across s = 1 moved the curve by 3.75 units.
    assert hausdorff(before, after) <= 1000 * EPS + 3 * tol


@given(near_hairpins())
def test_tangent_controls_move_a_little_across_the_hairpin_rule(
    case: tuple[Drawing, int, complex],
) -> None:
    d, index, direction = case
    q0 = tangent_controls(d)
    q1 = tangent_controls(moved(d, index, EPS * direction))
    assert np.nanmax(np.abs(q1 - q0)) <= 1000 * EPS


def test_the_issue_case_does_not_pop() -> None:
    """L(0,0), M(10s, 10), R(10,0), B(16,4): M moved by 2e-6 across s = 1."""

    def at(s: float) -> Drawing:
        rows = [(0, 0, "start"), (10 * s, 10, "smooth"), (10, 0, "smooth"), (16, 4, "end")]
        return Drawing.from_rows(rows)

    for method in ("analog", "analog_smooth", "analog_landed", "cubic"):
        a = np.concatenate(smooth(at(1 - 1e-7), method=method, tolerance=1e-5))
        b = np.concatenate(smooth(at(1 + 1e-7), method=method, tolerance=1e-5))
        assert hausdorff(a, b) < 1e-3, method
