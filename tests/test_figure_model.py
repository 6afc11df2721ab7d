"""One figure validator: the pydantic ``FigureModel`` (analog/model.py) checks a figure's
shape wherever it comes from (a scene file, the studio's document, the bundled figures), and
the primitives' parameters and defaults are the model's."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from inbetweener.analog import FigureError, figure_from_json, primitives
from inbetweener.analog.model import CURVE_KINDS, default_params

from helpers import run_cli

SCENE: dict[str, Any] = {
    "format": "inbetweener/scene",
    "version": 2,
    "canvas": {"width": 64, "height": 32, "fps": 12},
    "figures": {
        "disk": {
            "name": "disk",
            "pots": {"run": {"range": [0, 1], "default": 1}},
            "styles": {"beam": {"width": 2.2, "color": "#111111"}},
            "curves": [
                {
                    "name": "spiral",
                    "kind": "spiral",
                    "samples": 40,
                    "style": "beam",
                    "params": {"r": 1, "zeta": 0.0025, "turns": "0.001 + 2.0 * run"},
                    "transforms": [["move", 0, "run"]],
                }
            ],
        }
    },
    "layers": [
        {
            "name": "disk",
            "shots": [
                {
                    "kind": "analog",
                    "frames": 2,
                    "figure": "disk",
                    "place": {"x": 17, "y": 16, "scale": 12},
                }
            ],
        }
    ],
}

# (what is changed in the scene's figure, the CLI's one line after "error: bad.json: "), as
# the hand-written validator's replacement left them: each message is the one `check` gave
# before the figures had one validator.
CASES = [
    (
        ("curves", 0, "params", "turns", "2 * walk"),
        "layers[0].shots[0].figure: figure 'disk', curve 'spiral', turns: unknown name 'walk' "
        "(known: f, run, t) in '2 * walk'",
    ),
    (
        ("curves", 0, "kind", "blob"),
        "figures.disk.curves[0]: unknown curve kind 'blob'; expected one of circle, ellipse, "
        "spiral, parabola, hyperbola, line, response",
    ),
    (("curves", 0, "params", "q", 1), "figures.disk.curves[0].params.q: unknown field"),
    (
        ("curves", 0, "samples", 2),
        "figures.disk.curves[0].samples: expected greater than or equal to 3, got 2",
    ),
    (
        ("curves", 0, "style", "ink"),
        "figures.disk: curves[0].style: style 'ink' does not exist (styles: beam)",
    ),
    (("pots", "run", "default", 3), "figures.disk.pots.run: default 3 is outside 0 … 1"),
]


def _set(doc: Any, change: tuple[Any, ...]) -> None:
    *path, key, value = change
    for k in path:
        doc = doc[k]
    doc[key] = value


@pytest.mark.parametrize(("change", "line"), CASES, ids=[str(c[0][-2]) for c in CASES])
def test_a_bad_figure_gives_one_located_error_through_the_cli(
    tmp_path: Path, change: tuple[Any, ...], line: str
) -> None:
    doc = copy.deepcopy(SCENE)
    _set(doc["figures"]["disk"], change)
    (tmp_path / "bad.json").write_text(json.dumps(doc))
    done = run_cli("check", "bad.json", cwd=tmp_path)
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip().splitlines()[-1] == f"error: bad.json: {line}"


@pytest.mark.parametrize(("change", "line"), CASES[1:], ids=[str(c[0][-2]) for c in CASES[1:]])
def test_a_figure_alone_is_refused_by_the_same_model(change: tuple[Any, ...], line: str) -> None:
    """The studio and the bundled figures build figures from JSON: the same model refuses
    the same faults, located below the figure."""
    fig = copy.deepcopy(SCENE["figures"]["disk"])
    _set(fig, change)
    with pytest.raises(FigureError) as info:
        figure_from_json(fig, where="figures.disk")
    path, _, text = line.partition(": ")
    below = path.removeprefix("figures.disk").lstrip(".") or None
    expected = f"figures.disk: {below}: {text}" if below else f"figures.disk: {text}"
    assert str(info.value) == expected


class Seen(dict[str, Any]):
    """A mapping that remembers which keys were read."""

    def __init__(self, items: dict[str, Any]) -> None:
        super().__init__(items)
        self.read: set[str] = set()

    def __getitem__(self, key: str) -> Any:
        self.read.add(key)
        return super().__getitem__(key)


def test_the_primitives_are_the_models_kinds_and_take_its_defaults() -> None:
    """The model owns each kind's parameters and their defaults; every primitive evaluates
    with exactly those (a parameter it reads that the model lacks is a KeyError here)."""
    assert set(primitives.PRIMITIVES) == set(CURVE_KINDS)
    u = np.linspace(0.0, 1.0, 9)
    for kind in CURVE_KINDS:
        params = {k: np.array([float(v)]) for k, v in default_params(kind).items()}
        z = primitives.PRIMITIVES[kind].fn(params, u)
        assert z.shape == (1, 9) and np.all(np.isfinite(z))
        seen = Seen(params)
        primitives.PRIMITIVES[kind].fn(seen, u)
        assert seen.read == set(params), kind
    with pytest.raises(KeyError):
        default_params("blob")


def test_a_figure_built_from_the_model_keeps_its_defaults() -> None:
    """A curve that names no parameters takes the model's defaults (a unit circle)."""
    fig = figure_from_json({"curves": [{"kind": "circle", "samples": 8}]})
    assert {k: e.constant for k, e in fig.curves[0].params.items()} == default_params("circle")
    assert fig.curves[0].closed and fig.curves[0].name == "curve 0" and fig.name == "figure"
    np.testing.assert_allclose(np.abs(fig.evaluate()[0]), 1.0)


@pytest.mark.parametrize("kind", CURVE_KINDS)
def test_live_draw_gives_the_batched_curves_for_every_kind_and_step(kind: str) -> None:
    """figure.draw's own path for one setting (analog/live.py) draws what evaluate draws,
    for each primitive with a changing parameter and each transformation, changing or
    constant, before and after the steps that are not affine."""
    names = list(default_params(kind))
    params: dict[str, Any] = {names[0]: f"{default_params(kind)[names[0]]} + 0.5 * k"}
    steps = [
        ["move", 0.25, "k"],
        ["bend_x", "0.3 * k"],
        ["rotate", 30],
        ["scale", "1 + k", 0.5],
        ["taper_y", 0.2],
        ["bend_y", "k - 0.5"],
        ["taper_x", "0.1 * j"],
        ["move", 1, 2],
    ]
    spec = {
        "pots": {"k": {"range": [0, 1]}, "j": {"range": [-1, 1]}},
        "curves": [
            {"kind": kind, "samples": 33, "params": params, "transforms": steps},
            {"kind": kind, "samples": 17, "transforms": [["rotate", "90 * j"], ["move", "k", 0]]},
        ],
        "place": {"x": 10, "y": 20, "scale": 3},
    }
    fig = figure_from_json(spec)
    for k, j in [(0.0, 0.0), (0.3, -0.7), (1.0, 1.0), (0.3, 0.2)]:
        live = fig.draw({"k": k, "j": j})
        batched = np.concatenate(fig.evaluate({"k": [k], "j": [j]}, frames=1), axis=1)[0]
        np.testing.assert_allclose(
            live.drawing.points, np.c_[batched.real, batched.imag], atol=1e-9, rtol=0
        )


def test_one_long_curve_among_many_short_ones_is_drawn_without_padding_them() -> None:
    """The rows of live drawing (every curve padded to the longest) are made only while the
    padding stays small: one 20,000-sample curve beside 200 short ones is drawn point by
    point, to the same picture as evaluate's."""
    curves: list[dict[str, Any]] = [
        {"kind": "circle", "samples": 20_000, "transforms": [["move", "k", 0]]}
    ]
    curves += [
        {"kind": "line", "samples": 3, "transforms": [["move", 0, f"k + {i}"]]} for i in range(200)
    ]
    fig = figure_from_json({"pots": {"k": {"range": [0, 1]}}, "curves": curves})
    live = fig.draw({"k": 0.25})
    assert fig._live.basis is None  # 201 rows of 20,000 would be 67 times the points
    batched = np.concatenate(fig.evaluate({"k": [0.25]}, frames=1), axis=1)[0]
    np.testing.assert_allclose(live.drawing.points, np.c_[batched.real, batched.imag], atol=1e-9)
    short = figure_from_json({"pots": {"k": {"range": [0, 1]}}, "curves": curves[1:]})
    short.draw({"k": 0.5})
    assert short._live.basis is not None and short._live.kept is None  # all rows full
