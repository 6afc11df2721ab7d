"""The curves of a figure in closed form, evaluated for many frames at once.

Each primitive maps per-frame parameters (arrays over frames) and a sample parameter
u in [0, 1] to complex points z = x + iy, shape (frames, samples). The circuits of
:mod:`.circuit` integrate the same equations; the tests check that both agree.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import NamedTuple

import numpy as np

from .._types import ComplexArray, FloatArray
from ..core.smooth import analog_parameters

Arr = FloatArray
ComplexArr = ComplexArray

__all__ = ["PRIMITIVES", "SCALED", "Primitive", "Size"]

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


def response(p: Params, u: Arr) -> ComplexArr:
    """The paper's curve generator as a figure (SPEC section 3, Figure 9): the analog
    circuit's response from P1 = (x1, y1) towards P2 = (x2, y2) on the tangent intersection
    Q = (qx, qy), B(t) = a(t)·P1 + b(t)·Q + c(t)·P2, for t from 0 to ``t1``, where the
    circuit is stopped (the response is within 2·10⁻⁴ of the triangle's size from P2 at the
    default t1 = 15), and then exactly on P2: the last sample is P2 itself.

    The samples are spread by flatness, as the drawings' analog curves are
    (:func:`inbetweener.core.smooth.analog_parameters`, the warp of
    :func:`~inbetweener.core.smooth.smooth`): dense where the response bends, sparse where it
    is straight, not evenly in t (which put over half of them in the last 3% of the arc)."""
    z1 = _col(p["x1"]) + 1j * _col(p["y1"])
    zq = _col(p["qx"]) + 1j * _col(p["qy"])
    z2 = _col(p["x2"]) + 1j * _col(p["y2"])
    z1, zq, z2, t1 = np.broadcast_arrays(z1, zq, z2, _col(p["t1"]))
    t = analog_parameters(z1, zq, z2, t1, u)
    e = np.exp(-t)
    a = (1.0 + t) * e
    b = t * t * (0.5 + t / 6.0) * e
    c = 1.0 - a - b
    z = np.asarray(a * z1 + b * zq + c * z2, dtype=np.complex128)
    land = np.asarray(u) == 1.0
    z[:, land] = z2
    return z


class Primitive(NamedTuple):
    """A curve of the analog computer: how it is evaluated, and whether a full sweep closes
    it. Its parameters and their defaults are the figure model's (:mod:`.model`, one
    ``*Params`` class per kind; :func:`.model.default_params`)."""

    fn: Callable[[Params, Arr], ComplexArr]
    closable: bool


PRIMITIVES: dict[str, Primitive] = {
    "circle": Primitive(circle, closable=True),
    "ellipse": Primitive(ellipse, closable=True),
    "spiral": Primitive(spiral, closable=False),
    "parabola": Primitive(parabola, closable=False),
    "hyperbola": Primitive(hyperbola, closable=False),
    "line": Primitive(line, closable=False),
    "response": Primitive(response, closable=False),
}


class Size(NamedTuple):
    """The parameters of a primitive that scale it along x and along y."""

    x: str
    y: str


# Primitives that are their unit shape scaled along x and y by two of their parameters:
# f(p) = scale(p[x], p[y]) applied to f(p with both at 1). A figure drawn live makes the
# unit shape once and puts a changing scale into the curve's map.
SCALED: dict[str, Size] = {
    "circle": Size("r", "r"),
    "ellipse": Size("rx", "ry"),
    "spiral": Size("r", "r"),
    "hyperbola": Size("a", "b"),
}
