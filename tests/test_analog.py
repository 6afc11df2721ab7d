"""The analog computer method: circuits vs closed forms, transformations, pots, tracks,
bundled figures (issue 5)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from inbetweener import Drawing, Ease
from inbetweener.analog import Track, builtin, builtin_names, circuit, figure_from_json, primitives
from inbetweener.analog.figure import FigureError
from inbetweener.analog.model import default_params
from inbetweener.analog.transforms import apply_transform
from inbetweener.backends.raster import RasterCanvas
from inbetweener.expr import ExprError
from inbetweener.formats.jsonio import FormatError
from inbetweener.frame import Frame, Layer
from inbetweener.scene import load_scene, scene_from_json
from inbetweener.style import Style

EXAMPLES = Path(__file__).parent.parent / "examples"


def params(**kw: float) -> dict[str, np.ndarray]:
    return {k: np.array([v]) for k, v in kw.items()}


def test_circle_test_circuit_agrees_with_its_closed_form() -> None:
    r, omega = 1.5, 2 * np.pi
    t = np.linspace(0, 1, 41)
    sim = circuit.circle_test(r, omega).run(t, step=1e-3)
    z = primitives.circle(params(r=r, a0=0, sweep=360), t)[0]
    np.testing.assert_allclose(sim["x"] + 1j * sim["y"], z, atol=1e-6 * r)


@pytest.mark.parametrize("zeta", [0.0, 0.02, 0.2])
def test_damped_oscillator_circuit_agrees_with_the_spiral(zeta: float) -> None:
    r, turns = 1.0, 3.0
    wd = np.sqrt(1 - zeta**2)
    u = np.linspace(0, 1, 61)
    t = 2 * np.pi * turns / wd * u
    sim = circuit.damped_oscillator(r, zeta).run(t, step=1e-3)
    z = primitives.spiral(params(r=r, zeta=zeta, turns=turns), u)[0]
    np.testing.assert_allclose(sim["x"], z.real, atol=1e-6)
    np.testing.assert_allclose(-sim["v"], z.imag, atol=1e-6)


@pytest.mark.parametrize(
    ("a", "b", "s0", "s1"), [(2.0, 0.5, 0.0, 1.2), (0.7, 1.5, -1.0, 1.0), (-1.0, 2.0, 0.3, 1.1)]
)
def test_hyperbola_circuit_honours_its_constants(a: float, b: float, s0: float, s1: float) -> None:
    """The outputs are a·cosh s and b·sinh s themselves (nothing rescaled afterwards)."""
    u = np.linspace(0, 1, 21)
    hyp = circuit.hyperbola_circuit(a, b, s0).run((s1 - s0) * u)
    zh = primitives.hyperbola(params(a=a, b=b, s0=s0, s1=s1), u)[0]
    np.testing.assert_allclose(hyp["X"] + 1j * hyp["Y"], zh, atol=1e-6 * max(abs(a), abs(b)))
    s = s0 + (s1 - s0) * u
    np.testing.assert_allclose(hyp["X"], a * np.cosh(s), atol=1e-6 * abs(a))
    np.testing.assert_allclose(hyp["Y"], b * np.sinh(s), atol=1e-6 * abs(b))
    with pytest.raises(ValueError, match="a and b must be finite and non-zero"):
        circuit.hyperbola_circuit(a, 0.0)


def test_conic_and_line_circuits_agree_with_their_closed_forms() -> None:
    u = np.linspace(0, 1, 21)
    x0, x1, a = -1.0, 1.5, 0.7
    sim = circuit.parabola_circuit(a, x0).run((x1 - x0) * u)
    z = primitives.parabola(params(a=a, x0=x0, x1=x1), u)[0]
    np.testing.assert_allclose(sim["x"] + 1j * sim["y"], z, atol=1e-6)
    ramp = circuit.ramp_circuit(1, 2, 3, -1).run(u)
    zl = primitives.line(params(x0=1, y0=2, x1=4, y1=1), u)[0]
    np.testing.assert_allclose(ramp["x"] + 1j * ramp["y"], zl, atol=1e-9)


GRID = np.stack(np.meshgrid(np.linspace(-1, 1, 9), np.linspace(-1, 1, 9)), -1).reshape(-1, 2)


@pytest.mark.parametrize(
    ("name", "consts", "expected"),
    [
        ("move", [0.5, -2.0], lambda x, y: (x + 0.5, y - 2.0)),
        ("rotate", [90.0], lambda x, y: (-y, x)),
        ("scale", [2.0, 0.5], lambda x, y: (2 * x, 0.5 * y)),
        ("bend_x", [0.3], lambda x, y: (x + 0.3 * y * y, y)),
        ("bend_y", [0.3], lambda x, y: (x, y + 0.3 * x * x)),
        ("taper_x", [0.4], lambda x, y: (x * (1 + 0.4 * y), y)),
        ("taper_y", [0.4], lambda x, y: (x, y * (1 + 0.4 * x))),
    ],
)
def test_each_transformation_matches_its_formula_on_a_grid(name, consts, expected) -> None:  # type: ignore[no-untyped-def]
    z = (GRID[:, 0] + 1j * GRID[:, 1])[None, :]
    out = apply_transform(name, z, [np.array([c]) for c in consts])[0]
    ex, ey = expected(GRID[:, 0], GRID[:, 1])
    np.testing.assert_allclose(out.real, ex, atol=1e-12)
    np.testing.assert_allclose(out.imag, ey, atol=1e-12)


def test_small_decrement_spiral_blacks_out_its_disk() -> None:
    fig = figure_from_json(
        {
            "name": "eyeball",
            "styles": {"ink": {"width": 6, "color": "#000000"}},
            "place": {"x": 100, "y": 100, "scale": 60},
            "curves": [
                {
                    "name": "pupil",
                    "kind": "spiral",
                    "params": {"r": 1, "zeta": 0.006, "turns": 60},
                    "samples": 4000,
                    "style": "ink",
                }
            ],
        }
    )
    d, styles = fig.draw()
    canvas = RasterCanvas((200, 200), (200, 200), background=(1, 1, 1, 1))
    px = canvas.render(Frame(0, (Layer(d, styles),)))[:, :, 0]
    yy, xx = np.mgrid[:200, :200]
    disk = (xx + 0.5 - 100) ** 2 + (yy + 0.5 - 100) ** 2 <= 60**2
    dark = px < 128
    assert dark[disk].mean() >= 0.95
    # Stopped early it draws a thick ring: the middle stays white.
    ring = figure_from_json(
        {
            **json.loads(
                json.dumps(
                    {
                        "name": "ring",
                        "styles": {"ink": {"width": 6, "color": "#000000"}},
                        "place": {"x": 100, "y": 100, "scale": 60},
                        "curves": [
                            {
                                "name": "r",
                                "kind": "spiral",
                                "params": {"r": 1, "zeta": 0.012, "turns": 6},
                                "samples": 600,
                                "style": "ink",
                            }
                        ],
                    }
                )
            )
        }
    )
    d2, s2 = ring.draw()
    px2 = canvas.render(Frame(0, (Layer(d2, s2),)))[:, :, 0]
    centre = (xx - 100) ** 2 + (yy - 100) ** 2 <= 30**2
    assert (px2[centre] > 128).mean() > 0.95
    band = ((xx - 100) ** 2 + (yy - 100) ** 2 <= 58**2) & (
        (xx - 100) ** 2 + (yy - 100) ** 2 >= 48**2
    )
    assert (px2[band] < 128).mean() > 0.9


def test_tracks_hit_their_keyframes_exactly() -> None:
    keys = ((0, 0.0), (5, 1.0), (9, -0.25), (20, 0.5))
    for timing in (None, Ease("in_out", "sine"), Ease("out", "back")):
        track = Track("blink", keys) if timing is None else Track("blink", keys, timing)
        values = track.values(25)
        for f, v in keys:
            assert values[f] == v
        assert values[24] == 0.5  # held after the last key
    with pytest.raises(ValueError, match="key frames must increase"):
        Track("blink", ((5, 0.0), (2, 1.0)))


def test_builtin_figures_and_their_pots() -> None:
    assert set(builtin_names()) >= {"obaq", "rabbit_car"}
    obaq = builtin("obaq")
    assert {p.name for p in obaq.pots} == {"blink", "wave", "hop", "look"}
    pot = next(p for p in obaq.pots if p.name == "blink")
    assert (pot.name, pot.range, pot.default) == ("blink", (0.0, 1.0), 0.0)
    drawing, styles = obaq.draw({"blink": 1.0})
    assert isinstance(drawing, Drawing)
    assert len(styles) == len(drawing.strokes)
    assert sum(drawing.closed) >= 7  # body, eyes, lips, mouth, legs: seven closed curves
    open_eyes, _ = obaq.draw()
    # Blinking shuts the eyes: their height shrinks.
    eye = [c.name for c in obaq.curves].index("eye_l")
    h_open = np.ptp(open_eyes.points[list(open_eyes.strokes[eye])][:, 1])
    h_shut = np.ptp(drawing.points[list(drawing.strokes[eye])][:, 1])
    assert h_shut < 0.2 * h_open
    with pytest.raises(FigureError, match="unknown pot 'smile'"):
        obaq.draw({"smile": 1.0})
    clamped, _ = obaq.draw({"hop": 5.0})
    np.testing.assert_allclose(clamped.points, obaq.draw({"hop": 1.0}).drawing.points)


def test_pots_out_of_range_can_be_refused() -> None:
    spec = {
        "name": "f",
        "out_of_range": "refuse",
        "pots": {"k": {"range": [0, 1]}},
        "curves": [{"name": "c", "kind": "circle", "params": {"r": "1 + k"}}],
    }
    fig = figure_from_json(spec)
    with pytest.raises(FigureError, match=r"pot 'k' set to 2, outside its range 0 … 1"):
        fig.draw({"k": 2.0})


@pytest.mark.parametrize(
    ("curve", "message"),
    [
        (
            {"name": "eye", "kind": "circle", "params": {"r": "size.real"}},
            "figure 'f', curve 'eye', r: Attribute is not allowed",
        ),
        (
            {"name": "eye", "kind": "circle", "params": {"r": "k + nope"}},
            "figure 'f', curve 'eye', r: unknown name 'nope'",
        ),
        # The shape of a figure is checked by its one model (analog/model.py), located as a
        # scene's errors are (the CLI gives the same, below the scene's path).
        ({"name": "eye", "kind": "blob"}, "figure: curves[0]: unknown curve kind 'blob'"),
        (
            {"name": "eye", "kind": "circle", "params": {"rr": 1}},
            "figure: curves[0].params.rr: unknown field",
        ),
        (
            {"name": "eye", "kind": "circle", "transforms": [["twist", 1]]},
            "figure: curves[0].transforms[0]: expected [name, constants…]",
        ),
        (
            {"name": "eye", "kind": "circle", "samples": 2},
            "figure: curves[0].samples: expected greater than or equal to 3, got 2",
        ),
    ],
)
def test_figure_errors_name_the_figure_the_curve_and_the_text(curve: dict, message: str) -> None:  # type: ignore[type-arg]
    with pytest.raises(ExprError) as info:  # FigureError is an ExprError
        figure_from_json({"name": "f", "pots": {"k": {"range": [0, 1]}}, "curves": [curve]})
    assert message in str(info.value)


@pytest.mark.parametrize("name", ["obaq", "rabbit_car"])
def test_bundled_scenes_render_every_frame(name: str) -> None:
    scene = load_scene(EXAMPLES / f"{name}.json")
    assert scene.frame_count == 48
    canvas = RasterCanvas((scene.width, scene.height), (160, 120), background=scene.background)
    previous = None
    moved = 0
    for frame in scene.frames():
        px = canvas.render(frame)[:, :, :3].astype(int)
        if previous is not None and np.abs(px - previous).mean() > 0.05:
            moved += 1
        previous = px.copy()
    assert moved > 40  # the figure moves in (nearly) every frame


def test_analog_shot_errors_are_located() -> None:
    base: dict[str, Any] = {
        "drawings": {},
        "shots": [
            {
                "kind": "analog",
                "figure": "obaq",
                "frames": 4,
                "tracks": {"smile": {"keys": [[0, 1]]}},
            }
        ],
    }
    with pytest.raises(
        FormatError,
        match=r"shots\[0\]\.tracks\.smile: figure 'obaq' has no "
        r"pot 'smile'",
    ):
        scene_from_json(base, source="s.json")
    base["shots"][0]["tracks"] = {}
    base["shots"][0]["figure"] = "dragon"
    with pytest.raises(FormatError, match=r"shots\[0\]\.figure: figure 'dragon' does not exist"):
        scene_from_json(base, source="s.json")


def test_figures_mix_with_hand_drawn_keys_in_one_scene() -> None:
    doc = {
        "drawings": {"a": {"points": [[0, 0, "start"], [50, 20, "smooth"], [100, 0, "end"]]}},
        "shots": [
            {"kind": "hold", "drawing": "a", "frames": 3},
            {
                "kind": "analog",
                "figure": "rabbit_car",
                "frames": 5,
                "tracks": {"wheel": {"keys": [[0, 0], [4, 90]]}},
            },
        ],
    }
    scene = scene_from_json(doc)
    assert scene.frame_count == 8
    assert len(scene.frame(5).layers[0].drawing.strokes) == len(builtin("rabbit_car").curves)


def test_live_draw_is_fast_enough_for_a_slider() -> None:
    """Not a timing assertion: draw() must give fresh results for every setting."""
    obaq = builtin("obaq")
    a = obaq.draw({"wave": -1.0}).drawing.points
    b = obaq.draw({"wave": 1.0}).drawing.points
    assert not np.allclose(a, b)
    assert all(isinstance(s, Style) for s in obaq.draw().styles)


def test_the_response_curve_is_the_papers_generator_and_its_circuit() -> None:
    """The analog computer's ``response`` curve draws the paper's Figure 9 response: the
    closed form of core.curves, which the circuit simulation reproduces, at the parameters
    the drawings' flatness warp gives, up to t1, then P2 itself."""
    from inbetweener import analog_curve, simulate_analog_circuit
    from inbetweener.core.smooth import analog_parameters

    fn = primitives.PRIMITIVES["response"].fn
    params = {"x1": -1.0, "y1": 0.2, "qx": 0.3, "qy": 1.4, "x2": 1.2, "y2": -0.1, "t1": 15.0}
    u = np.linspace(0.0, 1.0, 31)
    z = fn({k: np.array([v]) for k, v in params.items()}, u)[0]
    t = analog_parameters(-1 + 0.2j, 0.3 + 1.4j, 1.2 - 0.1j, 15.0, u)[0]
    assert t[0] == 0.0 and t[-1] == 15.0 and np.all(np.diff(t) > 0)
    closed = analog_curve((-1.0, 0.2), (0.3, 1.4), (1.2, -0.1), t)
    np.testing.assert_allclose(np.c_[z.real, z.imag][:-1], closed[:-1], atol=1e-12)
    circuit = simulate_analog_circuit((-1.0, 0.2), (0.3, 1.4), (1.2, -0.1), t)
    np.testing.assert_allclose(np.c_[z.real, z.imag][:-1], circuit[:-1], atol=1e-6)
    assert z[0] == -1 + 0.2j and z[-1] == 1.2 - 0.1j  # from P1, and landing on P2 exactly
    assert set(default_params("response")) == set(params)


@pytest.mark.parametrize("name", builtin_names())
def test_live_draw_gives_the_batched_curves(name: str) -> None:
    """figure.draw has a path of its own for one setting: it draws what evaluate draws."""
    fig = builtin(name)
    rng = np.random.default_rng(5)
    for _ in range(12):
        setting = {p.name: float(rng.uniform(p.low - 0.3, p.high + 0.3)) for p in fig.pots}
        t = float(rng.uniform(0.0, 4.0))
        live = fig.draw(setting, t=t)
        curves = fig.evaluate({k: [v] for k, v in setting.items()}, frames=1, t=t)
        batched = Drawing.from_polylines(
            [np.stack([z[0].real, z[0].imag], axis=1) for z in curves],
            closed=[c.closed for c in fig.curves],
        )
        assert live.drawing.same_structure(batched)
        np.testing.assert_allclose(live.drawing.points, batched.points, atol=1e-9, rtol=0)
        assert live.styles == tuple(c.style for c in fig.curves)
    # Numpy scalars and one-element arrays take the general path, to the same result.
    one = {p.name: np.float64(p.default) for p in fig.pots}
    np.testing.assert_allclose(fig.draw(one).drawing.points, fig.draw().drawing.points)


def test_live_draw_refuses_what_evaluate_refuses() -> None:
    obaq = builtin("obaq")
    with pytest.raises(FigureError, match="unknown pot 'nope'"):
        obaq.draw({"hop": 0.5, "nope": 1.0})
    with pytest.raises(FigureError, match="pot 'hop' must be finite"):
        obaq.draw({"hop": float("nan")})
    spec = {
        "name": "f",
        "pots": {"k": {"range": [0, 1]}},
        "curves": [{"name": "c", "kind": "circle", "params": {"r": "log(k)"}}],
    }
    with pytest.raises(FigureError, match="figure 'f', curve 'c', r: "):
        figure_from_json(spec).draw({"k": 0.0})


@pytest.mark.parametrize("kind", sorted(primitives.SCALED))
def test_scaled_primitives_are_their_unit_shape_scaled(kind: str) -> None:
    """figure.draw relies on it: such a primitive is its shape with the two parameters at 1,
    scaled along x and y by them (negative and zero sizes included)."""
    fn = primitives.PRIMITIVES[kind].fn
    defaults = {k: float(v) for k, v in default_params(kind).items()}
    sx_name, sy_name = primitives.SCALED[kind]
    rng = np.random.default_rng(7)
    u = np.linspace(0.0, 1.0, 41)
    for _ in range(10):
        p = {k: float(v + rng.uniform(-0.5, 0.5)) for k, v in defaults.items()}
        p[sx_name], p[sy_name] = float(rng.uniform(-3, 3)), float(rng.uniform(-3, 3))
        if sx_name == sy_name:
            p[sy_name] = p[sx_name]
        z = fn({k: np.array([v]) for k, v in p.items()}, u)[0]
        unit = fn({k: np.array([1.0 if k in (sx_name, sy_name) else v]) for k, v in p.items()}, u)[
            0
        ]
        expected = p[sx_name] * unit.real + 1j * p[sy_name] * unit.imag
        np.testing.assert_allclose(z, expected, atol=1e-12, rtol=1e-12)
    zero = fn(
        {k: np.array([0.0 if k in (sx_name, sy_name) else v]) for k, v in defaults.items()}, u
    )
    assert np.all(zero == 0)
