"""From a validated scene model to a :class:`Scene`: one compiler per shot kind.

Each shot kind's record (:data:`inbetweener.records.SHOT_KINDS`) names its compiler, here
in :data:`SHOT_COMPILERS` (kind -> function), so a new kind is one record and its compiler.
Layers are compiled in order; a carried layer's carrier is resolved by name, its part by
name or index, and carrying in a circle is refused.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from ..limits import MAX_SCENE_FRAMES
from ..records import SHOT_KINDS, resolve
from .clips import Clip, MotionClip, TurnClip
from .context import Context, Loc, Parsed
from .timeline import Carry, Scene, SceneLayer

if TYPE_CHECKING:
    from .model import CarryModel, LayerModel, SceneModel

__all__ = ["SHOT_COMPILERS", "compile_scene"]

ShotCompiler = Callable[[Context, Any, Loc], Clip]

# Each shot kind's compiler, as its record names it (records.SHOT_KINDS).
SHOT_COMPILERS: dict[str, ShotCompiler] = {
    name: cast(ShotCompiler, resolve(kind.compiler)) for name, kind in SHOT_KINDS.items()
}


def _start(ctx: Context, lm: LayerModel, loc: Loc) -> float:
    """The layer's first frame at the scene's rate; one past the scene's last is refused
    (a start of "100000000s" would be a scene of a billion frames)."""
    if isinstance(lm.start, str):
        seconds = float(lm.start[:-1])  # digits only (the model's pattern): inf at worst
        start = seconds * ctx.fps
        if not start < MAX_SCENE_FRAMES:
            raise ctx.fail(
                [*loc, "start"],
                f"{lm.start[:20]}{'…' * (len(lm.start) > 20)} at {ctx.fps:g} fps is frame "
                f"{_count(start)}; a scene has at most {MAX_SCENE_FRAMES:,} frames",
            )
        return start
    return float(lm.start)


def _count(frames: float) -> str:
    return f"{frames:,.0f}" if frames < 1e15 else "past 10^15"


def _check_end(ctx: Context, layer: SceneLayer, loc: Loc) -> None:
    if layer.end > MAX_SCENE_FRAMES:
        raise ctx.fail(
            loc,
            f"the layer ends at frame {_count(layer.end)} (its shots last {layer.duration:,} "
            f"frames from frame {_count(layer.start)}), {_count(layer.end / ctx.fps)} s at "
            f"{ctx.fps:g} fps; a scene has at most "
            f"{MAX_SCENE_FRAMES:,} frames",
        )


def _carry_points(
    ctx: Context, lm: LayerModel, carrier: LayerModel, carry: CarryModel, loc: Loc
) -> tuple[int, int]:
    """The carrier's two points (its own numbering) named by a part or given directly."""
    if carry.part is None:
        assert carry.tip is not None and carry.base is not None
        return carry.tip, carry.base
    for shot in carrier.shots:
        parts = getattr(shot, "parts", None) or []
        if isinstance(carry.part, int):
            if carry.part < len(parts):
                pm = parts[carry.part]
            else:
                continue
        else:
            named = [p for p in parts if p.name == carry.part]
            if not named:
                continue
            pm = named[0]
        tip = pm.tip if pm.tip is not None else pm.first
        base = pm.base if pm.base is not None else pm.last
        if not (isinstance(tip, int) and isinstance(base, int)):
            raise ctx.fail(
                [*loc, "part"], f"part {carry.part!r} has coordinates, not points, for tip or base"
            )
        return tip, base
    names = sorted({p.name for s in carrier.shots for p in getattr(s, "parts", []) if p.name})
    raise ctx.fail(
        [*loc, "part"],
        f"layer {carrier.name!r} has no part {carry.part!r} (named parts: "
        f"{', '.join(names) or 'none'})",
    )


def _order(ctx: Context, layers: list[LayerModel]) -> list[int]:
    """Carriers before what they carry; a circle is refused naming every layer in it."""
    index = {lm.name: k for k, lm in enumerate(layers)}
    order: list[int] = []
    state: dict[int, int] = {}

    def visit(k: int, chain: list[int]) -> None:
        if state.get(k) == 2:
            return
        if k in chain:
            circle = " -> ".join(layers[i].name for i in [*chain[chain.index(k) :], k])
            raise ctx.fail(
                ["layers", k, "carried_by"], f"layers carry each other in a circle ({circle})"
            )
        carry = layers[k].carried_by
        if carry is not None:
            if carry.layer not in index:
                raise ctx.fail(
                    ["layers", k, "carried_by", "layer"],
                    f"layer {carry.layer!r} does not exist (layers: "
                    f"{', '.join(lm.name for lm in layers)})",
                )
            visit(index[carry.layer], [*chain, k])
        state[k] = 2
        order.append(k)

    for k in range(len(layers)):
        visit(k, [])
    return order


def compile_scene(
    model: SceneModel,
    *,
    source: str,
    document: dict[str, Any],
    locate: Any = None,
    parsed: Parsed | None = None,
) -> Scene:
    """The scene of a validated model; ``parsed`` keeps the drawings and paths parsed, to
    be reused by the next compile where they did not change."""
    ctx = Context(model, source, locate, parsed=parsed)
    ctx.build()
    layers_m = list(model.layers)
    order = _order(ctx, layers_m)
    index = {lm.name: k for k, lm in enumerate(layers_m)}
    built: dict[int, SceneLayer] = {}
    for k in order:
        lm = layers_m[k]
        loc: Loc = ["layers", k]
        start = _start(ctx, lm, loc)
        clips = tuple(
            SHOT_COMPILERS[shot.kind](ctx, shot, [*loc, "shots", i])
            for i, shot in enumerate(lm.shots)
        )
        carry = None
        if lm.carried_by is not None:
            c = lm.carried_by
            here: Loc = [*loc, "carried_by"]
            carrier_k = index[c.layer]
            carrier = built[carrier_k]
            tip, base = _carry_points(ctx, lm, layers_m[carrier_k], c, here)
            for ci, clip in enumerate(carrier.clips):
                if isinstance(clip, TurnClip):
                    raise ctx.fail(
                        here,
                        f"layer {c.layer!r} cannot carry: its shot {ci} is a turning head, "
                        "whose strokes change from frame to frame",
                    )
                size = len(clip.layers(np.zeros(1))[0].drawing)
                if isinstance(clip, MotionClip) and clip.transitions[0].index_map is not None:
                    size = len(clip.transitions[0].index_map)
                if max(tip, base) >= size:
                    raise ctx.fail(
                        here,
                        f"point {max(tip, base)} does not exist in layer {c.layer!r}'s shot {ci} "
                        f"({size} points)",
                    )
            carry = Carry(carrier_k, tip, base)
        built[k] = SceneLayer(lm.name, clips, start, lm.after, lm.opacity, lm.visible, carry)
        _check_end(ctx, built[k], loc)
    layers = tuple(built[k] for k in range(len(layers_m)))
    uses = {what: tuple(sorted(v)) for what, v in ctx.uses.items()}
    scene = Scene(
        model,
        source,
        layers,
        tuple(order),
        ctx.drawings,
        ctx.styles,
        document,
        uses,
        drawing_styles=ctx.drawing_styles,
    )
    # Where each carrier's points sit in its first frame: the pegs' reference.
    fixed = list(layers)
    # The carriers' similarities at each first frame, kept: a chain of carried layers is
    # placed in linear time (a carrier is placed before the layers it carries).
    memos: dict[float, dict[int, Any]] = {}
    for k in order:
        layer = fixed[k]
        if layer.carry is None:
            continue
        carrier = fixed[layer.carry.layer]
        first = np.array([carrier.start])
        ref = _scene_with(scene, fixed).world_points(
            layer.carry.layer,
            first,
            [layer.carry.tip, layer.carry.base],
            memo=memos.setdefault(carrier.start, {}),
        )
        tip_z, base_z = complex(ref[0, 0]), complex(ref[0, 1])
        if tip_z == base_z:
            raise ctx.fail(
                ["layers", k, "carried_by"],
                f"points {layer.carry.tip} and {layer.carry.base} of layer {carrier.name!r} "
                "coincide in its first frame: the peg needs two distinct points",
            )
        fixed[k] = dataclasses.replace(
            layer, carry=dataclasses.replace(layer.carry, ref_tip=tip_z, ref_base=base_z)
        )
    return _scene_with(scene, fixed)


def _scene_with(scene: Scene, layers: list[SceneLayer]) -> Scene:
    return dataclasses.replace(scene, layers=tuple(layers))
