"""The curves of a figure in closed form, evaluated for many frames at once.

Each primitive maps per-frame parameters (arrays over frames) and a sample parameter
u in [0, 1] to complex points z = x + iy, shape (frames, samples). The circuits of
:mod:`.circuit` integrate the same equations; the tests check that both agree.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np
from numpy.typing import NDArray

__all__ = ["PRIMITIVES", "Primitive"]

Arr = NDArray[np.float64]
ComplexArr = NDArray[np.complex128]
Params = Mapping[str, Arr]


def _col(v: Arr) -> Arr:
    return np.asarray(v, dtype=np.float64)[:, None]


def circle(p: Params, u: Arr) -> ComplexArr:
    """Circle-test circuit: radius r, start angle a0 and sweep (degrees, 360: closed)."""
    ang = np.radians(_col(p["a0"]) + _col(p["sweep"]) * u)
    return np.asarray(_col(p["r"]) * np.exp(1j * ang), dtype=np.complex128)


def ellipse(p: Params, u: Arr) -> ComplexArr:
    """An ellipse arc (a circle with unequal axis gains): rx, ry, a0, sweep."""
    ang = np.radians(_col(p["a0"]) + _col(p["sweep"]) * u)
    return np.asarray(
        _col(p["rx"]) * np.cos(ang) + 1j * _col(p["ry"]) * np.sin(ang), dtype=np.complex128
    )


def spiral(p: Params, u: Arr) -> ComplexArr:
    """Damped oscillator on its phase plane: x = r·e^{−ζt}(cos ω_d t + ζ/ω_d · sin ω_d t),
    x' = −r·e^{−ζt} sin(ω_d t)/ω_d, shown as (x, −x'), for ``turns`` turns."""
    zeta = np.clip(_col(p["zeta"]), 0.0, 0.999)
    wd = np.sqrt(1.0 - zeta * zeta)
    t = 2.0 * np.pi * _col(p["turns"]) / wd * u
    decay = _col(p["r"]) * np.exp(-zeta * t)
    x = decay * (np.cos(wd * t) + zeta / wd * np.sin(wd * t))
    v = -decay * np.sin(wd * t) / wd
    return np.asarray(x - 1j * v, dtype=np.complex128)


def parabola(p: Params, u: Arr) -> ComplexArr:
    """y = a·x² for x from x0 to x1 (ramp integrator feeding a 2a integrator)."""
    x = _col(p["x0"]) + (_col(p["x1"]) - _col(p["x0"])) * u
    return np.asarray(x + 1j * _col(p["a"]) * x * x, dtype=np.complex128)


def hyperbola(p: Params, u: Arr) -> ComplexArr:
    """(a·cosh s, b·sinh s) for s from s0 to s1."""
    s = _col(p["s0"]) + (_col(p["s1"]) - _col(p["s0"])) * u
    return np.asarray(
        _col(p["a"]) * np.cosh(s) + 1j * _col(p["b"]) * np.sinh(s), dtype=np.complex128
    )


def line(p: Params, u: Arr) -> ComplexArr:
    """A straight segment from (x0, y0) to (x1, y1)."""
    z0 = _col(p["x0"]) + 1j * _col(p["y0"])
    z1 = _col(p["x1"]) + 1j * _col(p["y1"])
    return np.asarray(z0 + (z1 - z0) * u, dtype=np.complex128)


Primitive = tuple[Callable[[Params, Arr], ComplexArr], dict[str, float], bool]

# name -> (function, parameters with defaults, closed when the sweep is a full turn)
PRIMITIVES: dict[str, Primitive] = {
    "circle": (circle, {"r": 1.0, "a0": 0.0, "sweep": 360.0}, True),
    "ellipse": (ellipse, {"rx": 1.0, "ry": 0.5, "a0": 0.0, "sweep": 360.0}, True),
    "spiral": (spiral, {"r": 1.0, "zeta": 0.02, "turns": 12.0}, False),
    "parabola": (parabola, {"a": 1.0, "x0": -1.0, "x1": 1.0}, False),
    "hyperbola": (hyperbola, {"a": 1.0, "b": 1.0, "s0": -1.0, "s1": 1.0}, False),
    "line": (line, {"x0": 0.0, "y0": 0.0, "x1": 1.0, "y1": 0.0}, False),
}
