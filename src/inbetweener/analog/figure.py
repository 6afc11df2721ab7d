"""Figures made of equations, their potentiometers, and keyframed tracks (SPEC section 5).

A :class:`Figure` is a named set of curves; each curve is a primitive (circle, ellipse,
spiral, parabola, hyperbola, line) with constants, followed by a chain of coordinate
transformations. Every constant is a number or an expression of the potentiometers, of ``t``
(seconds) and of ``f`` (the frame index). ``figure.draw(values)`` gives the Drawing for one
setting of the pots (turned by hand); ``figure.evaluate`` gives many frames at once (turned by
a program through :class:`Track` s).
"""

from __future__ import annotations

import cmath
import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from .._types import ComplexArray, FloatArray, IntArray
from ..core.drawing import Drawing
from ..core.timing import Linear, Timing, TimingError
from ..expr import Expr, ExprError, compile_expr
from ..style import Style, parse_colour
from .primitives import PRIMITIVES, SCALED
from .transforms import AFFINE, TRANSFORMS, Affine, affine_of, apply_affine, compose

Arr = FloatArray
ComplexArr = ComplexArray
IntArr = IntArray

__all__ = ["Curve", "Figure", "FigureDrawing", "FigureError", "Pot", "Track", "figure_from_json"]

TIME_NAMES = frozenset({"t", "f"})


class FigureError(ExprError):
    """A figure, a pot value or a track that cannot be used; the message says where."""


@dataclass(frozen=True)
class Pot:
    """A potentiometer: a named parameter with a range and a default."""

    name: str
    low: float
    high: float
    default: float

    @property
    def range(self) -> tuple[float, float]:
        return (self.low, self.high)

    def check(self, values: Arr, *, clamp: bool, figure: str) -> Arr:
        if clamp:
            return np.clip(values, self.low, self.high)
        bad = (values < self.low) | (values > self.high)
        if np.any(bad):
            v = float(np.asarray(values)[bad].flat[0])
            raise FigureError(
                f"figure {figure!r}: pot {self.name!r} set to {v:g}, outside its "
                f"range {self.low:g} … {self.high:g}"
            )
        return values


@dataclass(frozen=True)
class Track:
    """Keyframed values of one pot: (frame, value) keys, eased by ``timing`` between keys.

    The track passes exactly through every key; before the first key it holds the first
    value, after the last key the last.
    """

    pot: str
    keys: tuple[tuple[int, float], ...]
    timing: Timing = field(default_factory=Linear)

    def __post_init__(self) -> None:
        frames = [k for k, _ in self.keys]
        if not self.keys:
            raise TimingError(f"track {self.pot!r}: needs at least one (frame, value) key")
        if frames != sorted(frames) or len(set(frames)) != len(frames):
            raise TimingError(f"track {self.pot!r}: key frames must increase, got {frames}")

    def values(self, frames: int) -> Arr:
        """The track at every whole frame 0 … frames − 1."""
        return self.at(np.arange(frames, dtype=np.float64))

    def at(self, frame: ArrayLike) -> Arr:
        """The track at frame positions ``frame`` (reals: time is continuous)."""
        f = np.atleast_1d(np.asarray(frame, dtype=np.float64))
        kf = np.array([k for k, _ in self.keys], dtype=np.float64)
        kv = np.array([v for _, v in self.keys], dtype=np.float64)
        if len(kf) == 1:
            return np.full(len(f), kv[0])
        seg = np.clip(np.searchsorted(kf, f, side="right") - 1, 0, len(kf) - 2)
        u = np.clip((f - kf[seg]) / (kf[seg + 1] - kf[seg]), 0.0, 1.0)
        eased = self.timing.at(u)
        out = np.asarray(kv[seg] + (kv[seg + 1] - kv[seg]) * eased, dtype=np.float64)
        exact = np.isin(f, kf)
        out[exact] = kv[np.searchsorted(kf, f[exact])]
        return out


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
        fn, _, _ = PRIMITIVES[curve.kind]
        u = np.linspace(0.0, 1.0, curve.samples, endpoint=not curve.closed)
        rows = 1 if all(e.constant is not None for e in curve.params.values()) else frames
        params = {
            k: _per_frame(e, env, rows, self.name, curve.name, k) for k, e in curve.params.items()
        }
        z = fn(params, u)
        steps = list(curve.transforms)
        while steps and z.shape[0] == 1 and all(c.constant is not None for c in steps[0][1]):
            name, consts = steps.pop(0)
            z = TRANSFORMS[name][0](z, [np.array([c.constant]) for c in consts])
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
            z = TRANSFORMS[name][0](np.broadcast_to(z, (frames, z.shape[1])), values)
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
        env: dict[str, float] = {"t": float(t), "f": 0.0}
        env |= self._pot_setting(values)
        known: dict[str, float] = {}
        with np.errstate(all="ignore"):  # once for all the expressions (see Expr.number)
            for e, curve, what in live.exprs:
                try:
                    known[e.text] = e.number(env)
                except ExprError as exc:
                    raise FigureError(
                        f"figure {self.name!r}, curve {curve!r}, {what}: {exc}"
                    ) from None
        # Every curve's points before its last affine steps, then all the curves' maps
        # (those steps and the canvas's) applied at once: z ↦ a·z + b·z̄ + c per point.
        points = live.shapes.copy()
        a, b, c = (np.empty(len(live.curves), dtype=np.complex128) for _ in range(3))
        place = self.place
        for i, lc in enumerate(live.curves):
            z, pending = lc.unplaced(known)
            if z is not lc.shape:
                points[lc.start : lc.stop] = z
            a[i], b[i], c[i] = _then(pending, place)
        owner = live.owner
        out = points * a.take(owner)
        out += np.conj(points) * b.take(owner)
        out += c.take(owner)
        xy = out.view(np.float64).reshape(-1, 2)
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
    def _live(self) -> _Live:
        return _Live.of(self)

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


def _then(first: Scalar, then: Scalar) -> Scalar:
    """:func:`.transforms.compose` for one setting: ``then ∘ first``."""
    a1, b1, c1 = first
    a2, b2, c2 = then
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
class _LiveCurve:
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
                made = PRIMITIVES[self.kind][0](params, self.u)[0]
                made.setflags(write=False)
                self.made.clear()
                self.made[key] = made
            z = made
        pending = _IDENTITY
        if self.scale is not None:
            pending = _scalar_affine("scale", [value(self.scale[0]), value(self.scale[1])])
        for name, consts, fixed in self.steps:
            if fixed is not None:  # a run of constant affine steps, composed once
                pending = _then(pending, fixed)
                continue
            values = [value(e) for e in consts]
            if name == "move":  # _then with (1, 0, c): the translation added
                pending = (pending[0], pending[1], pending[2] + complex(values[0], values[1]))
                continue
            if name in AFFINE:
                pending = _then(pending, _scalar_affine(name, values))
                continue
            z = _apply(pending, z)
            pending = _IDENTITY
            z = TRANSFORMS[name][0](z[None], [np.array([v]) for v in values])[0]
        return z, pending


@dataclass(frozen=True)
class _Live:
    """What :meth:`Figure.draw` makes once per figure."""

    curves: tuple[_LiveCurve, ...]
    exprs: tuple[tuple[Expr, str, str], ...]  # each distinct changing one, and where it is
    template: Drawing
    styles: tuple[Style, ...]
    size: int
    shapes: ComplexArr  # every curve's constant shape in its place (zeros for the others)
    owner: IntArr  # each point's curve

    @classmethod
    def of(cls, fig: Figure) -> _Live:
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
                z = PRIMITIVES[curve.kind][0](params, u)
                while scale is None and steps and all(c.constant is not None for c in steps[0][1]):
                    name, consts = steps.pop(0)
                    z = TRANSFORMS[name][0](z, [np.array([c.constant]) for c in consts])
                shape = z[0]
                shape.setflags(write=False)
            stop = start + curve.samples
            curves.append(
                _LiveCurve(shape, curve.kind, params_items, u, _fold(steps), start, stop, scale)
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
                m = _then(out.pop()[2] or _IDENTITY, m)
            out.append(("=", (), m))
        else:
            out.append((name, tuple(consts), None))
    return tuple(out)


def _per_frame(
    e: Expr, env: Mapping[str, Any], frames: int, figure: str, curve: str, what: str
) -> Arr:
    try:
        value = e(env)
    except ExprError as exc:
        raise FigureError(f"figure {figure!r}, curve {curve!r}, {what}: {exc}") from None
    return np.broadcast_to(np.asarray(value, dtype=np.float64), (frames,))


# -- from JSON ---------------------------------------------------------------------------------


def _style(obj: Any, where: str) -> Style:
    if obj is None:
        return Style()
    if not isinstance(obj, dict):
        raise FigureError(f"{where}: expected a style object")
    try:
        fill = parse_colour(obj["fill"]) if obj.get("fill") else None
        return Style(
            width=float(obj.get("width", 2.0)),
            color=parse_colour(obj.get("color", "#1a1a1a")),
            fill=fill,
            curve="polyline",
        )
    except (ValueError, TypeError) as exc:
        raise FigureError(f"{where}: {exc}") from None


def figure_from_json(obj: Any, *, where: str = "figure") -> Figure:
    """Build a Figure from its JSON description; errors name the figure, curve and text."""
    if not isinstance(obj, dict):
        raise FigureError(f"{where}: expected an object")
    name = str(obj.get("name", "figure"))
    here = f"figure {name!r}"
    pots = []
    for pname, spec in dict(obj.get("pots", {})).items():
        try:
            low, high = (float(v) for v in spec.get("range", (0.0, 1.0)))
            default = float(spec.get("default", low))
        except (TypeError, ValueError, AttributeError):
            raise FigureError(
                f"{here}, pot {pname!r}: expected range [low, high] and a default"
            ) from None
        if not (low <= default <= high):
            raise FigureError(
                f"{here}, pot {pname!r}: default {default:g} is outside {low:g} … {high:g}"
            )
        pots.append(Pot(pname, low, high, default))
    names = frozenset(p.name for p in pots) | TIME_NAMES
    styles = {k: _style(v, f"{here}, style {k!r}") for k, v in dict(obj.get("styles", {})).items()}
    curves = []
    for k, spec in enumerate(obj.get("curves", [])):
        cname = str(spec.get("name", f"curve {k}"))
        cw = f"{here}, curve {cname!r}"
        kind = spec.get("kind")
        if kind not in PRIMITIVES:
            raise FigureError(
                f"{cw}: unknown kind {kind!r}; expected one of {', '.join(PRIMITIVES)}"
            )
        _, defaults, closable = PRIMITIVES[kind]
        raw = dict(defaults) | dict(spec.get("params", {}))
        unknown = sorted(set(raw) - set(defaults))
        if unknown:
            raise FigureError(
                f"{cw}: unknown parameter {unknown[0]!r} for a {kind}; expected "
                f"{', '.join(defaults)}"
            )
        params = {p: compile_expr(v, names=names, where=f"{cw}, {p}") for p, v in raw.items()}
        transforms = []
        for step in spec.get("transforms", []):
            if not isinstance(step, list) or not step or step[0] not in TRANSFORMS:
                raise FigureError(
                    f"{cw}: transformation {step!r}; expected [name, constants…] "
                    f"with name one of {', '.join(TRANSFORMS)}"
                )
            tname, count = step[0], TRANSFORMS[step[0]][1]
            if len(step) - 1 != count:
                raise FigureError(f"{cw}: {tname} takes {count} constant(s), got {len(step) - 1}")
            transforms.append(
                (
                    tname,
                    tuple(compile_expr(c, names=names, where=f"{cw}, {tname}") for c in step[1:]),
                )
            )
        style_name = spec.get("style")
        if style_name is not None and style_name not in styles:
            raise FigureError(f"{cw}: style {style_name!r} does not exist")
        sweep = raw.get("sweep", 0)
        closed = closable and isinstance(sweep, (int, float)) and abs(float(sweep)) >= 360
        samples = int(spec.get("samples", 256))
        if not 3 <= samples <= 100_000:
            raise FigureError(f"{cw}: samples must be 3 … 100000, got {samples}")
        curves.append(
            Curve(
                cname,
                kind,
                params,
                tuple(transforms),
                styles.get(style_name, Style()) if style_name else Style(),
                samples,
                closed,
            )
        )
    if not curves:
        raise FigureError(f"{here}: a figure needs at least one curve")
    place = dict(obj.get("place", {}))
    return Figure(
        name,
        tuple(pots),
        tuple(curves),
        clamp=obj.get("out_of_range", "clamp") == "clamp",
        origin=(float(place.get("x", 0.0)), float(place.get("y", 0.0))),
        scale=float(place.get("scale", 1.0)),
        description=str(obj.get("description", "")),
    )
