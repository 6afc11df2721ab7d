"""Shots of drawn keys: ``hold``, ``type1`` (chained keys) and ``type2`` (SPEC section 4).

Each compiler checks what the shot refers to, with located errors, and returns a clip that
computes its frames only when asked for. The motion of every representative point is
checked over the whole shot at load time (cheap: two points per frame), so a tip and base
that meet halfway are reported by ``inbetweener check``, not in the middle of a render.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.drawing import Drawing, DrawingError
from ..core.inbetween import Part, first_difference, inbetween
from ..core.paths import MotionPath, motion
from ..core.similarity import PathsAbout
from ..core.timing import TimingError
from ..style import Style
from .clips import MotionClip, StillClip, Transition
from .context import Context, Loc

if TYPE_CHECKING:
    from .model import HoldShot, PartModel, Type1Shot, Type2Shot

__all__ = ["compile_hold", "compile_type1", "compile_type2"]


def compile_hold(ctx: Context, shot: HoldShot, loc: Loc) -> StillClip:
    d = ctx.drawing(shot.drawing, [*loc, "drawing"])
    holes = ctx.drawing_compound.get(shot.drawing, ())
    return StillClip(d, ctx.drawing_styles[shot.drawing], shot.frames, compound=holes)


def _path(ctx: Context, ref: str | list[str] | None, transition: int, count: int, loc: Loc) -> Any:
    if ref is None:
        return None
    if isinstance(ref, list):
        if len(ref) != count:
            raise ctx.fail(loc, f"{len(ref)} paths given for {count} transitions")
        return ctx.path(ref[transition], [*loc, transition])
    return ctx.path(ref, loc)


def _parent_index(ctx: Context, parts: list[PartModel], k: int, loc: Loc) -> int | None:
    parent = parts[k].parent
    if parent is None:
        return None
    if isinstance(parent, str):
        named = [i for i, p in enumerate(parts) if p.name == parent]
        if not named:
            known = ", ".join(p.name for p in parts if p.name) or "no part has a name"
            raise ctx.fail(loc, f"part {parent!r} does not exist (parts: {known})")
        parent = named[0]
    if not 0 <= parent < len(parts) or parent == k:
        raise ctx.fail(loc, f"part {parent} does not exist; the shot has {len(parts)} parts")
    return parent


def compile_parts(
    ctx: Context,
    parts: list[PartModel],
    d: Drawing,
    dname: str,
    loc: Loc,
    *,
    transition: int,
    count: int,
    shot_timing: Any,
    coords_ok: bool,
    shot_turn: Any = None,
    about: PathsAbout = "centre",
) -> list[Part]:
    """The shot's parts for transition ``transition`` of ``count``. In Type I (no
    coordinates for tip and base) a path may be left out: it is made from the keys (SPEC
    section 4, beyond the paper), turned by the part's ``turn`` or else, for a part without
    a parent, the shot's."""
    out = []
    for k, pm in enumerate(parts):
        here: Loc = [*loc, "parts", k]
        first = ctx.point(pm.first, d, dname, [*here, "first"], coords_ok=False)
        last = ctx.point(pm.last, d, dname, [*here, "last"], coords_ok=False)
        if last < first:
            raise ctx.fail([*here, "last"], f"last point {last} comes before first {first}")
        parent = _parent_index(ctx, parts, k, [*here, "parent"])
        spec = pm.timing if pm.timing is not None else shot_timing
        timing_loc: Loc = [*here, "timing"] if pm.timing is not None else [*loc, "timing"]
        tip = (
            None
            if pm.tip is None
            else ctx.point(pm.tip, d, dname, [*here, "tip"], coords_ok=coords_ok)
        )
        base = (
            None
            if pm.base is None
            else ctx.point(pm.base, d, dname, [*here, "base"], coords_ok=coords_ok)
        )
        for which, ref in (("tip_path", pm.tip_path), ("base_path", pm.base_path)):
            if ref is None and parent is None and coords_ok:
                raise ctx.fail(
                    [*here, which],
                    "required field is missing (a Type II part needs its paths; only a "
                    "nested part may leave out the path of a point that belongs to its parent)",
                )
        turn_ref, turn_loc = (
            (pm.turn, [*here, "turn"])
            if pm.turn is not None or parent is not None
            else (shot_turn, [*loc, "turn"])
        )
        out.append(
            Part(
                first,
                last,
                tip=tip,
                base=base,
                tip_path=_path(ctx, pm.tip_path, transition, count, [*here, "tip_path"]),
                base_path=_path(ctx, pm.base_path, transition, count, [*here, "base_path"]),
                timing=ctx.timing(spec, timing_loc),
                parent=parent,
                turn=_turn(ctx, turn_ref, transition, count, turn_loc),
                about=about if parent is None else "centre",
            )
        )
    return out


def _turn(ctx: Context, ref: Any, transition: int, count: int, loc: Loc) -> float | None:
    if isinstance(ref, list):
        if len(ref) != count:
            raise ctx.fail(loc, f"{len(ref)} turns given for {count} transitions")
        ref = ref[transition]
    return None if ref is None else float(ref)


def _lines(parts: Sequence[Part]) -> tuple[Any, ...]:
    return tuple(
        p.line
        for part in parts
        for p in (part.tip_path, part.base_path)
        if isinstance(p, MotionPath)
    )


def _check(ctx: Context, t: Transition, loc: Loc) -> None:
    """Errors at load, not mid-render: the keys at both ends, and every frame's
    representative points where both have paths (two points per frame: cheap)."""
    try:
        inbetween(
            t.start, t.end, parts=t.parts, frames=t.frames, method=t.method,
            keep_size=t.keep_size, at=[0, t.frames - 1],
        )  # fmt: skip
        for k, part in enumerate(t.parts):
            if part.tip_path is None or part.base_path is None:
                continue
            tips = motion(part.tip_path, t.frames, part.timing, name=f"part {k}: tip_path")
            bases = motion(part.base_path, t.frames, part.timing, name=f"part {k}: base_path")
            meet = np.flatnonzero((tips.positions == bases.positions).all(axis=1))
            if len(meet):
                x, y = tips.positions[meet[0]]
                raise DrawingError(
                    f"part {k}: frame {int(meet[0])}: the tip and base paths meet at "
                    f"({x:g}, {y:g}); the reference vector would vanish"
                )
    except (DrawingError, TimingError) as exc:
        raise ctx.fail(loc, str(exc)) from None


def _aligned(
    ctx: Context, shot: Type1Shot, a: Drawing, b: Drawing, parts: list[Part], loc: Loc
) -> tuple[Drawing, Drawing, list[Part], Any]:
    """Keys drawn separately made to correspond; parts renumbered into the new points."""
    assert shot.align is not None
    anchors = sorted(
        {int(v) for p in parts for v in (p.first, p.last, p.tip_point, p.base_point)
         if isinstance(v, int)}
    )  # fmt: skip
    pairs = [(int(i), int(j)) for i, j in shot.align.pairs]
    paired = {i for i, _ in pairs}
    keep = [i for i in anchors if i not in paired]
    from ..core.align import align  # only for keys drawn separately (align in the shot)

    try:
        al = align(a, b, keep=keep, pairs=pairs)
    except DrawingError as exc:
        raise ctx.fail([*loc, "align"], str(exc)) from None
    index = al.start_index

    def renumber(v: Any) -> Any:
        return int(index[v]) if isinstance(v, int) else v

    new_parts = [
        Part(renumber(p.first), renumber(p.last), tip=renumber(p.tip), base=renumber(p.base),
             tip_path=p.tip_path, base_path=p.base_path, timing=p.timing, parent=p.parent,
             turn=p.turn)
        for p in parts
    ]  # fmt: skip
    return al.start, al.end, new_parts, index


def compile_type1(ctx: Context, shot: Type1Shot, loc: Loc) -> MotionClip:
    keys = [ctx.drawing(n, [*loc, "keys", i]) for i, n in enumerate(shot.keys)]
    count = len(keys) - 1
    frames = shot.frames if isinstance(shot.frames, list) else [shot.frames] * count
    if len(frames) != count:
        raise ctx.fail(
            [*loc, "frames"], f"{len(frames)} frame counts given for {count} transitions"
        )
    transitions: list[Transition] = []
    styles: list[tuple[Style, ...]] = []
    compounds: list[tuple[int, ...]] = []
    paths: list[Any] = []
    keys_at: set[int] = {0}
    offset = 0
    for t in range(count):
        a, b = keys[t], keys[t + 1]
        parts = compile_parts(
            ctx, shot.parts, a, shot.keys[t], loc,
            transition=t, count=count, shot_timing=shot.timing, coords_ok=False,
            shot_turn=shot.turn,
            about=shot.paths_about,
        )  # fmt: skip
        index_map = None
        if shot.align is not None:
            a, b, parts, index_map = _aligned(ctx, shot, a, b, parts, loc)
        else:
            why = first_difference(a, b)
            if why is not None:
                raise ctx.fail(
                    [*loc, "keys", t + 1],
                    f"key {shot.keys[t + 1]!r} ({len(b)} points) does not correspond "
                    f"to key {shot.keys[t]!r} ({len(a)} points): {why}; make them correspond "
                    '(inbetweener align A.json B.json, or "align": {} in the shot)',
                )
        tr = Transition(
            a, b, tuple(parts), frames[t], shot.method, index_map,
            f"{ctx.source}: {ctx.where(loc)}", keep_size=shot.keep_size,
        )  # fmt: skip
        _check(ctx, tr, loc)
        transitions.append(tr)
        styles.append(ctx.drawing_styles[shot.keys[t]])
        compounds.append(ctx.drawing_compound.get(shot.keys[t], ()))
        paths.extend(_lines(parts))
        offset += frames[t] - 1
        keys_at.add(offset)
    return MotionClip(
        tuple(transitions), tuple(styles), frozenset(keys_at), tuple(paths),
        compounds=tuple(compounds) if any(compounds) else (),
    )  # fmt: skip


def compile_type2(ctx: Context, shot: Type2Shot, loc: Loc) -> MotionClip:
    d = ctx.drawing(shot.drawing, [*loc, "drawing"])
    parts = compile_parts(
        ctx, shot.parts, d, shot.drawing, loc,
        transition=0, count=1, shot_timing=shot.timing, coords_ok=True,
    )  # fmt: skip
    tr = Transition(d, None, tuple(parts), shot.frames, where=f"{ctx.source}: {ctx.where(loc)}")
    _check(ctx, tr, loc)
    holes = ctx.drawing_compound.get(shot.drawing, ())
    return MotionClip(
        (tr,), (ctx.drawing_styles[shot.drawing],), frozenset({0}), _lines(parts),
        compounds=(holes,) if holes else (),
    )  # fmt: skip
