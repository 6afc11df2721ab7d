"""Freehand strokes fitted with typed points (the studio's pen, by the SVG import's fitting)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from inbetweener.core.drawing import Drawing
from inbetweener.core.smooth import smooth
from inbetweener.studio.freehand import fit_pen

pytest.importorskip("starlette")
pytest.importorskip("httpx")
with warnings.catch_warnings():
    warnings.simplefilter("ignore", DeprecationWarning)
    from starlette.testclient import TestClient


def far(a: np.ndarray, b: np.ndarray) -> float:
    """The largest distance from a point of ``a`` to the polyline ``b``."""
    p0, d = b[:-1][None], np.diff(b, axis=0)[None]
    t = np.clip(((a[:, None] - p0) * d).sum(2) / np.maximum((d * d).sum(2), 1e-12), 0, 1)
    return float(np.sqrt(((a[:, None] - (p0 + t[..., None] * d)) ** 2).sum(2)).min(1).max())


@settings(max_examples=40, deadline=None)
@given(
    radius=st.floats(40, 300),
    sweep=st.floats(0.3, 1.7 * math.pi),
    turn=st.floats(0, 2 * math.pi),
    tolerance=st.sampled_from([0.5, 1.0, 1.5, 3.0]),
    shake=st.floats(0, 0.2),
    seed=st.integers(0, 2**16),
)
def test_an_arc_drawn_freehand_is_redrawn_within_the_tolerance(
    radius: float, sweep: float, turn: float, tolerance: float, shake: float, seed: int
) -> None:
    """The hand's jitter (``shake``, a share of the tolerance) is below the tolerance."""
    jitter = shake * tolerance
    t = turn + np.linspace(0, sweep, max(8, int(radius * sweep / 2)))
    xy = np.c_[400 + radius * np.cos(t), 400 + radius * np.sin(t)]
    xy += np.random.default_rng(seed).normal(0, jitter, xy.shape)
    out = fit_pen(xy.tolist(), tolerance=tolerance, method="analog")
    rows = out["points"]
    assert rows[0][2] == "start" and rows[-1][2] == "end" and not out["closed"]
    assert out["error"] <= tolerance and out["corners"] == 0
    line = smooth(Drawing.from_rows(rows), method="analog", tolerance=0.02)[0]
    slack = tolerance + 4 * jitter + 0.2  # the pen's path is averaged before the fitting
    assert far(xy, line) < slack and far(line, xy) < slack
    assert len(rows) <= max(3, len(xy) / 3)  # the fewest points, not the samples


@settings(max_examples=30, deadline=None)
@given(angle=st.floats(25, 150), size=st.floats(40, 200), turn=st.floats(0, 2 * math.pi))
def test_a_sharp_turn_of_the_pen_is_a_corner(angle: float, size: float, turn: float) -> None:
    """Two straight strokes meeting at ``angle`` degrees (a turn of 180 - angle): one corner,
    at the meeting point, when the turn is sharp; and a few points at most."""
    u = np.linspace(0, 1, int(size / 2))[:, None]
    a, b = np.exp(1j * turn), np.exp(1j * (turn + math.radians(180 - angle)))
    first = u * np.array([[a.real, a.imag]]) * size
    second = first[-1] + u[1:] * np.array([[b.real, b.imag]]) * size
    xy = 300 + np.concatenate([first, second])
    out = fit_pen(xy.tolist(), tolerance=1.0, method="analog")
    kinds = [r[2] for r in out["points"]]
    assert out["error"] <= 1.0
    if 180 - angle > 70:
        assert kinds[0] == "start" and kinds[-1] == "end" and kinds.count("corner") == 1
        assert len(kinds) <= 5
        vertex = out["points"][kinds.index("corner")]
        assert math.hypot(vertex[0] - xy[len(first) - 1][0], vertex[1] - xy[len(first) - 1][1]) < 2


def test_a_loop_drawn_back_to_its_start_is_closed() -> None:
    t = np.linspace(0, 2 * math.pi, 150)
    out = fit_pen(np.c_[200 + 80 * np.cos(t), 200 + 60 * np.sin(t)].tolist(), tolerance=1.0,
                  method="analog")  # fmt: skip
    assert out["closed"] and out["error"] <= 1.0
    Drawing.from_rows(out["points"], closed=[0])  # a valid closed stroke


def test_the_fit_endpoint_refuses_what_is_not_a_stroke(tmp_path: object) -> None:
    from pathlib import Path

    from inbetweener.studio.app import create_app
    from inbetweener.studio.security import allowed_hosts
    from inbetweener.studio.workspace import Workspace

    assert isinstance(tmp_path, Path)
    app = create_app(Workspace(tmp_path), hosts=allowed_hosts("127.0.0.1", 8123))
    c = TestClient(app, base_url="http://127.0.0.1:8123")
    h = {"Origin": "http://127.0.0.1:8123"}
    ok = c.post("/api/fit", json={"points": [[0, 0], [50, 0], [100, 0]]}, headers=h)
    assert ok.status_code == 200 and [r[2] for r in ok.json()["points"]] == ["start", "end"]
    pressed = {"points": [[0, 0], [50, 0], [100, 0]], "pressures": [0.2, 0.5, 0.8]}
    ok = c.post("/api/fit", json=pressed, headers=h)
    assert ok.status_code == 200 and [r[3] for r in ok.json()["points"]] == [0.4, 1.6]
    for body in (
        {"points": [[0, 0]]},
        {"points": [[0, 0], [0.1, 0]]},
        {"points": [[0, 0], ["a", 1]]},
        {"points": [[0, 0], [1e300, 0]]},
        {"points": [[0, 0], [5, 5]], "tolerance": 0},
        {"points": [[0, 0], [50, 5]], "method": "nope"},
        {"points": [[0, 0], [50, 5]], "pressures": [0.5]},
        {"points": [[0, 0], [50, 5]], "pressures": [0.5, "hard"]},
    ):
        r = c.post("/api/fit", json=body, headers=h)
        assert r.status_code == 400, (body, r.text)
        assert r.json()["error"]["message"]


@settings(max_examples=25, deadline=None)
@given(
    radius=st.floats(40, 200),
    turn=st.floats(0.5, 5.5),
    p0=st.floats(0.05, 1),
    p1=st.floats(0.05, 1),
)
def test_the_pens_pressure_becomes_each_typed_points_width_factor(
    radius: float, turn: float, p0: float, p1: float
) -> None:
    """Along an arc pressed from p0 to p1: each typed point's factor is twice the pressure
    where the ink passed it (the pressure at its angle along the arc), within the few
    samples the pressure is averaged over."""
    n = max(40, int(radius * turn / 3))
    t = np.linspace(0, turn, n)
    xy = np.c_[300 + radius * np.cos(t), 300 + radius * np.sin(t)]
    pressure = np.linspace(p0, p1, n)
    out = fit_pen(xy.tolist(), tolerance=1.0, method="analog", pressures=pressure.tolist())
    rows = out["points"]
    assert all(len(r) == 4 for r in rows)
    for x, y, _, factor in rows:
        at = np.arctan2(y - 300, x - 300) % (2 * math.pi)
        want = 2 * np.interp(at, t, pressure)
        step = 2 * abs(p1 - p0) * 3 / n  # the average over five samples, at the ends
        assert abs(factor - want) <= step + 2e-3, (at, factor, want)
