"""3D from a clay model: lifting, turning, projecting, hiding (issue 6)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from inbetweener import Drawing, smooth
from inbetweener.formats.jsonio import FormatError
from inbetweener.scene import load_scene, scene_from_json
from inbetweener.surface import (
    Projected,
    Surface,
    SurfaceError,
    View,
    project_features,
    rotation,
    silhouette,
)
from inbetweener.surface.contours import signed_area

from helpers import point_to_polyline

EXAMPLES = Path(__file__).parent.parent / "examples"
FRONT = View((320.0, 240.0), 100.0)


def eye(cx: float, cy: float, r: float = 0.15, n: int = 10) -> list[tuple[float, float, str]]:
    rows = []
    for i in range(n):
        a = 2 * math.pi * i / n
        x, y = 320 + 100 * (cx + r * math.cos(a)), 240 - 100 * (cy + r * math.sin(a))
        rows.append((x, y, "start" if i == 0 else "end" if i == n - 1 else "smooth"))
    return rows


def face() -> Drawing:
    mouth = [(280.0, 280.0, "start"), (320.0, 292.0, "smooth"), (360.0, 280.0, "end")]
    return Drawing.from_rows(eye(-0.45, 0.3) + eye(0.45, 0.3) + mouth, closed=[0, 1])


def test_frontal_orthographic_view_reproduces_the_frontal_drawing() -> None:
    d = face()
    proj = project_features(d, Surface.ellipsoid(1, 1, 1), FRONT, frontal=FRONT)
    lines = smooth(d, tolerance=0.25)
    assert len(proj.runs) == len(lines)
    for run, line in zip(proj.runs, lines, strict=True):
        # The run is the smoothed frontal curve, finely resampled: same points, same path.
        assert point_to_polyline(line, run).max() < 1e-9
        assert point_to_polyline(run, line).max() < 1e-9
        np.testing.assert_allclose(run[[0, -1]], line[[0, -1]], atol=1e-9)
    assert proj.run_closed == [True, True, False]


def test_a_quarter_turn_hides_the_far_side() -> None:
    d = face()
    turned = View((320.0, 240.0), 100.0, yaw=90.0)
    proj = project_features(d, Surface.ellipsoid(1, 1, 1), turned, frontal=FRONT)
    # Turning the head by +90° about the vertical axis shows its left (x < 0) side.
    assert 0 in proj.run_feature
    assert 1 not in proj.run_feature
    # The mouth is cut in the middle of the face: only its x < 0 half is drawn.
    mouth_runs = [r for r, s in zip(proj.runs, proj.run_feature, strict=True) if s == 2]
    assert len(mouth_runs) == 1


def test_cuts_fall_on_the_spheres_analytic_terminator() -> None:
    line = Drawing.from_rows(
        [(320 - 90, 240, "start"), (320, 240, "smooth"), (320 + 90, 240, "end")]
    )
    for yaw in (30.0, 40.0, 65.0):  # cos(yaw) < 0.9: the line reaches the terminator
        view = View((320.0, 240.0), 100.0, yaw=yaw)
        proj = project_features(
            line, Surface.ellipsoid(1, 1, 1), view, frontal=FRONT, outline=False
        )
        assert len(proj.runs) == 1
        # On the sphere the curve turns away where x = cos(yaw): seen from the turned view
        # that is the limb, at x' = 1 (one radius right of the centre).
        end = proj.runs[0][-1] if proj.runs[0][-1, 0] > proj.runs[0][0, 0] else proj.runs[0][0]
        assert end[0] == pytest.approx(320 + 100.0, abs=0.6)
        assert end[1] == pytest.approx(240.0, abs=1e-6)


def test_the_outline_of_a_sphere_is_a_circle_from_any_direction() -> None:
    for yaw, pitch in ((0, 0), (50, 20), (90, -40)):
        view = View((320.0, 240.0), 100.0, yaw=yaw, pitch=pitch)
        proj = project_features(face(), Surface.ellipsoid(1, 1, 1), view, frontal=FRONT)
        assert proj.outline is not None
        r = np.hypot(proj.outline[:, 0] - 320, proj.outline[:, 1] - 240)
        np.testing.assert_allclose(r, 100.0, atol=1.5)


angles = st.floats(-180, 180)


@given(angles, angles, angles)
def test_projection_commutes_with_rotations(yaw: float, pitch: float, roll: float) -> None:
    rng = np.random.default_rng(7)
    p = rng.normal(size=(20, 3))
    turned = View((0.0, 0.0), 1.0, yaw=yaw, pitch=pitch, roll=roll).project(p)
    frontal = View((0.0, 0.0), 1.0).project(p @ rotation(yaw, pitch, roll).T)
    np.testing.assert_allclose(turned, frontal, atol=1e-9)
    # A roll turns the projected picture about the view's centre.
    base = View((0.0, 0.0), 1.0, yaw=yaw, pitch=pitch).project(p)
    rolled = View((0.0, 0.0), 1.0, yaw=yaw, pitch=pitch, roll=roll).project(p)
    z = (base[:, 0] - 1j * base[:, 1]) * np.exp(1j * math.radians(roll))
    np.testing.assert_allclose(rolled, np.c_[z.real, -z.imag], atol=1e-9)


def test_a_fitted_surface_reproduces_its_samples() -> None:
    rng = np.random.default_rng(3)
    xy = rng.uniform(-0.7, 0.7, size=(40, 2))
    z = 1.0 - 0.5 * (xy[:, 0] ** 2 + xy[:, 1] ** 2) + 0.1 * xy[:, 0]
    fitted = Surface.fit(np.c_[xy, z])
    np.testing.assert_allclose(fitted.height(xy[:, 0], xy[:, 1]), z, atol=1e-8)
    with pytest.raises(SurfaceError, match="3 given; a thin-plate fit needs at least 6"):
        Surface.fit(np.c_[xy[:3], z[:3]])
    with pytest.raises(SurfaceError, match="lie on one line"):
        Surface.fit(np.c_[np.linspace(0, 1, 8), np.linspace(0, 1, 8), np.ones(8)])


def test_bad_surfaces_are_clear_errors() -> None:
    with pytest.raises(SurfaceError, match="unknown name 'w'"):
        Surface.expression("sqrt(1 - x*x - w)")
    with pytest.raises(SurfaceError, match="Attribute is not allowed"):
        Surface.expression("x.__class__")
    small = Surface.ellipsoid(0.2, 0.2, 0.2)
    with pytest.raises(SurfaceError, match="is off the surface"):
        project_features(face(), small, FRONT, frontal=FRONT)


def test_expression_surfaces_and_perspective() -> None:
    dome = Surface.expression("sqrt(max(1 - x*x - y*y, 0)) + 0*x", extent=(1, 1))
    view = View((320.0, 240.0), 100.0, yaw=30, projection="perspective", distance=4.0)
    proj = project_features(face(), dome, view, frontal=FRONT)
    ortho = project_features(face(), dome, View((320.0, 240.0), 100.0, yaw=30), frontal=FRONT)
    assert len(proj.runs) >= 2
    # Perspective enlarges what is nearer the camera: the near eye is bigger.
    near = next(r for r, s in zip(proj.runs, proj.run_feature, strict=True) if s == 0)
    near_o = next(r for r, s in zip(ortho.runs, ortho.run_feature, strict=True) if s == 0)
    assert np.ptp(near[:, 1]) > np.ptp(near_o[:, 1])


def test_turn_shot_errors_are_located() -> None:
    doc = {
        "drawings": {"face": {"points": [[300, 240, "start"], [340, 240, "end"]]}},
        "shots": [
            {"kind": "turn", "surface": {"expression": "1 - x.y"}, "features": "face", "frames": 3}
        ],
    }
    with pytest.raises(FormatError, match=r"shots\[0\]\.surface: .*Attribute is not allowed"):
        scene_from_json(doc, source="s.json")
    doc["shots"][0]["surface"] = {"samples": [[0, 0, 1], [1, 0, 1]]}  # type: ignore[index]
    with pytest.raises(
        FormatError, match=r"shots\[0\]\.surface\.samples: list should have at least 6 items"
    ):
        scene_from_json(doc, source="s.json")
    doc["shots"][0]["surface"] = "sphere"  # type: ignore[index]
    doc["shots"][0]["tracks"] = {"spin": {"keys": [[0, 1]]}}  # type: ignore[index]
    with pytest.raises(
        FormatError,
        match=r"tracks\.spin: expected 'yaw', 'pitch', 'roll', 'x', 'y', 'scale' or 'distance'",
    ):
        scene_from_json(doc, source="s.json")


def test_head_turn_example_hides_and_shows_the_eyes() -> None:
    scene = load_scene(EXAMPLES / "head_turn.json")
    assert scene.frame_count == 48
    layers = [scene.frame(j).layers[0] for j in range(36)]
    # Closed strokes with ink: a closed feature partly hidden adds a closed fill without ink.
    whole = [
        sum(c and st.width > 0 for c, st in zip(la.drawing.closed, la.styles, strict=True))
        for la in layers
    ]
    # Facing us, the outline and all five closed features (eyes, pupils, lips) are whole;
    # turned away, the far eye and pupil are hidden or cut.
    assert whole[18] == 6
    assert whole[0] < 6 and whole[35] < 6


def test_a_nose_hides_what_is_behind_it() -> None:
    """Beyond the back-face test: a part of the head in front of another hides it."""
    nose = Surface.expression(
        "sqrt(max(1 - x*x - y*y, 0)) + 0.6*exp(-(x*x + y*y)/0.0288)", extent=(1, 1)
    )
    cheek = Drawing.from_rows([(320 + 45, 240, "start"), (320 + 55, 240, "end")])
    view = View((320.0, 240.0), 100.0, yaw=50.0)
    behind = project_features(cheek, nose, view, frontal=FRONT, outline=False)
    assert behind.runs == []  # the cheek faces us, but the nose is in the way
    plain = project_features(cheek, Surface.ellipsoid(1, 1, 1), view, frontal=FRONT, outline=False)
    assert len(plain.runs) == 1
    # Turned the other way, nothing is in front of the cheek.
    other = View((320.0, 240.0), 100.0, yaw=-50.0)
    assert len(project_features(cheek, nose, other, frontal=FRONT, outline=False).runs) == 1


@pytest.mark.parametrize(
    ("yaw", "pitch", "projection"),
    [
        (0, 0, "orthographic"),
        (50, 20, "orthographic"),
        (90, -40, "orthographic"),
        (5, 0, "orthographic"),
        (160, 70, "orthographic"),
        (0, 0, "perspective"),
        (30, 10, "perspective"),
        (89, 0, "perspective"),
        (-120, -35, "perspective"),
    ],
)
def test_a_spheres_outline_is_its_true_rim_within_a_thousandth(
    yaw: float, pitch: float, projection: str
) -> None:
    """The contour generator, not a hull of samples: every point of the outline, and the
    middle of every chord between two, within 0.1% of the sphere's projected radius."""
    view = View((320.0, 240.0), 100.0, yaw=yaw, pitch=pitch, projection=projection, distance=4.0)  # type: ignore[arg-type]
    outline = silhouette(Surface.ellipsoid(1, 1, 1), view).outline
    assert outline is not None
    # In perspective from a distance D the rim seen is the tangent cone's: r·D/√(D² − r²).
    radius = 100.0 if projection == "orthographic" else 100.0 * 4.0 / math.sqrt(15.0)
    middles = 0.5 * (outline[1:] + outline[:-1])
    for pts in (outline, middles):
        r = np.hypot(pts[:, 0] - 320.0, pts[:, 1] - 240.0)
        np.testing.assert_allclose(r, radius, rtol=1e-3)
    # It goes round once.
    assert abs(signed_area(outline)) == pytest.approx(math.pi * radius**2, rel=2e-3)


NOSE = "sqrt(max(1 - x*x - y*y, 0)) + 0.6*exp(-(x*x + y*y)/0.0288)"


def test_a_nose_shows_in_profile() -> None:
    """Turned by 90°, the outline follows the nose out and back: 1.6 radii at its tip, and
    close to the sphere just beside it (a convex hull would bridge from the tip to the
    sphere, over the hollow)."""
    nose = Surface.expression(NOSE, extent=(1, 1))
    view = View((320.0, 240.0), 100.0, yaw=90.0)
    outline = silhouette(nose, view).outline
    plain = silhouette(Surface.ellipsoid(1, 1, 1), view).outline
    assert outline is not None and plain is not None
    x, y = (outline[:, 0] - 320.0) / 100.0, (240.0 - outline[:, 1]) / 100.0
    # Seen from −x, the nose (towards +z) is on the picture's left.
    tip = x[np.abs(y) < 0.02].min()
    assert tip == pytest.approx(-1.6, abs=0.01)
    beside = np.abs(np.abs(y) - 0.3) < 0.02
    assert -1.1 < x[beside & (x < 0)].min() < -0.95
    # The plain sphere has no bump: its outline is the unit circle there.
    px = (plain[:, 0] - 320.0) / 100.0
    assert px.min() == pytest.approx(-1.0, abs=1e-3)


def test_the_outline_of_a_turned_head_is_smooth() -> None:
    """No corners where the contour runs into the rim (the crown and the chin): the outline
    of the egg-shaped head turns by little from one point to the next."""
    head = Surface.head()
    for yaw in (-75.0, -22.0, 5.0, 40.0):
        outline = silhouette(head, View((320.0, 250.0), 160.0, yaw=yaw, pitch=-6.0)).outline
        assert outline is not None
        d = np.diff(outline, axis=0)
        d = d[np.hypot(*d.T) > 1e-6]
        turn = np.angle((d[1:, 0] + 1j * d[1:, 1]) / (d[:-1, 0] + 1j * d[:-1, 1]))
        assert np.abs(np.degrees(turn)).max() < 12.0, yaw


def lips() -> Drawing:
    rows = []
    for i in range(12):
        a = 2 * math.pi * i / 12
        x, y = 320 + 100 * (-0.1 + 0.45 * math.cos(a)), 240 - 100 * (-0.45 + 0.15 * math.sin(a))
        rows.append((x, y, "start" if i == 0 else "end" if i == 11 else "smooth"))
    return Drawing.from_rows(rows, closed=[0])


def filled_area(proj: Projected) -> float:
    """The area filled for stroke 0: its closed run (the fill-only ring of its visible
    part, or the stroke itself seen whole)."""
    rings = [r for r, c in zip(proj.runs, proj.run_closed, strict=True) if c]
    assert len(rings) <= 1
    return abs(signed_area(rings[0])) if rings else 0.0


def test_a_partly_hidden_closed_feature_fills_its_visible_part() -> None:
    """Lips turning away over the limb: in every view part of them shows, their visible
    part is filled (a ring without ink, before the inked runs), inside the head's outline;
    and the filled area shrinks smoothly, with no jump, as the head turns."""
    sphere = Surface.ellipsoid(1, 1, 1)
    areas = []
    for yaw in np.arange(0.0, 170.0, 1.0):
        proj = project_features(lips(), sphere, View((320.0, 240.0), 100.0, yaw=yaw), frontal=FRONT)
        areas.append(filled_area(proj))
        visible = [r for r, ink in zip(proj.runs, proj.run_ink, strict=True) if ink]
        if visible and not proj.run_closed[-1]:
            # Partly hidden: one fill ring, first, without ink.
            assert proj.run_ink[0] is False and proj.run_closed[0] is True
            assert proj.outline is not None
            ring = proj.runs[0]
            r = np.hypot(ring[:, 0] - 320.0, ring[:, 1] - 240.0)
            assert r.max() <= 100.0 * (1 + 1e-3)
    a = np.array(areas)
    assert a[0] > 0 and a[-1] == 0
    jumps = np.abs(np.diff(a))
    # A degree of turn changes the area by a few percent at most, and steadily: no step
    # where the lips would flash between filled and empty.
    assert jumps.max() < 0.05 * a.max()
    assert np.all(np.diff(a) <= 0.01 * a.max())  # it only shrinks (up to a hair)
    second = np.abs(np.diff(a, 2))
    assert second.max() < 0.02 * a.max()


def test_a_turn_shot_renders_the_fill_of_a_partly_hidden_feature() -> None:
    """Through the scene compiler: the fill ring becomes a closed stroke with the
    feature's fill and no ink."""
    scene = load_scene(EXAMPLES / "head_turn.json")
    layer = scene.frame(0).layers[0]  # turned far: the lips are cut by the limb
    fills = [
        st
        for closed, st in zip(layer.drawing.closed, layer.styles, strict=True)
        if closed and st.width == 0
    ]
    assert fills and all(st.fill is not None for st in fills)
