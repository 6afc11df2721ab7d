"""Figures made of equations, their potentiometers, and keyframed tracks (SPEC section 5).

A :class:`Figure` is a named set of curves; each curve is a primitive (circle, ellipse,
spiral, parabola, hyperbola, line) with constants, followed by a chain of coordinate
transformations. Every constant is a number or an expression of the potentiometers, of ``t``
(seconds) and of ``f`` (the frame index). ``figure.draw(values)`` gives the Drawing for one
setting of the pots (turned by hand); ``figure.evaluate`` gives many frames at once (turned by
a program through :class:`Track` s).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from .._types import ComplexArray, FloatArray
from ..core.drawing import Drawing
from ..expr import Expr, ExprError
from ..style import Style
from .live import Live
from .pots import FigureError, Pot, Track
from .primitives import PRIMITIVES
from .transforms import AFFINE, TRANSFORMS, Affine, affine_of, apply_affine, compose

Arr = FloatArray
ComplexArr = ComplexArray

__all__ = ["Curve", "Figure", "FigureDrawing", "FigureError", "Pot", "Track"]

_ZERO = np.float64(0.0)


@dataclass(frozen=True)
class Curve:
    """One curve of a figure: a primitive, its constants, its transformations, its style."""

    name: str
    kind: str
    params: dict[str, Expr]
    transforms: tuple[tuple[str, tuple[Expr, ...]], ...]
    style: Style
    samples: int
    closed: bool


class FigureDrawing(NamedTuple):
    """What ``figure.draw`` returns: the Drawing and one style per stroke."""

    drawing: Drawing
    styles: tuple[Style, ...]


@dataclass(frozen=True)
class Figure:
    """A named set of curves driven by potentiometers (SPEC section 5)."""

    name: str
    pots: tuple[Pot, ...]
    curves: tuple[Curve, ...]
    clamp: bool = True
    origin: tuple[float, float] = (0.0, 0.0)
    scale: float = 1.0
    description: str = ""

    @property
    def pot_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.pots)

    def _pot_values(self, values: Mapping[str, ArrayLike] | None, frames: int) -> dict[str, Arr]:
        values = dict(values or {})
        unknown = sorted(set(values) - set(self.pot_names))
        if unknown:
            raise FigureError(
                f"figure {self.name!r}: unknown pot {unknown[0]!r} (pots: "
                f"{', '.join(self.pot_names)})"
            )
        out: dict[str, Arr] = {}
        for pot in self.pots:
            raw = np.asarray(values.get(pot.name, pot.default), dtype=np.float64)
            arr = np.broadcast_to(raw, (frames,)).astype(np.float64)
            if not np.all(np.isfinite(arr)):
                raise FigureError(f"figure {self.name!r}: pot {pot.name!r} must be finite")
            out[pot.name] = pot.check(arr, clamp=self.clamp, figure=self.name)
        return out

    def moved_by(self, pot: str) -> tuple[bool, ...]:
        """Per curve (one stroke each), whether any of its constants names ``pot``: a curve
        that does not is drawn alike at every setting of that pot. Read from the
        expressions, not from drawn points, whose last bits may differ between settings
        with the numpy build's vector paths."""
        return tuple(
            any(pot in e.names for e in curve.params.values())
            or any(pot in c.names for _, consts in curve.transforms for c in consts)
            for curve in self.curves
        )

    def evaluate(
        self,
        values: Mapping[str, ArrayLike] | None = None,
        *,
        frames: int = 1,
        t: ArrayLike | None = None,
        fps: float = 12.0,
        f: ArrayLike | None = None,
    ) -> list[ComplexArr]:
        """Every curve for ``frames`` settings at once: one (frames, samples) complex array
        per curve, in the figure's placed coordinates (y down, like the canvas).

        ``f`` is each setting's frame position (default 0, 1, …) and ``t`` its time in
        seconds (default f / fps)."""
        env: dict[str, Any] = self._pot_values(values, frames)
        f = (
            np.arange(frames, dtype=np.float64)
            if f is None
            else np.broadcast_to(np.asarray(f, dtype=np.float64), (frames,))
        )
        env["f"] = f
        env["t"] = (
            np.broadcast_to(np.asarray(t, dtype=np.float64), (frames,))
            if t is not None
            else f / fps
        )
        ox, oy = self.origin
        # Figure units have y up, the canvas y down: x' = ox + s·x, y' = oy − s·y, i.e.
        # z' = s·z̄ + (ox + i·oy), the last affine map of every curve.
        place: Affine = (
            np.zeros(frames, np.complex128),
            np.full(frames, self.scale, np.complex128),
            np.full(frames, ox + 1j * oy, np.complex128),
        )
        return [self._curve(curve, env, frames, place) for curve in self.curves]

    def _curve(
        self, curve: Curve, env: Mapping[str, Any], frames: int, place: Affine
    ) -> ComplexArr:
        """One curve for all frames (SPEC section 5, Figure 2).

        Leading steps whose constants never change are applied to a single shape; the
        movements, rotations and expansions after them compose into one per-frame affine
        map z ↦ a·z + b·z̄ + c, applied with one matrix product.
        """
        fn = PRIMITIVES[curve.kind].fn
        u = np.linspace(0.0, 1.0, curve.samples, endpoint=not curve.closed)
        rows = 1 if all(e.constant is not None for e in curve.params.values()) else frames
        params = {
            k: _per_frame(e, env, rows, self.name, curve.name, k) for k, e in curve.params.items()
        }
        z = fn(params, u)
        steps = list(curve.transforms)
        while steps and z.shape[0] == 1 and all(c.constant is not None for c in steps[0][1]):
            name, consts = steps.pop(0)
            z = TRANSFORMS[name].fn(z, [np.array([c.constant]) for c in consts])
        pending: Affine | None = None
        for name, consts in steps:
            values = [_per_frame(c, env, frames, self.name, curve.name, name) for c in consts]
            if name in AFFINE:
                m = affine_of(name, values)
                pending = m if pending is None else compose(pending, m)
                continue
            if pending is not None:
                z = apply_affine(pending, z)
                pending = None
            z = TRANSFORMS[name].fn(np.broadcast_to(z, (frames, z.shape[1])), values)
        total = place if pending is None else compose(pending, place)
        return apply_affine(total, z)

    def draw(self, values: Mapping[str, float] | None = None, *, t: float = 0.0) -> FigureDrawing:
        """The figure for one setting of the pots (missing ones take their defaults), as a
        slider gives them: the same curves as :meth:`evaluate`, made for one setting.

        Each distinct expression is evaluated once, the movements, rotations and expansions
        of a curve compose into one map of plain numbers, shapes whose constants never
        change are made once, and the points go into a Drawing made once (its strokes
        checked then): thousands of figures a second.
        """
        live = self._live
        # numpy floats, so one setting's arithmetic is a batch's (1/0 is inf, refused), and
        # each name is read as it is (no array made of it: see Expr.number)
        env = {"t": np.float64(t), "f": _ZERO}
        for k, v in self._pot_setting(values).items():
            env[k] = np.float64(v)
        changing = []
        with np.errstate(all="ignore"):  # once for all the expressions (see Expr.number)
            for e, curve, what in live.exprs:
                try:
                    changing.append(e.number(env))
                except ExprError as exc:
                    raise FigureError(
                        f"figure {self.name!r}, curve {curve!r}, {what}: {exc}"
                    ) from None
        xy = live.points(changing)
        return FigureDrawing(live.template.with_points(xy), live.styles)

    def _pot_setting(self, values: Mapping[str, float] | None) -> dict[str, float]:
        """:meth:`_pot_values` for one setting of plain numbers (the same checks)."""
        values = values or {}
        plain = all(type(v) in (float, int) for v in values.values())
        if not plain or not values.keys() <= set(self.pot_names):
            # Arrays, or unknown names (which the general path names in its error).
            return {k: float(v[0]) for k, v in self._pot_values(values, 1).items()}
        out = {}
        for pot in self.pots:
            v = float(values.get(pot.name, pot.default))
            if not math.isfinite(v):
                raise FigureError(f"figure {self.name!r}: pot {pot.name!r} must be finite")
            if self.clamp:
                v = min(max(v, pot.low), pot.high)
            elif not pot.low <= v <= pot.high:
                pot.check(np.array([v]), clamp=False, figure=self.name)
            out[pot.name] = v
        return out

    @property
    def place(self) -> tuple[complex, complex, complex]:
        """The last map of every curve: figure units (y up) to the canvas (y down), z ↦
        scale·z̄ + (x + i·y) of the ``origin``."""
        return 0j, complex(self.scale), complex(*self.origin)

    @functools.cached_property
    def _live(self) -> Live:
        return Live.of(self)

    def _to_drawing(self, samples: Sequence[ComplexArr]) -> FigureDrawing:
        drawing = Drawing.from_polylines(
            [np.stack([z.real, z.imag], axis=1) for z in samples],
            closed=[c.closed for c in self.curves],
        )
        return FigureDrawing(drawing, tuple(c.style for c in self.curves))

    def interact(self, **options: Any) -> Any:
        """One slider per pot in a Jupyter notebook, redrawing the figure as they move
        (needs ``pip install "inbetweener[notebook]"``); the options are those of
        :func:`inbetweener.notebook.interact_figure`, which this calls."""
        from ..notebook import interact_figure  # the notebook face, only when asked for

        return interact_figure(self, **options)

    def __repr__(self) -> str:
        return f"Figure({self.name!r}, pots {', '.join(self.pot_names)}, {len(self.curves)} curves)"


def _per_frame(
    e: Expr, env: Mapping[str, Any], frames: int, figure: str, curve: str, what: str
) -> Arr:
    try:
        value = e(env)
    except ExprError as exc:
        raise FigureError(f"figure {figure!r}, curve {curve!r}, {what}: {exc}") from None
    return np.broadcast_to(np.asarray(value, dtype=np.float64), (frames,))
