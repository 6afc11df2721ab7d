"""A figure made ready to draw one setting at a time, as a slider gives them.

What does not change between settings is made once per figure (:class:`Live`): shapes whose
constants never change, runs of constant affine steps composed, the Drawing the points go
into. :meth:`inbetweener.analog.Figure.draw` then evaluates each changing expression once and
composes each curve's movements, rotations and expansions as plain complex numbers.
"""

from __future__ import annotations

import cmath
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, NamedTuple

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
FloatArr = FloatArray
ComplexArr = ComplexArray
IntArr = IntArray

__all__ = ["Live", "LiveCurve", "Scalar", "Step", "then"]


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


class Step(NamedTuple):
    """One step of a curve's chain, made ready: an affine step is ``map`` (the map so far and
    the values to the map after the step); any other is ``transform``, the name of a step of
    :data:`.transforms.TRANSFORMS` applied to the points. ``at`` indexes its constants in the
    values :meth:`Live.points` is given."""

    map: Callable[[Scalar, Sequence[float]], Scalar] | None
    transform: str | None
    at: tuple[int, ...]


Map = Callable[[Scalar, Sequence[float]], Scalar]


def _affine_step(name: str, at: tuple[int, ...], fixed: Scalar | None, *, first: bool) -> Map:
    """The map of an affine step: the map so far and the values to the map after it. The
    ``first`` step of a chain is given the identity, so it is the step's own map."""
    if fixed is not None:
        m = fixed
        return (lambda p, v: m) if first else (lambda p, v: then(p, m))
    if name == "move":  # then() with (1, 0, c): the translation added
        ix, iy = at
        if first:
            return lambda p, v: (1 + 0j, 0j, complex(v[ix], v[iy]))
        return lambda p, v: (p[0], p[1], p[2] + complex(v[ix], v[iy]))
    if name == "rotate":  # then() with (r, 0, 0)
        (i,) = at
        if first:
            return lambda p, v: (cmath.exp(1j * math.radians(v[i])), 0j, 0j)

        def rotate(p: Scalar, v: Sequence[float]) -> Scalar:
            r = cmath.exp(1j * math.radians(v[i]))
            return p[0] * r, p[1] * r, p[2] * r

        return rotate
    ix, iy = at  # scale
    if first:
        return lambda p, v: _scalar_affine("scale", (v[ix], v[iy]))
    return lambda p, v: then(p, _scalar_affine("scale", (v[ix], v[iy])))


@dataclass(frozen=True)
class LiveCurve:
    """One curve made ready for single settings: its shape when its constants never change
    (with the constant steps that open its chain applied), else its primitive; the steps
    left; and where its points go."""

    shape: ComplexArr | None
    kind: str
    params: tuple[tuple[str, int], ...]  # each parameter's index in the values
    u: Arr
    steps: tuple[Step, ...]  # runs of constant affine steps composed into one map
    start: int
    stop: int

    # The last primitive made from changing parameters, by their values: a slider that
    # moves another pot leaves it as it is.
    made: dict[tuple[float, ...], ComplexArr] = field(default_factory=dict, compare=False)

    def unplaced(self, values: Sequence[float]) -> tuple[ComplexArr, Scalar]:
        """The curve's points before its trailing affine steps, and those steps and the
        canvas's map composed (``values``: as :meth:`Live.points` has them)."""
        if self.shape is not None:
            z = self.shape
        else:
            key = tuple(values[i] for _, i in self.params)
            made = self.made.get(key)
            if made is None:
                params = {k: np.array([v]) for (k, _), v in zip(self.params, key, strict=True)}
                made = PRIMITIVES[self.kind].fn(params, self.u)[0]
                made.setflags(write=False)
                self.made.clear()
                self.made[key] = made
            z = made
        pending = _IDENTITY
        for step in self.steps:
            if step.map is not None:
                pending = step.map(pending, values)
                continue
            z = _apply(pending, z)
            pending = _IDENTITY
            z = TRANSFORMS[step.transform or ""].fn(
                z[None], [np.array([values[i]]) for i in step.at]
            )[0]
        return z, pending


@dataclass(frozen=True)
class Live:
    """What :meth:`Figure.draw` makes once per figure."""

    curves: tuple[LiveCurve, ...]
    exprs: tuple[tuple[Expr, str, str], ...]  # each distinct changing one, and where it is
    constants: tuple[float, ...]  # the values after the changing ones' (see `points`)
    template: Drawing
    styles: tuple[Style, ...]
    size: int
    shapes: ComplexArr  # every curve's constant shape in its place (zeros for the others)
    owner: IntArr  # each point's curve
    # When every curve's shape never changes and its steps only map (and padding the shorter
    # ones costs little): for each curve its shape z, z̄ and 1 as three rows (zeros after a
    # shorter shape's end), and where the points are in the rows (None when all are full).
    basis: ComplexArr | None
    kept: IntArr | None

    def points(self, changing: Sequence[float]) -> FloatArr:
        """Every point of the figure on the canvas, (n, 2), for the values of the changing
        expressions (in the order of ``exprs``)."""
        values = [*changing, *self.constants]
        maps = []
        if self.basis is not None:
            flat: list[complex] = []  # every curve's (a, b, c) in turn (a flat list: faster)
            for lc in self.curves:  # each chain only maps: the points stay as they are
                pending = _IDENTITY
                for step in lc.steps:
                    pending = step.map(pending, values)  # type: ignore[misc]
                flat.extend(pending)
            # Each curve's map z ↦ a·z + b·z̄ + c (its last steps and the canvas's) applied
            # to its points: (a, b, c) times its basis (z, z̄, 1), one product for them all.
            k = np.array(flat, dtype=np.complex128).reshape(-1, 1, 3)
            rows = np.matmul(k, self.basis).reshape(-1)
            out = rows if self.kept is None else rows.take(self.kept)
        else:
            points = self.shapes.copy()
            for lc in self.curves:
                z, pending = lc.unplaced(values)
                if z is not lc.shape:
                    points[lc.start : lc.stop] = z
                maps.append(pending)
            # The same, each point given its curve's map.
            a, b, c = np.array(maps).T.copy()
            owner = self.owner
            out = points * a.take(owner)
            if b.any():
                out += np.conj(points) * b.take(owner)
            out += c.take(owner)
        xy: FloatArr = out.view(np.float64).reshape(-1, 2)
        return xy

    @classmethod
    def of(cls, fig: Figure) -> Live:
        """Made once per figure; the canvas's map (``fig.place``) ends every chain."""
        exprs: dict[str, tuple[Expr, str, str]] = {}
        for curve in fig.curves:
            for k, e in curve.params.items():
                if e.constant is None:
                    exprs.setdefault(e.text, (e, curve.name, k))
            for name, consts in curve.transforms:
                for e in consts:
                    if e.constant is None:
                        exprs.setdefault(e.text, (e, curve.name, name))
        index = {text: i for i, text in enumerate(exprs)}
        constants: list[float] = []

        def at(e: Expr) -> int:
            if e.constant is None:
                return index[e.text]
            constants.append(e.constant)
            return len(exprs) + len(constants) - 1

        curves = []
        start = 0
        for curve in fig.curves:
            u = np.linspace(0.0, 1.0, curve.samples, endpoint=not curve.closed)
            steps = list(curve.transforms)
            params_items = tuple(curve.params.items())
            axes = SCALED.get(curve.kind)
            scaled = axes is not None and any(curve.params[k].constant is None for k in axes)
            if axes is not None and scaled:
                # A changing size: the unit shape, scaled first in the curve's map.
                steps.insert(0, ("scale", (curve.params[axes.x], curve.params[axes.y])))
                params_items = tuple((k, _ONE if k in axes else e) for k, e in params_items)
            shape = None
            if all(e.constant is not None for _, e in params_items):
                params = {k: np.array([e.constant]) for k, e in params_items}
                z = PRIMITIVES[curve.kind].fn(params, u)
                while not scaled and steps and all(c.constant is not None for c in steps[0][1]):
                    name, consts = steps.pop(0)
                    z = TRANSFORMS[name].fn(z, [np.array([c.constant]) for c in consts])
                shape = z[0]
                shape.setflags(write=False)
            stop = start + curve.samples
            made = tuple((k, at(e)) for k, e in params_items)
            ready = _fold(steps, at, fig.place)
            curves.append(LiveCurve(shape, curve.kind, made, u, ready, start, stop))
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
        shapes.setflags(write=False)
        sizes = np.array([c.stop - c.start for c in curves])
        width = int(sizes.max())
        basis = kept = None
        # The rows only when every curve only maps a shape made once, and the padding of the
        # shorter curves stays small (one long curve among many short ones would make the
        # rows many times the points).
        only_maps = all(c.shape is not None and all(s.map for s in c.steps) for c in curves)
        if only_maps and len(curves) * width <= 2 * start + 4096:
            basis = np.zeros((len(curves), 3, width), dtype=np.complex128)
            for i, c in enumerate(curves):
                assert c.shape is not None  # (only_maps)
                basis[i, 0, : sizes[i]] = c.shape
                basis[i, 1, : sizes[i]] = np.conj(c.shape)
                basis[i, 2, : sizes[i]] = 1.0
            inside = np.arange(width) < sizes[:, None]
            kept = None if inside.all() else np.flatnonzero(inside)
        return cls(
            tuple(curves),
            tuple(exprs.values()),
            tuple(constants),
            template,
            styles,
            start,
            shapes,
            owner,
            basis,
            kept,
        )


def _fold(
    steps: Sequence[tuple[str, tuple[Expr, ...]]], at: Callable[[Expr], int], place: Scalar
) -> tuple[Step, ...]:
    """The steps made ready, then ``place``, each run of constant affine steps composed into
    one map."""
    ready: list[tuple[str, tuple[int, ...], Scalar | None]] = []
    run: Scalar | None = None  # the constant affine steps not yet written out
    for name, consts in steps:
        if name in AFFINE and all(e.constant is not None for e in consts):
            m = _scalar_affine(name, [float(e.constant or 0.0) for e in consts])
            run = m if run is None else then(run, m)
            continue
        if run is not None:
            ready.append(("=", (), run))
            run = None
        ready.append((name, tuple(at(e) for e in consts), None))
    ready.append(("=", (), place if run is None else then(run, place)))
    return tuple(
        Step(_affine_step(name, idx, fixed, first=k == 0), None, idx)
        if name == "=" or name in AFFINE
        else Step(None, name, idx)
        for k, (name, idx, fixed) in enumerate(ready)
    )
