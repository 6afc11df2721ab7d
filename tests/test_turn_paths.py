"""Type I without drawn paths: the keys' similarity interpolated evenly (SPEC section 4,
beyond the paper), the animator's ``turn``, and ``keep_size`` for paths out of step."""

from __future__ import annotations

import cmath
import json
import math
from pathlib import Path
from typing import Any

import jsonschema
import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from inbetweener import Drawing, DrawingError, MotionPath, Part, inbetween, smooth, type1, type2
from inbetweener.core.inbetween import Frames
from inbetweener.core.similarity import spiral, spiral_paths, turn_angle
from inbetweener.core.timing import Ease, ReadPoints
from inbetweener.formats.jsonio import FormatError
from inbetweener.scene import scene_from_json

from helpers import drawings

SCHEMA = Path(__file__).parent.parent / "src" / "inbetweener" / "data" / "scene.schema.json"


def far_apart(d: Drawing) -> tuple[int, int]:
    p = d.points
    dist = np.hypot(*(p[:, None, :] - p[None, :, :]).transpose(2, 0, 1))
    i, j = np.unravel_index(int(np.argmax(dist)), dist.shape)
    return int(i), int(j)


def as_z(d: Drawing) -> np.ndarray:
    return np.asarray(d.points[:, 0] + 1j * d.points[:, 1])


def from_z(d: Drawing, z: np.ndarray) -> Drawing:
    return d.with_points(np.c_[z.real, z.imag])


def closed_area(d: Drawing, *, smoothed: bool = False) -> float:
    """The area inside the drawing's closed strokes: of the polygons of their points (exact
    under a similarity), or of the smoothed curves."""
    lines = smooth(d, tolerance=0.02) if smoothed else [d.points[list(r)] for r in d.strokes]
    total = 0.0
    for k, line in enumerate(lines):
        if d.closed[k]:
            x, y = line[:, 0], line[:, 1]
            total += 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))
    return total


def circle(cx: float, cy: float, r: float, n: int) -> list[tuple[float, float, str]]:
    return [
        (
            cx + r * math.cos(2 * math.pi * i / n),
            cy + r * math.sin(2 * math.pi * i / n),
            "start" if i == 0 else "end" if i == n - 1 else "smooth",
        )
        for i in range(n)
    ]


def face() -> Drawing:
    """Five strokes: head, two eyes, nose, mouth."""
    rows = (
        circle(0, 0, 60, 12)
        + circle(-22, -15, 8, 6)
        + circle(22, -15, 8, 6)
        + [(0, -5, "start"), (-5, 12, "corner"), (3, 14, "end")]
        + [(-25, 30, "start"), (0, 40, "smooth"), (25, 30, "end")]
    )
    return Drawing.from_rows(rows, closed=[0, 1, 2])


@given(
    drawings(),
    st.floats(-179, 179, exclude_min=True, exclude_max=True),
    st.floats(0.5, 2),
    st.floats(-200, 200),
    st.floats(-200, 200),
    st.integers(2, 12),
    st.booleans(),
)
def test_without_paths_every_frame_is_the_keys_similarity_interpolated_evenly(
    d: Drawing, degrees: float, k: float, dx: float, dy: float, m1: int, eased: bool
) -> None:
    tip, base = far_apart(d)
    z = as_z(d)
    ref_a = z[tip] - z[base]
    assume(abs(ref_a) > 1.0)
    mult = k * cmath.exp(1j * math.radians(degrees))
    pivot = complex(dx, dy)
    e = from_z(d, pivot + mult * (z - pivot) + complex(dy, -dx))
    timing = Ease() if eased else None
    frames = type1(d, e, tip=tip, base=base, frames=m1, timing=timing)
    lam = timing.fractions(m1 - 1) if timing is not None else np.linspace(0, 1, m1)
    ez = as_z(e)
    centre_a, centre_b = (z[tip] + z[base]) / 2, (ez[tip] + ez[base]) / 2
    size = abs(ref_a) * 2 + float(np.abs(z).max()) + float(np.abs(ez).max())
    dist_a = np.abs(z[:, None] - z[None, :])
    far = dist_a > 1e-3 * dist_a.max()
    for j, f in enumerate(frames):
        # The truth: key A scaled by k^λ and turned by λθ, its reference centre on a line.
        step = k ** lam[j] * cmath.exp(1j * math.radians(degrees) * lam[j])
        centre = (1 - lam[j]) * centre_a + lam[j] * centre_b
        truth = centre + step * (z - centre_a)
        np.testing.assert_allclose(as_z(f), truth, rtol=0, atol=1e-9 * size)
        fz = as_z(f)
        ratio = np.abs(fz[:, None] - fz[None, :])[far] / dist_a[far]
        np.testing.assert_allclose(ratio, k ** lam[j], rtol=1e-9)
    np.testing.assert_allclose(frames[0].points, d.points, rtol=0, atol=1e-9 * size)
    np.testing.assert_allclose(frames[-1].points, e.points, rtol=0, atol=1e-9 * size)


@given(
    drawings(),
    st.floats(-179, 179, exclude_min=True, exclude_max=True),
    st.floats(0.5, 2),
    st.floats(-200, 200),
    st.floats(-200, 200),
    st.integers(2, 12),
)
def test_about_the_fixed_point_every_frame_is_the_keys_similarity_carried_evenly(
    d: Drawing, degrees: float, k: float, dx: float, dy: float, m1: int
) -> None:
    """``paths_about="fixed_point"``: frame λ is c + m^λ·(z − c) for the similarity
    z ↦ c + m·(z − c) carrying key A onto key B, whatever the turn and the pivot."""
    tip, base = far_apart(d)
    z = as_z(d)
    assume(abs(z[tip] - z[base]) > 1.0)
    mult = k * cmath.exp(1j * math.radians(degrees))
    pivot = complex(dx, dy)
    e = from_z(d, pivot + mult * (z - pivot))
    frames = type1(d, e, tip=tip, base=base, frames=m1, paths_about="fixed_point")
    lam = np.linspace(0, 1, m1)
    size = float(np.abs(z - pivot).max()) * 4 + 1.0
    for j, f in enumerate(frames):
        step = k ** lam[j] * cmath.exp(1j * math.radians(degrees) * lam[j])
        np.testing.assert_allclose(as_z(f), pivot + step * (z - pivot), rtol=0, atol=1e-8 * size)
    np.testing.assert_allclose(frames[-1].points, e.points, rtol=0, atol=1e-9 * size)


@given(st.floats(-1e-5, 1e-5), st.floats(-50, 50), st.floats(-50, 50), st.floats(0, 1))
def test_about_the_fixed_point_a_vanishing_turn_tends_to_the_straight_paths(
    radians: float, dx: float, dy: float, lam: float
) -> None:
    """The fixed point goes to infinity as the turn goes to 0: the paths stay finite and
    tend to the straight ones (no 0/0 near a pure translation)."""
    ta, ba = 10 + 3j, -7 - 2j
    m = cmath.exp(1j * radians)
    shift = complex(dx, dy)
    tb, bb = m * ta + shift, m * ba + shift
    tip, base = spiral_paths(ta, ba, tb, bb, [lam], about="fixed_point")
    assert np.isfinite(tip).all() and np.isfinite(base).all()
    bound = 1e-4 * (abs(shift) + 20) + 1e-9
    assert abs(tip[0] - ((1 - lam) * ta + lam * tb)) <= bound
    assert abs(base[0] - ((1 - lam) * ba + lam * bb)) <= bound


def test_about_the_fixed_point_a_whole_spin_has_no_fixed_point_and_moves_straight() -> None:
    tip, base = spiral_paths(1, -1, 11, 9, [0.5], turn=360, about="fixed_point")
    centre = spiral_paths(1, -1, 11, 9, [0.5], turn=360, about="centre")
    np.testing.assert_allclose(tip, centre[0])
    np.testing.assert_allclose(base, centre[1])


def test_a_half_turn_keeps_its_area_where_the_linear_blend_collapses() -> None:
    d = face()
    z = as_z(d)
    e = from_z(d, 40 + 10j - (z - 0))  # turned 180 degrees, moved
    auto = type1(d, e, tip=0, base=6, frames=13)
    lin = type1(d, e, tip=0, base=6, frames=13, method="linear")
    assert closed_area(auto[6]) == pytest.approx(closed_area(d), rel=1e-9)
    assert closed_area(lin[6], smoothed=True) < 1e-6 * closed_area(d, smoothed=True)


def test_a_figure_that_does_not_turn_moves_on_the_straight_paths() -> None:
    d = face()
    e = d.with_points(d.points + [35.0, -12.0])
    auto = type1(d, e, tip=0, base=6, frames=9, timing=Ease())
    tp = MotionPath(Drawing.from_rows([(*d.points[0], "start"), (*e.points[0], "end")]))
    bp = MotionPath(Drawing.from_rows([(*d.points[6], "start"), (*e.points[6], "end")]))
    drawn = type1(d, e, tip=0, base=6, frames=9, timing=Ease(), tip_path=tp, base_path=bp)
    np.testing.assert_allclose(auto.points, drawn.points, rtol=0, atol=1e-12)


def test_turn_chooses_the_way_round() -> None:
    d = face()
    z = as_z(d)
    e = from_z(d, z * cmath.exp(-0.5j * math.pi))  # a quarter turn clockwise (-90)
    ref = z[0] - z[6]

    def middle_angle(frames: Frames) -> float:
        fz = as_z(frames[4])
        return math.degrees(cmath.phase((fz[0] - fz[6]) / ref))

    assert middle_angle(type1(d, e, tip=0, base=6, frames=9)) == pytest.approx(-45)
    assert middle_angle(type1(d, e, tip=0, base=6, frames=9, turn=-90)) == pytest.approx(-45)
    # +270 is the long way: halfway is +135; +200 picks the nearest allowed turn, +270.
    assert middle_angle(type1(d, e, tip=0, base=6, frames=9, turn=270)) == pytest.approx(135)
    assert middle_angle(type1(d, e, tip=0, base=6, frames=9, turn=200)) == pytest.approx(135)
    long = type1(d, e, tip=0, base=6, frames=9, turn=270)
    for f in long:  # every frame the whole shape, at the key's size
        assert closed_area(f) == pytest.approx(closed_area(d), rel=1e-9)
    np.testing.assert_allclose(long[-1].points, e.points, atol=1e-9)
    # A full extra revolution: quarter-way through, the vector has turned 450/4 degrees.
    spin = type1(d, e, tip=0, base=6, frames=5, turn=-450)
    fz = as_z(spin[1])
    assert math.degrees(cmath.phase((fz[0] - fz[6]) / ref)) == pytest.approx(-112.5)


def test_turn_angle_and_spiral() -> None:
    assert turn_angle(1, 1j) == pytest.approx(math.pi / 2)
    assert turn_angle(1, -1) == pytest.approx(math.pi)  # half a turn: the positive way
    assert turn_angle(1, -1, turn=-180) == pytest.approx(-math.pi)
    assert turn_angle(1, 1j, turn=-270) == pytest.approx(-1.5 * math.pi)
    v = spiral(2, 8j, [0.0, 0.5, 1.0])
    assert v[0] == 2 and v[2] == 8j
    assert v[1] == pytest.approx(4 * cmath.exp(0.25j * math.pi))
    tip, base = spiral_paths(10, 0, -10 + 40j, 40j, [0.0, 0.5, 1.0])
    assert tip[0] == 10 and base[0] == 0 and tip[2] == -10 + 40j and base[2] == 40j
    assert (tip[1] + base[1]) / 2 == pytest.approx(20j)  # the centre goes straight
    assert tip[1] - base[1] == pytest.approx(10j)


def moving_pivot_paths(
    d: Drawing, degrees: float, shift: complex, points: int
) -> tuple[Drawing, MotionPath, MotionPath]:
    """The second key: ``d`` turned about a pivot that moves by ``shift``; the tip's
    (point 0) and base's (point 6) true paths drawn through ``points`` evenly spaced
    points."""
    z = as_z(d)
    theta = math.radians(degrees)

    def at(lam: float) -> np.ndarray:
        return np.asarray(lam * shift + np.exp(1j * lam * theta) * z)

    lams = np.linspace(0, 1, points)
    kinds = ["start"] + ["smooth"] * (points - 2) + ["end"]

    def drawn(i: int) -> MotionPath:
        pts = [at(lam)[i] for lam in lams]
        rows = [(p.real, p.imag, k) for p, k in zip(pts, kinds, strict=True)]
        return MotionPath(Drawing.from_rows(rows))

    return from_z(d, at(1.0)), drawn(0), drawn(6)


def test_keep_size_stops_paths_out_of_step_from_pulsing() -> None:
    d = face()
    e, tp, bp = moving_pivot_paths(d, 120, 100 + 0j, 5)
    kw = {"tip": 0, "base": 6, "tip_path": tp, "base_path": bp, "frames": 13}
    pulsing = type1(d, e, **kw)  # type: ignore[arg-type]
    kept = type1(d, e, keep_size=True, **kw)  # type: ignore[arg-type]
    key = closed_area(d)
    # The drawn paths' timings disagree: the curves shrink (by the smoothed areas).
    assert closed_area(pulsing[6], smoothed=True) < 0.8 * closed_area(d, smoothed=True)
    for j in range(13):
        assert closed_area(kept[j]) == pytest.approx(key, rel=1e-9)
        # Direction and base from the drawn paths.
        kz, pz = as_z(kept[j]), as_z(pulsing[j])
        assert kz[6] == pytest.approx(pz[6], abs=1e-9)
        assert cmath.phase((kz[0] - kz[6]) / (pz[0] - pz[6])) == pytest.approx(0, abs=1e-12)
    np.testing.assert_allclose(kept[-1].points, e.points, atol=1e-9)
    # With a change of size, the size goes log-linearly: area 4^λ at λ = 1/2 is 2.
    big = e.with_points(e.points * 2.0)
    tp2 = MotionPath(tp.drawing.with_points(tp.drawing.points * np.linspace(1, 2, 5)[:, None]))
    bp2 = MotionPath(bp.drawing.with_points(bp.drawing.points * np.linspace(1, 2, 5)[:, None]))
    grown = type1(d, big, tip=0, base=6, tip_path=tp2, base_path=bp2, frames=13, keep_size=True)
    assert closed_area(grown[6]) == pytest.approx(2 * key, rel=1e-9)


def test_keep_size_changes_nothing_on_paths_made_from_the_keys() -> None:
    d = face()
    e = from_z(d, (as_z(d) - 20) * 1.5 * cmath.exp(2j) + 70j)
    a = type1(d, e, tip=0, base=6, frames=7)
    b = type1(d, e, tip=0, base=6, frames=7, keep_size=True)
    np.testing.assert_allclose(a.points, b.points, rtol=0, atol=1e-9)


def arm(bend_degrees: float, lift_degrees: float, *, about: float = 0.0) -> Drawing:
    """An upper arm (points 0-2, shoulder 0 to elbow 2) and a forearm (points 2-5, elbow to
    hand), the upper arm lifted about its point at ``about`` (0: the shoulder) and the
    forearm bent at the elbow."""
    upper = np.array([0, 30, 60], dtype=complex)
    fore = 60 + np.array([0, 15, 30, 45], dtype=complex)[1:]
    lift = cmath.exp(1j * math.radians(lift_degrees))
    bend = cmath.exp(1j * math.radians(bend_degrees))
    z = about + (np.concatenate([upper, 60 + (fore - 60) * bend]) - about) * lift + (100 + 50j)
    kinds = ["start", "corner", "corner", "smooth", "smooth", "end"]
    return Drawing.from_rows([(p.real, p.imag, k) for p, k in zip(z, kinds, strict=True)])


def test_an_elbow_bends_evenly_about_the_joint_it_shares_with_its_parent() -> None:
    # The upper arm's paths drawn (the shoulder still, the elbow on its arc); the forearm's
    # hand has none: it turns evenly about the elbow, which follows the upper arm.
    a, b = arm(0, 0), arm(60, 20)
    lam = np.linspace(0, 1, 5)
    elbow = 100 + 50j + 60 * np.exp(1j * np.radians(20) * lam)
    parts = [
        Part(0, 5, tip=2, base=0, tip_path=np.c_[elbow.real, elbow.imag],
             base_path=np.tile([100.0, 50.0], (5, 1))),
        Part(2, 5, tip=5, base=2, parent=0),
    ]  # fmt: skip
    frames = inbetween(a, b, parts=parts, frames=5)
    for j, f in enumerate(frames):
        np.testing.assert_allclose(f.points, arm(60 * lam[j], 20 * lam[j]).points, atol=1e-9)
    # No paths at all: the upper arm turns about its own centre, the forearm about the elbow.
    a, b = arm(0, 0, about=30), arm(60, 20, about=30)
    parts = [Part(0, 5, tip=2, base=0), Part(2, 5, tip=5, base=2, parent=0)]
    frames = inbetween(a, b, parts=parts, frames=5)
    for j, f in enumerate(frames):
        truth = arm(60 * lam[j], 20 * lam[j], about=30)
        np.testing.assert_allclose(f.points, truth.points, atol=1e-9)


def test_keep_size_on_a_nested_part_keeps_its_joint_and_its_length() -> None:
    # The hand's path drawn straight (too short a way for a bend of 90°): without keep_size
    # the forearm shrinks; with it the forearm keeps its length and stays on the elbow.
    a, b = arm(0, 0), arm(90, 20)
    lam = np.linspace(0, 1, 5)
    elbow = 100 + 50j + 60 * np.exp(1j * np.radians(20) * lam)
    hand = (1 - lam)[:, None] * a.points[5] + lam[:, None] * arm(90, 0).points[5]
    parts = [
        Part(0, 5, tip=2, base=0, tip_path=np.c_[elbow.real, elbow.imag],
             base_path=np.tile([100.0, 50.0], (5, 1))),
        Part(2, 5, tip=5, base=2, tip_path=hand, parent=0),
    ]  # fmt: skip
    for keep in (False, True):
        frames = inbetween(a, b, parts=parts, frames=5, keep_size=keep)
        lengths = [abs(as_z(f)[5] - as_z(f)[2]) for f in frames]
        if keep:
            np.testing.assert_allclose(lengths, 45.0, rtol=1e-9)
        else:
            assert min(lengths) < 0.8 * 45.0
        for j, f in enumerate(frames):  # the elbow where the upper arm puts it
            assert as_z(f)[2] == pytest.approx(elbow[j], abs=1e-9)


def test_refusals_name_the_part() -> None:
    d = face()
    e = from_z(d, as_z(d) * 1j)
    with pytest.raises(DrawingError, match="part 0: tip_path is missing"):
        type2(d, tip=0, base=6, tip_path=None, base_path=np.zeros((3, 2)))  # type: ignore[arg-type]
    with pytest.raises(DrawingError, match="read-points timing"):
        type1(d, e, tip=0, base=6, frames=4, timing=ReadPoints())
    shared = [Part(0, 6, tip=0, base=6), Part(6, 11, tip=6, base=11)]
    with pytest.raises(DrawingError, match=r"point 6 is a representative point.*draw its path"):
        inbetween(d, e, parts=shared, frames=4)
    with pytest.raises(DrawingError, match="give the number of frames"):
        type1(d, e, tip=0, base=6)


def turned_scene(**shot: Any) -> dict[str, Any]:
    """A version 2 scene: the face and its copy turned a quarter clockwise about (200, 150),
    one Type I shot of 9 frames with a part over the whole face and no paths."""
    d = face()
    z = as_z(d) + 200 + 150j
    e = from_z(d, 200 + 150j + (z - 200 - 150j) * -1j)

    def rows(x: Drawing) -> list[list[Any]]:
        return [[float(p[0]), float(p[1]), k] for p, k in zip(x.points, x.kinds, strict=True)]

    part = {"first": 0, "last": len(d) - 1, "tip": 0, "base": 6}
    return {
        "format": "inbetweener/scene",
        "version": 2,
        "drawings": {
            "a": {"points": rows(from_z(d, z)), "closed": [0, 1, 2]},
            "b": {"points": rows(e), "closed": [0, 1, 2]},
        },
        "layers": [
            {
                "name": "face",
                "shots": [
                    {"kind": "type1", "keys": ["a", "b"], "frames": 9, "parts": [part], **shot}
                ],
            }
        ],
    }


def test_a_scene_without_paths_turns_its_figure_and_takes_the_turn_it_is_given() -> None:
    ref = as_z(face())[0] - as_z(face())[6]

    def middle(doc: dict[str, Any]) -> tuple[float, float]:
        jsonschema.validate(doc, json.loads(SCHEMA.read_text()))
        f = scene_from_json(doc, source="s.json").frame(4).layers[0].drawing
        fz = as_z(f)
        return math.degrees(cmath.phase((fz[0] - fz[6]) / ref)), closed_area(f)

    area = closed_area(face())
    angle, size = middle(turned_scene())
    assert angle == pytest.approx(-45) and size == pytest.approx(area, rel=1e-9)
    angle, size = middle(turned_scene(turn=270))
    assert angle == pytest.approx(135) and size == pytest.approx(area, rel=1e-9)
    doc = turned_scene(turn=270)
    doc["layers"][0]["shots"][0]["parts"][0]["turn"] = -90  # the part's own wins
    assert middle(doc)[0] == pytest.approx(-45)
    angle, size = middle(turned_scene(keep_size=True, method="similarity"))
    assert angle == pytest.approx(-45)
    linear = scene_from_json(turned_scene(method="linear"), source="s.json")
    assert closed_area(linear.frame(4).layers[0].drawing) < 0.6 * area
    with pytest.raises(FormatError, match=r"layers\[0\]\.shots\[0\]\.turn: 2 turns given for 1"):
        scene_from_json(turned_scene(turn=[90, 90]), source="s.json")
