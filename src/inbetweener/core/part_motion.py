"""How one part of an inbetween moves (SPEC section 4, "motion paths"): its frame count,
where its tip and base are in each frame (along drawn paths and their timing, held to the
parent, or made from the keys as a logarithmic spiral), and ``keep_size``'s log-linear
length of its reference vector.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .._types import ComplexArray, FloatArray
from ..limits import MAX_SCENE_FRAMES
from .drawing import DrawingError
from .parts import Part, Similarity, reference_vector
from .paths import MotionPath, motion
from .similarity import spiral, spiral_paths, to_complex
from .timing import Linear, ReadPoints

__all__ = ["KeyEnds", "PartMotion", "frame_count", "log_linear_size", "resolve_motion"]


@dataclass
class PartMotion:
    """What is known of a part once its motion is resolved: the paths of its tip and base
    (in its parent's first-key frame), its blend, and its similarity to the picture."""

    tip: ComplexArray | None
    base: ComplexArray | None
    lam: FloatArray | None
    to_world: Similarity | None = None
    held: frozenset[str] = frozenset()  # which of "tip", "base" follow the parent


KeyEnds = tuple[tuple[complex, complex], tuple[complex, complex]]  # each key's (tip, base)


def frame_count(parts: Sequence[Part], frames: int | None) -> int:
    """The motion's frame count: given, or that of the parts' paths (which must agree)."""
    counts: dict[int, str] = {}
    for k, part in enumerate(parts):
        for which, path in (("tip_path", part.tip_path), ("base_path", part.base_path)):
            if path is None:
                continue
            if isinstance(path, MotionPath):
                if isinstance(part.timing, ReadPoints):
                    counts.setdefault(len(path.drawing), f"part {k}: {which}")
            else:
                counts.setdefault(len(np.asarray(path)), f"part {k}: {which}")
    if frames is None:
        if not counts:
            raise DrawingError("give the number of frames (no path fixes it)")
        if len(counts) > 1:
            sizes = ", ".join(f"{where} has {c}" for c, where in counts.items())
            raise DrawingError(f"the parts' paths have different frame counts ({sizes})")
        frames = next(iter(counts))
    if frames < 2:
        raise DrawingError(f"frames: an inbetween needs at least 2 frames, got {frames}")
    if frames > MAX_SCENE_FRAMES:
        raise DrawingError(
            f"frames: {frames:.3g} frames is more than a scene has ({MAX_SCENE_FRAMES:,})"
            if frames > 1e15
            else f"frames: {frames:,} frames is more than a scene has ({MAX_SCENE_FRAMES:,})"
        )
    return frames


def resolve_motion(
    part: Part,
    parent: PartMotion | None,
    parts: Sequence[Part],
    out: ComplexArray | None,
    j: FloatArray,
    frames: int,
    *,
    keys: KeyEnds | None,
    label: str,
) -> PartMotion:
    """The tip's and base's positions (in the parent's first-key frame) and the blend.

    A representative point without a path follows its parent if it is one of the parent's
    points: its position is its place in the parent's frame, read off the parent's own
    result and taken back by the parent's similarity, so that composing the parent's motion
    again puts it exactly where the parent put it. In Type I (``keys``: each key's tip and
    base in the parent's first-key frame) a tip follows the parent only if it is the
    parent's tip or base; any other point without a path has its path made from the keys:
    the reference vector turns and scales evenly (:func:`.similarity.spiral`) around the
    other point if that one is known, else both move by :func:`.similarity.spiral_paths`.
    """
    found: dict[str, ComplexArray] = {}
    held: set[str] = set()
    lam: FloatArray | None = None
    for which, point, path in (
        ("tip", part.tip_point, part.tip_path),
        ("base", part.base_point, part.base_path),
    ):
        if path is not None:
            mo = motion(path, frames, part.timing, name=f"{label}: {which}_path", at=j)
            found[which] = to_complex(mo.positions)
            if lam is None:
                lam = mo.fractions
            continue
        owner = parts[part.parent] if part.parent is not None else None
        if (
            parent is not None
            and owner is not None
            and isinstance(point, (int, np.integer))
            and owner.first <= point <= owner.last
            and not (
                # In Type I a free tip (not one of the parent's own representative points)
                # turns about the base instead of being blended with the parent's points.
                keys is not None
                and which == "tip"
                and point not in (owner.tip_point, owner.base_point)
            )
        ):
            assert parent.to_world is not None and out is not None
            a, b = parent.to_world
            found[which] = (out[:, int(point)] - b) / a
            held.add(which)
            continue
        if keys is not None:
            continue  # made from the keys below
        if owner is None:
            raise DrawingError(
                f"{label}: {which}_path is missing (in Type II every part needs its paths, "
                "but a nested part's points that belong to its parent may leave them out)"
            )
        raise DrawingError(
            f"{label}: {which} {point!r} has no path and is not a point of its parent "
            f"(part {part.parent}: points {owner.first}-{owner.last})"
        )
    if lam is None:
        if parent is not None:
            assert parent.lam is not None
            lam = parent.lam
        else:
            timing = part.timing or Linear()
            if isinstance(timing, ReadPoints):
                raise DrawingError(
                    f"{label}: read-points timing takes the frames from drawn paths; this "
                    "part has none (choose another timing, or draw its paths)"
                )
            lam = timing.fractions_at(j, frames - 1)
    if keys is not None and len(found) < 2:
        (tip_s, base_s), (tip_e, base_e) = keys
        ref_s, ref_e = tip_s - base_s, tip_e - base_e
        for key, (tip_k, base_k) in (("the first key", keys[0]), ("the second key", keys[1])):
            reference_vector(
                tip_k, base_k, key=key, part=label, tip_name=part.tip_point,
                base_name=part.base_point,
            )  # fmt: skip
        if not found:
            found["tip"], found["base"] = spiral_paths(
                tip_s, base_s, tip_e, base_e, lam, turn=part.turn, about=part.about
            )
        elif "tip" in found:
            found["base"] = found["tip"] - spiral(ref_s, ref_e, lam, turn=part.turn)
        else:
            found["tip"] = found["base"] + spiral(ref_s, ref_e, lam, turn=part.turn)
    return PartMotion(found["tip"], found["base"], lam, held=frozenset(held))


def log_linear_size(
    pz: ComplexArray,
    qz: ComplexArray,
    keys: KeyEnds,
    lam: FloatArray,
    *,
    tip_held: bool,
) -> tuple[ComplexArray, ComplexArray]:
    """The reference vector q_j -> P_j with its length made log-linear between the keys'
    (its direction kept), from the base, or from the tip when only the tip follows a parent.
    (A part whose tip and base both follow its parent is left as the parent moves it.)"""
    (tip_s, base_s), (tip_e, base_e) = keys
    len_s, len_e = abs(tip_s - base_s), abs(tip_e - base_e)
    if len_s == 0 or len_e == 0:
        return pz, qz  # refused with the keys' names where the reference vectors are made
    v = pz - qz
    length = len_s * np.exp(lam * math.log(len_e / len_s))
    w = np.where(np.abs(v) > 0, v / np.where(v == 0, 1, np.abs(v)) * length, 0)
    if tip_held:
        return pz, pz - w
    return qz + w, qz
