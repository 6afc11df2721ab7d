"""The line a person sees (issue 18): no hook at a smooth point, no pop when a point moves."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from inbetweener import METHODS, Drawing, smooth, tangent_controls
from inbetweener.core.curves import (
    LANDING_BEND,
    landed_weights,
    landing,
    landing_bend,
    start_curvature,
)
from inbetweener.core.joints import LANDED_FRONT, shared_triangles
from inbetweener.core.measure import Bending, visible_turns
from inbetweener.core.smooth import landed_bends
from inbetweener.scene import load_scene, scene_from_json

from helpers import drawings, hausdorff, point_to_polyline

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
        for bending in ("local", "away"):
            turns = visible_turns(layer.drawing, method=layer.styles[0].curve, bending=bending)
            assert len(turns) == 4
            assert max(t.excess for t in turns) <= 2.0, (radius, bending, turns)
            # The paper's response hooks into every point: the measure sees it.
            paper = visible_turns(layer.drawing, method="analog", bending=bending)
            assert min(t.excess for t in paper) > 20.0


def ellipse_polyline(a: float, b: float, n: int = 2001) -> Drawing:
    """An exact ellipse (semi-axes a up, b across), densely sampled, as smooth points."""
    th = np.linspace(0.0, 2.0 * math.pi, n)[:-1]
    rows = [(b * math.sin(v), -a * math.cos(v), "smooth") for v in th]
    rows[0], rows[-1] = (*rows[0][:2], "start"), (*rows[-1][:2], "end")
    return Drawing.from_rows(rows, closed=[0])


def test_the_local_bending_reads_a_true_curve_as_smooth_where_3_units_away_does_not() -> None:
    """At the end of the long axis of an exact 9 x 6 ellipse (radius of curvature 4, as
    Pip's eyes in examples/wave.json) the curve's own bending 3 units away is much less
    than at the point: the issue's first reading scores the true curve 4.1 degrees."""
    d = ellipse_polyline(9.0, 6.0)
    vertex = {
        b: next(t for t in visible_turns(d, method="polyline", bending=b) if t.point == 0)
        for b in ("local", "away")
    }
    assert vertex["away"].excess > 3.5
    assert abs(vertex["local"].excess) < 1.0
    # On an exact circle both read nothing.
    for b in ("local", "away"):
        ring = visible_turns(ellipse_polyline(6.0, 6.0), method="polyline", bending=b)
        assert max(abs(t.excess) for t in ring) < 0.05


def test_pips_elbow_is_rounded_not_folded() -> None:
    """examples/wave.json, frame index 16, point 53: the shared tangents meet 1.6 px past the
    elbow; analog_smooth folds there, the default rounds it."""
    frame = list(load_scene(EXAMPLES / "wave.json").frames())[16]
    drawing = frame.layers[0].drawing
    cases: tuple[tuple[Bending, float], ...] = (("local", 15.0), ("away", 20.0))
    for bending, folded in cases:
        elbow = {m: next(t for t in visible_turns(drawing, method=m, bending=bending)
                         if t.point == 53) for m in ("analog_smooth", "analog_landed")}  # fmt: skip
        assert elbow["analog_smooth"].excess > folded
        assert abs(elbow["analog_landed"].excess) <= 2.5, (bending, elbow)
        assert elbow["analog_landed"].turn < 0.5 * elbow["analog_smooth"].turn


def test_analog_landed_shows_no_turn_over_every_example() -> None:
    """The largest visible turn over every 4th frame of the examples with typed points
    (benchmarks/bench_kinks.py measures every frame): within the 2 degrees of issue 18."""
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
    assert worst["analog_landed"] <= 2.0  # 4.7 with the parabola landing at weight 0.5
    assert worst["analog_smooth"] > 10.0


# -- curvature continuity: the landing meets the next segment with its curvature ---------


def circle_curvature(z0: complex, z1: complex, z2: complex) -> float:
    """Signed curvature of the circle through three points."""
    u, v = z1 - z0, z2 - z1
    return float(2.0 * (u.real * v.imag - u.imag * v.real) / (abs(u) * abs(v) * abs(z2 - z0)))


@st.composite
def rough_rings(draw: st.DrawFn) -> Drawing:
    """A closed stroke of 5 to 9 smooth points near a circle (radius 3 to 200)."""
    n = draw(st.integers(5, 9))
    r = draw(st.floats(3.0, 200.0))
    jitter = st.floats(-0.12, 0.12)
    rows = []
    for k in range(n):
        a = 2 * math.pi * (k + draw(jitter)) / n
        rr = r * (1.0 + draw(jitter))
        rows.append((rr * math.cos(a), rr * math.sin(a), "smooth"))
    rows[0], rows[-1] = (*rows[0][:2], "start"), (*rows[-1][:2], "end")
    return Drawing.from_rows(rows, closed=[0])


@settings(max_examples=20, deadline=None)
@given(rough_rings())
def test_analog_landed_is_curvature_continuous_at_its_smooth_points(d: Drawing) -> None:
    """Read off the drawn polyline: the circles through the point and two samples a short
    arc before it, and after it, have (nearly) one curvature; analog_smooth's hook does not."""
    size = float(np.ptp(d.points, axis=0).max())

    def jumps(method: str) -> list[float]:
        line = smooth(d, method=method, tolerance=1e-9 * size)[0]  # type: ignore[arg-type]
        z = line[:, 0] + 1j * line[:, 1]
        s = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(z)))])
        h = 5e-4 * size

        def at(v: float) -> complex:
            v %= s[-1]
            return complex(np.interp(v, s, z.real), np.interp(v, s, z.imag))

        out = []
        for p in d.points:
            here = s[int(np.flatnonzero(z == complex(*p))[0])]
            before = circle_curvature(at(here - 2 * h), at(here - h), at(here))
            after = circle_curvature(at(here), at(here + h), at(here + 2 * h))
            out.append(abs(before - after) * size)
        return out

    # A segment between one triangle and two is a blend of both curves (joints.py); its
    # neighbour lands with the curvature of the two-triangle one, so there the curvature is
    # continuous only nearly (README): such joints are left out, and those where the next
    # segment leaves more than LANDING_BEND times as curved as the landing's parabola.
    shared = shared_triangles(d, front=LANDED_FRONT)
    band = (shared.weight > 0.0) & (shared.weight < 1.0)
    tri = shared.triangles
    n = len(d)
    matched = np.ones(n, dtype=bool)
    for row in range(len(tri.p1)):
        nxt = (row + 1) % len(tri.p1)
        bend = landing_bend(tri.p1[row : row + 1], tri.q[row : row + 1], tri.p2[row : row + 1],
                            start_curvature(tri.p1[nxt : nxt + 1], tri.q[nxt : nxt + 1],
                                            tri.p2[nxt : nxt + 1]))  # fmt: skip
        if abs(bend[0]) >= LANDING_BEND:
            matched[(shared.segment[row] + 1) % n] = False
    clear = matched & ~(band | np.roll(band, 1))  # segment k leaves point k, k - 1 arrives
    landed = np.array(jumps("analog_landed"))[clear]
    # In units of 1/size; the ring's own curvature is about 2. (The response leaves its
    # start with a curvature that changes like the square root of the arc: the circles
    # read it a few percent off, less the closer they are: 0.26, 0.17, 0.09 at the worst
    # joint seen, for arcs of 2e-3, 5e-4 and 1e-4 of the size.)
    assert landed.size == 0 or landed.max() < 0.25, landed
    assert max(jumps("analog_smooth")) > 1.0


def test_the_landing_is_curvature_continuous_at_its_switch_and_lands_as_asked() -> None:
    land = landing()
    p1, q, p2 = np.array([0j]), np.array([3.0 + 0.5j]), np.array([4.0 + 3.0j])
    eps = 1e-4

    def curvature(t: float, bend: float) -> float:
        ts = np.array([t - eps, t, t + eps])
        a, b, k = landed_weights(ts, land=land)
        z = p2 + a * (p1 - p2) + b * (q - p2) + (bend - 1.0) * k * (p1 - p2)
        return circle_curvature(z[0], z[1], z[2])

    for wanted in (-0.2, 0.0, 0.05, 0.3):
        bend = float(landing_bend(p1, q, p2, np.array([wanted]), land=land)[0])
        t = land.t_switch
        assert abs(curvature(t - 2 * eps, bend) - curvature(t + 2 * eps, bend)) < 1e-3
        assert abs(curvature(t + 1.0 - 2 * eps, bend) - wanted) < 1e-2 * max(1.0, abs(wanted))
    # The response leaves P1 with start_curvature.
    a, b, _ = landed_weights(np.array([1e-3, 2e-3, 3e-3]), land=land)
    z = p2 + a * (p1 - p2) + b * (q - p2)
    near = circle_curvature(complex(p1[0]), z[0], z[2])
    assert abs(near - start_curvature(p1, q, p2)[0]) < 1e-2 * abs(near)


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


@settings(max_examples=40)
@given(near_hairpins(), st.sampled_from(METHODS))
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


def test_one_triangle_or_two_is_a_fade_not_a_switch() -> None:
    """A neighbour dragged through analog_smooth's rule (one triangle on the shared
    tangents' meet, or two where the meet nears an end): the curve moves evenly. Before the
    fade, the curve jumped by 4.9 units at y = -6.715 in this family."""

    def at(y: float) -> Drawing:
        return Drawing.from_rows([(0, 0, "start"), (10, 0, "smooth"), (20, y, "smooth"),
                                  (25, 12, "end")])  # fmt: skip

    ys = np.linspace(-7.0, -6.4, 61)
    tol = 2e-3
    for method in ("analog_smooth", "analog_landed"):
        lines = [np.concatenate(smooth(at(y), method=method, tolerance=tol)) for y in ys]
        steps = [hausdorff(a, b) for a, b in itertools.pairwise(lines)]
        assert max(steps) < 25 * (ys[1] - ys[0]) + 3 * tol, (method, max(steps))


@settings(max_examples=30, deadline=None)
@given(drawings(max_strokes=2, max_points=5), st.floats(1e-3, 1.0))
def test_analog_landed_is_within_tolerance_of_its_exact_curve(d: Drawing, tol: float) -> None:
    """The sampler's bound on the landing's bending keeps every chord within tolerance."""
    shared = shared_triangles(d, front=LANDED_FRONT)
    assume(not np.any((shared.weight > 0) & (shared.weight < 1)))  # a blend: test_smooth
    tri = shared.triangles
    bend = landed_bends(tri.p1, tri.q, tri.p2, tri.last_in_stroke)
    land = landing()
    # Dense where the response moves fast (small t), and evenly over the landing.
    t = np.concatenate([land.t_switch * np.linspace(0, 1, 500) ** 2,
                        land.t_switch + np.linspace(0, 1, 500)])  # fmt: skip
    a, b, k = landed_weights(t, land=land)
    rows = zip(tri.p1, tri.q, tri.p2, bend, strict=True)
    ref = np.concatenate([z2 + a * (z1 - z2) + b * (zq - z2) + (bk - 1.0) * k * (z1 - z2)
                          for z1, zq, z2, bk in rows])  # fmt: skip
    ref_xy = np.stack([ref.real, ref.imag], axis=1)
    line = np.concatenate(smooth(d, method="analog_landed", tolerance=tol))
    assert point_to_polyline(ref_xy, line).max() <= tol
