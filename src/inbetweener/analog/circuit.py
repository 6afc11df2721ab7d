"""A small analog computer: integrators, inverters and coefficient potentiometers.

Each integrator's input is a sum of other integrators' outputs (and a constant reference
voltage), each through a coefficient potentiometer and, for a negative sign, an inverter.
Such a patch is the linear system s' = A·s + b; it is integrated with classical fourth-order
Runge-Kutta, independently of the closed forms it is checked against (SPEC section 5).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from .._types import FloatArray
from ..core.ode import rk4_samples

__all__ = [
    "Patch",
    "circle_test",
    "damped_oscillator",
    "hyperbola_circuit",
    "parabola_circuit",
    "ramp_circuit",
]


@dataclass
class Patch:
    """Integrators by name, with initial conditions and weighted inputs."""

    initial: dict[str, float] = field(default_factory=dict)
    inputs: dict[str, list[tuple[float, str | None]]] = field(default_factory=dict)

    def integrator(self, name: str, initial: float) -> None:
        self.initial[name] = float(initial)
        self.inputs.setdefault(name, [])

    def connect(self, target: str, source: str | None, *, pot: float, invert: bool = False) -> None:
        """Feed ``source`` (None: the +1 reference) into ``target`` through a pot and maybe
        an inverter. Coefficients above 1 stand for an amplifier gain."""
        self.inputs[target].append(((-pot if invert else pot), source))

    def system(self) -> tuple[list[str], FloatArray, FloatArray, FloatArray]:
        names = list(self.initial)
        index = {n: k for k, n in enumerate(names)}
        a = np.zeros((len(names), len(names)))
        b = np.zeros(len(names))
        for target, feeds in self.inputs.items():
            for gain, source in feeds:
                if source is None:
                    b[index[target]] += gain
                else:
                    a[index[target], index[source]] += gain
        return names, a, b, np.array([self.initial[n] for n in names])

    def run(self, t: ArrayLike, *, step: float = 1e-3) -> dict[str, FloatArray]:
        """Integrate from t = 0 and sample every integrator at the (sorted) times ``t``."""
        times = np.asarray(t, dtype=np.float64)
        if np.any(np.diff(times) < 0) or (len(times) and times[0] < 0):
            raise ValueError("t: the patch runs forward from 0; give sorted times ≥ 0")
        names, a, b, state = self.system()

        def f(s: FloatArray) -> FloatArray:
            return a @ s + b

        out = rk4_samples(f, state, times, step=step)
        return {n: out[:, k] for k, n in enumerate(names)}


def circle_test(radius: float, omega: float, phase: float = 0.0) -> Patch:
    """Figure 1: x' = −ω·y, y' = ω·x (two integrators and a sign inverter)."""
    p = Patch()
    p.integrator("x", radius * np.cos(phase))
    p.integrator("y", radius * np.sin(phase))
    p.connect("x", "y", pot=omega, invert=True)
    p.connect("y", "x", pot=omega)
    return p


def damped_oscillator(radius: float, zeta: float) -> Patch:
    """x'' + 2ζx' + x = 0 as two integrators: x' = v, v' = −x − 2ζ·v (phase plane x, v)."""
    p = Patch()
    p.integrator("x", radius)
    p.integrator("v", 0.0)
    p.connect("x", "v", pot=1.0)
    p.connect("v", "x", pot=1.0, invert=True)
    p.connect("v", "v", pot=2.0 * zeta, invert=True)
    return p


def parabola_circuit(a: float, x0: float) -> Patch:
    """x' = 1 (the reference), y' = 2a·x: the parabola y = a·x² traced from x0."""
    p = Patch()
    p.integrator("x", x0)
    p.integrator("y", a * x0 * x0)
    p.connect("x", None, pot=1.0)
    p.connect("y", "x", pot=2.0 * a)
    return p


def hyperbola_circuit(a: float, b: float, s0: float = 0.0) -> Patch:
    """X = a·cosh s, Y = b·sinh s, traced from s = s0 (the patch's time is s − s0).

    Two integrators in a loop: X' = (a/b)·Y, Y' = (b/a)·X, so X'' = X and Y'' = Y, with the
    initial conditions X = a·cosh s0, Y = b·sinh s0. The two pots are gains a/b and b/a (an
    amplifier where above 1, an inverter where negative). a = 0 or b = 0 is a degenerate
    hyperbola (a line) that this loop cannot draw: refused.
    """
    if a == 0 or b == 0 or not (np.isfinite(a) and np.isfinite(b)):
        raise ValueError(f"hyperbola: a and b must be finite and non-zero, got a={a}, b={b}")
    p = Patch()
    p.integrator("X", a * np.cosh(s0))
    p.integrator("Y", b * np.sinh(s0))
    p.connect("X", "Y", pot=abs(a / b), invert=a / b < 0)
    p.connect("Y", "X", pot=abs(b / a), invert=b / a < 0)
    return p


def ramp_circuit(x0: float, y0: float, dx: float, dy: float) -> Patch:
    """A straight segment: both integrators driven by constant references."""
    p = Patch()
    p.integrator("x", x0)
    p.integrator("y", y0)
    p.connect("x", None, pot=dx)
    p.connect("y", None, pot=dy)
    return p
