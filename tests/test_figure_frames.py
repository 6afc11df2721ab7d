"""The bundled figures, looked at frame by frame (issue 18, section 4): relations between
their curves that must hold at every frame of the examples, not only in a golden picture."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from inbetweener import Drawing
from inbetweener.analog import builtin, figure_from_json
from inbetweener.scene import load_scene

from helpers import point_to_polyline

EXAMPLES = Path(__file__).parent.parent / "examples"


def inside(points: np.ndarray, ring: np.ndarray) -> np.ndarray:
    """Whether each point lies inside the closed polygon ``ring`` (even-odd rule)."""
    x, y = points[:, :1], points[:, 1:]
    x0, y0 = ring[:, 0], ring[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    crosses = (y0 > y) != (y1 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        at = x0 + (x1 - x0) * (y - y0) / (y1 - y0)
    return np.asarray(np.sum(crosses & (x < at), axis=1) % 2 == 1)


def clearance(pupil: np.ndarray, eye: np.ndarray) -> float:
    """How far the pupil keeps inside the eye's outline (its centre line), in pixels;
    negative when some of it is outside.

    The spiral winds inwards from its outer turn, which bounds it, and the eye is convex:
    only the samples near the outer turn can leave it or come closest to its outline."""
    r = np.hypot(*(pupil - pupil.mean(axis=0)).T)
    outer = pupil[r >= 0.7 * r.max()]
    gap = point_to_polyline(outer, np.vstack([eye, eye[:1]]))
    return float(np.where(inside(outer, eye), gap, -gap).min())


def curve_points(drawing: Drawing, names: list[str], name: str) -> np.ndarray:
    return np.asarray(drawing.points[drawing.strokes[names.index(name)]])


def test_obaq_pupils_stay_inside_the_eyes_at_every_frame() -> None:
    """Each pupil is inside its eye's outline, with its own ink (half the
    pupil's line width) clear of the outline's centre line, at every frame of obaq.json:
    through both blinks too, where the pupil used to sit 4.6 px under the closed eye."""
    scene = load_scene(EXAMPLES / "obaq.json")
    names = [c.name for c in builtin("obaq").curves]
    closed = 0
    for f in range(scene.frame_count):
        layer = scene.frame(f).layers[0]
        for side in "lr":
            eye = curve_points(layer.drawing, names, f"eye_{side}")
            k = names.index(f"pupil_{side}")
            pupil = np.asarray(layer.drawing.points[layer.drawing.strokes[k]])
            clear = clearance(pupil, eye)
            assert clear >= layer.styles[k].width / 2, f"frame {f}: pupil_{side} {clear:.2f} px"
            height = np.ptp(eye[:, 1])
            if height < 10:  # the eye (nearly) shut: the pupil has closed to a dot with it
                closed += 1
                assert np.ptp(pupil, axis=0).max() < 1.0, f"frame {f}"
    assert closed == 4  # both eyes at both full blinks (frames 11 and 35)


def test_obaq_pupils_stay_inside_the_eyes_at_every_setting() -> None:
    """The same over the pots' ranges, as a slider turns them (blink × look, and a hop)."""
    fig = builtin("obaq")
    names = [c.name for c in fig.curves]
    for blink in np.linspace(0.0, 1.0, 21):
        for look in np.linspace(-1.0, 1.0, 3):
            drawn = fig.draw({"blink": float(blink), "look": float(look), "hop": 0.3})
            for side in "lr":
                eye = curve_points(drawn.drawing, names, f"eye_{side}")
                pupil = curve_points(drawn.drawing, names, f"pupil_{side}")
                clear = clearance(pupil, eye)
                assert clear >= 2.5, (blink, look, side, clear)


def test_rabbit_car_wheels_stay_on_the_road_at_every_frame() -> None:
    """At every frame of rabbit_car.json both tyres touch the road line (their lowest
    sample on it, to a hundredth of a pixel), never above it or through it, while the
    body bobs; hubs and spokes stay centred in their tyres."""
    scene = load_scene(EXAMPLES / "rabbit_car.json")
    names = [c.name for c in builtin("rabbit_car").curves]
    body_heights = []
    for f in range(scene.frame_count):
        d = scene.frame(f).layers[0].drawing
        road = curve_points(d, names, "road")
        assert np.ptp(road[:, 1]) == 0
        for wheel in ("back", "front"):
            tyre = curve_points(d, names, f"tyre_{wheel}")
            lowest = tyre[:, 1].max()  # y points down on the canvas
            assert abs(lowest - road[0, 1]) < 0.01, f"frame {f}: {wheel} tyre {lowest - road[0, 1]}"
            centre = tyre.mean(axis=0)
            for part in ("hub", "spoke"):
                for name in names:
                    if name.startswith(f"{part}_{wheel}"):
                        pts = curve_points(d, names, name)
                        np.testing.assert_allclose(pts.mean(axis=0), centre, atol=1e-6)
        body_heights.append(curve_points(d, names, "body")[:, 1].max())
    assert np.ptp(body_heights) > 10  # the body still bobs (by ±0.1 figure units, 8 px)


def test_rabbit_car_wheels_stay_on_the_road_at_every_setting() -> None:
    fig = builtin("rabbit_car")
    names = [c.name for c in fig.curves]
    for bob in np.linspace(-1.0, 1.0, 9):
        for drive in (-5.0, 0.0, 3.3):
            d = fig.draw({"bob": float(bob), "drive": drive, "wheel": 77.0, "ears": 1.0}).drawing
            road = curve_points(d, names, "road")[0, 1]
            for wheel in ("back", "front"):
                tyre = curve_points(d, names, f"tyre_{wheel}")
                assert tyre[:, 1].max() == pytest.approx(road, abs=0.01)


def test_bundled_figures_say_what_they_are() -> None:
    """Each bundled figure is a figure of the scene model, with a description (which notes
    how its curves are tied together)."""
    from inbetweener.analog.library import builtin_names
    from inbetweener.analog.model import FigureModel

    folder = Path(__file__).parent.parent / "src" / "inbetweener" / "data" / "figures"
    for name in builtin_names():
        model = FigureModel.model_validate_json((folder / f"{name}.json").read_text())
        assert model.description == builtin(name).description != ""


def test_figure10_response_lands_on_p2_with_its_samples_spread_along_the_arc() -> None:
    """At every frame of figure10.json the ``response`` curve starts on P1 and ends exactly
    on P2 (it stopped 0.03 px short), its samples spread by flatness: within a thousandth
    of a pixel or so of the exact response, several times closer than as many even steps
    in t, and spread along the arc (no chord over 1% of it). The response's curvature
    grows without bound as it closes in on P2, so flatness puts more samples in the arc's
    last 3% than its share of the length, but not over half of them, as even steps did."""
    from inbetweener.core.curves import analog_curve

    text = (EXAMPLES / "figure10.json").read_text()
    figure = figure_from_json(json.loads(text)["figures"]["figure10"])
    assert "P2" in figure.description  # the figure says how its segment is drawn
    scene = load_scene(EXAMPLES / "figure10.json")
    names = [c.name for c in figure.curves]
    for f in range(scene.frame_count):
        d = scene.frame(f).layers[0].drawing
        seg = curve_points(d, names, "segment")
        t1 = curve_points(d, names, "T1")
        p1, q, p2 = t1[0], t1[-1], np.array([320.0 + 230.0, 340.0])
        assert np.array_equal(seg[0], p1) and np.array_equal(seg[-1], p2), f"frame {f}"
        exact = analog_curve(p1, q, p2, np.linspace(0.0, 25.0, 6_001))
        off = point_to_polyline(exact, seg).max()
        even = analog_curve(p1, q, p2, np.linspace(0.0, 15.0, len(seg)))
        even[-1] = p2
        assert off < 0.005 and off < point_to_polyline(exact, even).max() / 3, f"frame {f}"
        chords = np.hypot(*np.diff(seg, axis=0).T)
        arc = np.concatenate([[0.0], np.cumsum(chords)])
        assert np.all(chords > 0)
        assert np.mean(arc > 0.97 * arc[-1]) < 0.2, f"frame {f}"
        assert chords.max() < 0.01 * arc[-1], f"frame {f}"  # 4 times the mean at most
