"""A figure made ready to draw one setting at a time, as a slider gives them.

What does not change between settings is made once per figure (:class:`Live`): shapes whose
constants never change, runs of constant affine steps composed, the Drawing the points go
into. :meth:`inbetweener.analog.Figure.draw` then evaluates each changing expression once and
composes each curve's movements, rotations and expansions as plain complex numbers.
"""

from __future__ import annotations

import cmath
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .._types import ComplexArray, FloatArray, IntArray
from ..core.drawing import Drawing
from ..expr import Expr, compile_expr
from ..style import Style
from .primitives import PRIMITIVES, SCALED
from .transforms import AFFINE, TRANSFORMS

if TYPE_CHECKING:
    from .figure import Figure

Arr = FloatArray
ComplexArr = ComplexArray
IntArr = IntArray

__all__ = ["Live", "LiveCurve", "Scalar", "then"]


Scalar = tuple[complex, complex, complex]  # z ↦ a·z + b·z̄ + c, one setting
_ONE = compile_expr(1.0)
_IDENTITY: Scalar = (1 + 0j, 0j, 0j)


def _scalar_affine(name: str, v: Sequence[float]) -> Scalar:
    """:func:`.transforms.affine_of` for one setting, in plain numbers."""
    if name == "move":
        return 1 + 0j, 0j, complex(v[0], v[1])
    if name == "rotate":
        return cmath.exp(1j * math.radians(v[0])), 0j, 0j
    return complex(0.5 * (v[0] + v[1])), complex(0.5 * (v[0] - v[1])), 0j  # scale


def then(first: Scalar, second: Scalar) -> Scalar:
    """:func:`.transforms.compose` for one setting: ``second ∘ first``."""
    a1, b1, c1 = first
    a2, b2, c2 = second
    return (
        a2 * a1 + b2 * b1.conjugate(),
        a2 * b1 + b2 * a1.conjugate(),
        a2 * c1 + b2 * c1.conjugate() + c2,
    )


def _apply(m: Scalar, z: ComplexArr) -> ComplexArr:
    a, b, c = m
    out: ComplexArr = z * a + c if b == 0 else z * a + np.conj(z) * b + c
    return out


@dataclass(frozen=True)
class LiveCurve:
    """One curve made ready for single settings: its shape when its constants never change
    (with the constant steps that open its chain applied), else its primitive; the steps
    left; and where its points go."""

    shape: ComplexArr | None
    kind: str
    params: tuple[tuple[str, Expr], ...]
    u: Arr
    # Each step: its name and constants, with runs of constant affine steps as one map.
    steps: tuple[tuple[str, tuple[Expr, ...], Scalar | None], ...]
    start: int
    stop: int
    scale: tuple[Expr, Expr] | None = None  # a changing size along x and y (SCALED)

    # The last primitive made from changing parameters, by their values: a slider that
    # moves another pot leaves it as it is.
    made: dict[tuple[float, ...], ComplexArr] = field(default_factory=dict, compare=False)

    def unplaced(self, known: Mapping[str, float]) -> tuple[ComplexArr, Scalar]:
        """The curve's points before its trailing affine steps, and those steps composed
        (``known``: the changing expressions' values)."""

        def value(e: Expr) -> float:
            return e.constant if e.constant is not None else known[e.text]

        if self.shape is not None:
            z = self.shape
        else:
            key = tuple(value(e) for _, e in self.params)
            made = self.made.get(key)
            if made is None:
                params = {k: np.array([v]) for (k, _), v in zip(self.params, key, strict=True)}
                made = PRIMITIVES[self.kind].fn(params, self.u)[0]
                made.setflags(write=False)
                self.made.clear()
                self.made[key] = made
            z = made
        pending = _IDENTITY
        if self.scale is not None:
            pending = _scalar_affine("scale", [value(self.scale[0]), value(self.scale[1])])
        for name, consts, fixed in self.steps:
            if fixed is not None:  # a run of constant affine steps, composed once
                pending = then(pending, fixed)
                continue
            values = [value(e) for e in consts]
            if name == "move":  # _then with (1, 0, c): the translation added
                pending = (pending[0], pending[1], pending[2] + complex(values[0], values[1]))
                continue
            if name in AFFINE:
                pending = then(pending, _scalar_affine(name, values))
                continue
            z = _apply(pending, z)
            pending = _IDENTITY
            z = TRANSFORMS[name].fn(z[None], [np.array([v]) for v in values])[0]
        return z, pending


@dataclass(frozen=True)
class Live:
    """What :meth:`Figure.draw` makes once per figure."""

    curves: tuple[LiveCurve, ...]
    exprs: tuple[tuple[Expr, str, str], ...]  # each distinct changing one, and where it is
    template: Drawing
    styles: tuple[Style, ...]
    size: int
    shapes: ComplexArr  # every curve's constant shape in its place (zeros for the others)
    owner: IntArr  # each point's curve

    @classmethod
    def of(cls, fig: Figure) -> Live:
        curves = []
        exprs: dict[str, tuple[Expr, str, str]] = {}
        start = 0
        for curve in fig.curves:
            for k, e in curve.params.items():
                if e.constant is None:
                    exprs.setdefault(e.text, (e, curve.name, k))
            for name, consts in curve.transforms:
                for e in consts:
                    if e.constant is None:
                        exprs.setdefault(e.text, (e, curve.name, name))
            u = np.linspace(0.0, 1.0, curve.samples, endpoint=not curve.closed)
            steps = list(curve.transforms)
            params_items = tuple(curve.params.items())
            scale: tuple[Expr, Expr] | None = None
            axes = SCALED.get(curve.kind)
            if axes is not None and any(curve.params[k].constant is None for k in axes):
                # A changing size: the unit shape, scaled first in the curve's map.
                scale = (curve.params[axes[0]], curve.params[axes[1]])
                params_items = tuple((k, _ONE if k in axes else e) for k, e in params_items)
            shape = None
            if all(e.constant is not None for _, e in params_items):
                params = {k: np.array([e.constant]) for k, e in params_items}
                z = PRIMITIVES[curve.kind].fn(params, u)
                while scale is None and steps and all(c.constant is not None for c in steps[0][1]):
                    name, consts = steps.pop(0)
                    z = TRANSFORMS[name].fn(z, [np.array([c.constant]) for c in consts])
                shape = z[0]
                shape.setflags(write=False)
            stop = start + curve.samples
            curves.append(
                LiveCurve(shape, curve.kind, params_items, u, _fold(steps), start, stop, scale)
            )
            start = stop
        template = fig._to_drawing(
            [np.zeros(c.samples, dtype=np.complex128) for c in fig.curves]
        ).drawing
        styles = tuple(c.style for c in fig.curves)
        shapes = np.zeros(start, dtype=np.complex128)
        owner = np.empty(start, dtype=np.int64)
        for i, c in enumerate(curves):
            if c.shape is not None:
                shapes[c.start : c.stop] = c.shape
            owner[c.start : c.stop] = i
        return cls(tuple(curves), tuple(exprs.values()), template, styles, start, shapes, owner)


def _fold(
    steps: Sequence[tuple[str, tuple[Expr, ...]]],
) -> tuple[tuple[str, tuple[Expr, ...], Scalar | None], ...]:
    """The steps with each run of constant affine steps composed into one map."""
    out: list[tuple[str, tuple[Expr, ...], Scalar | None]] = []
    for name, consts in steps:
        if name in AFFINE and all(e.constant is not None for e in consts):
            m = _scalar_affine(name, [float(e.constant or 0.0) for e in consts])
            if out and out[-1][2] is not None:
                m = then(out.pop()[2] or _IDENTITY, m)
            out.append(("=", (), m))
        else:
            out.append((name, tuple(consts), None))
    return tuple(out)
