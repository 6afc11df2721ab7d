"""Kinks at smooth points (issue 12): the largest turn of each curve generator.

Run:  python benchmarks/bench_kinks.py [scene.json ...]   (default: examples/*.json)

For every frame of every scene, every layer's strokes of typed points (strokes whose style
draws a "polyline" are dense samples already and are skipped) are smoothed with each
generator, and the curve's turn is measured at every smooth joint: each ``smooth`` point, and
the start/end of each closed stroke. A smooth curve does not turn there; the paper's rule
(SPEC section 2) sets each segment's tangents on its own, so it may.

Both measures are read off the smoothed polylines (sampled finely, ``TOL_FRACTION`` of the
drawing's size), at the sample that lands exactly on the point. The direction of travel on
one side is the secant from the point to the polyline's point an arc length δ away,
extrapolated to δ → 0 from δ and 2δ (2·θ(δ) − θ(2δ): a secant's angle is the tangent's plus
κ·δ/2 + O(δ²); the first-order term cancels). δ is ``DELTA_FRACTION`` of the arc to the
neighbouring point on that side.

- **turn** (the kink): the angle between the curve's tangents just before and just after
  the point. The analog response approaches its end point only as t → ∞, its direction
  converging like 1/t² (SPEC section 3: it *arrives* along QP2 in the limit), so the tangent
  just before a point is read where it converges fast: on the same stroke drawn backwards,
  leaving the point. (Every generator here draws a stroke and its reverse with the same
  tangent lines at the points: the controls do not depend on the direction.)
- **bend at 1%**: the angle between the forward polyline's own secant directions arriving
  at and leaving the point, over 1% of the neighbouring arcs: what the curve does at a small
  but finite scale. For the analog generators it includes the response's slow arrival,
  which is a hook of a few degrees inside the last 1% of a segment even where the tangents
  agree exactly.

Only this small part of the scene API is used: ``load_scene(path)``, ``scene.frames()``,
``frame.layers``, ``layer.drawing`` (``points``, ``codes``, ``closed``, ``strokes``) and
``layer.styles`` (``curve``).
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

import common  # sets one thread before numpy loads
from inbetweener import METHODS, Drawing, smooth
from inbetweener.core.smooth import Method
from inbetweener.scene import load_scene

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
# Sampling tolerance as a fraction of the drawing's size (its bounding box's larger side).
TOL_FRACTION = 1e-9
# δ for the tangents, and for the bend at a small scale, as fractions of the neighbouring arc.
DELTA_FRACTION = 1e-3
BEND_FRACTION = 1e-2
START, SMOOTH, END = 0, 1, 3


@dataclass
class Largest:
    value: float = 0.0
    where: str = "-"

    def update(self, value: float, where: str) -> None:
        if value > self.value:
            self.value, self.where = value, where


@dataclass
class Tally:
    turn: Largest = field(default_factory=Largest)
    bend: Largest = field(default_factory=Largest)
    count: int = 0
    total: float = 0.0


class Stroke:
    """One smoothed stroke: its polyline, arc length, and where each of its points lands."""

    def __init__(self, line_xy: FloatArray, points: FloatArray, closed: bool) -> None:
        self.line = line_xy[:, 0] + 1j * line_xy[:, 1]
        self.arc = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(self.line)))])
        pos: list[int] = []
        for p in points[:, 0] + 1j * points[:, 1]:
            hits = np.flatnonzero(self.line == p)
            pos.append(int(hits[hits >= (pos[-1] if pos else 0)][0]))
        if closed:
            pos.append(len(self.line) - 1)  # a closed stroke ends on its start again
        self.pos = pos

    def direction(self, j: int, sign: int, fraction: float) -> complex | None:
        """Unit direction of travel at point j, leaving (sign +1) or arriving (−1); None
        where the neighbouring point on that side coincides with it."""
        k = self.pos[j] if sign > 0 or j > 0 else self.pos[-1]
        other = self.pos[j + 1] if sign > 0 else self.pos[j - 1] if j > 0 else self.pos[-2]
        reach = abs(self.arc[other] - self.arc[k])
        if reach <= 0:
            return None
        delta = fraction * reach
        d1, d2 = (sign * (self._at(self.arc[k] + sign * f * delta) - self.line[k]) for f in (1, 2))
        u1, u2 = d1 / abs(d1), d2 / abs(d2)
        return complex(u1 * (u1 / u2))  # 2θ(δ) − θ(2δ)

    def _at(self, s: float) -> complex:
        return complex(
            np.interp(s, self.arc, self.line.real), np.interp(s, self.arc, self.line.imag)
        )


def reverse(d: Drawing) -> Drawing:
    """The same strokes drawn backwards (point i becomes point n − 1 − i)."""
    codes = d.codes[::-1].copy()
    starts, ends = codes == START, codes == END
    codes[starts], codes[ends] = END, START
    return Drawing.from_arrays(d.points[::-1], codes, closed=d.closed[::-1])


def joint_turns(d: Drawing, keep: list[bool], method: Method) -> list[tuple[float, float, int]]:
    """(turn, bend at 1%, point index), degrees, at every smooth joint of the kept strokes."""
    size = float(np.ptp(d.points, axis=0).max()) or 1.0
    tol = TOL_FRACTION * size

    def strokes(drawing: Drawing) -> list[Stroke]:
        lines = smooth(drawing, method=method, tolerance=tol)
        return [
            Stroke(line, drawing.points[list(r)], c)
            for line, r, c in zip(lines, drawing.strokes, drawing.closed, strict=True)
        ]

    forward, backward = strokes(d), strokes(reverse(d))[::-1]
    out = []
    for s, (stroke, kept) in enumerate(zip(d.strokes, keep, strict=True)):
        if not kept:
            continue
        n = len(stroke)
        codes = d.codes[list(stroke)]
        joints = [j for j in range(n) if codes[j] == SMOOTH or (d.closed[s] and j in (0, n - 1))]
        fwd, back = forward[s], backward[s]
        for j in joints:
            leave = fwd.direction(j, +1, DELTA_FRACTION)
            before = back.direction(n - 1 - j, +1, DELTA_FRACTION)
            arrive = fwd.direction(j, -1, BEND_FRACTION)
            leave_bend = fwd.direction(j, +1, BEND_FRACTION)
            if leave is None or before is None or arrive is None or leave_bend is None:
                continue  # a repeated point: no direction on one side
            turn = abs(math.degrees(np.angle(leave / -before)))
            bend = abs(math.degrees(np.angle(leave_bend / arrive)))
            out.append((turn, bend, stroke[0] + j))
    return out


def measure(paths: list[Path]) -> dict[Method, Tally]:
    tallies = {m: Tally() for m in METHODS}
    for path in paths:
        scene = load_scene(str(path))
        for frame in list(scene.frames())[:: 24 if common.QUICK else 1]:
            for li, layer in enumerate(frame.layers):
                keep = [st.curve != "polyline" for st in layer.styles]
                if not any(keep):
                    continue
                for method, tally in tallies.items():
                    for turn, bend, point in joint_turns(layer.drawing, keep, method):
                        where = f"{path.name} frame {frame.index} layer {li} point {point}"
                        tally.turn.update(turn, where)
                        tally.bend.update(bend, where)
                        tally.count += 1
                        tally.total += turn
    return tallies


def octagon() -> Drawing:
    """A regular octagon read as a closed smooth stroke (issue 12: the paper's rule turns 6°)."""
    rows = [
        (
            math.cos(math.pi * k / 4),
            math.sin(math.pi * k / 4),
            "start" if k == 0 else "end" if k == 7 else "smooth",
        )
        for k in range(8)
    ]
    return Drawing.from_rows(rows, closed=[0])


def main() -> None:
    paths = [Path(a) for a in sys.argv[1:]] or sorted(EXAMPLES.glob("*.json"))
    t0 = time.perf_counter()
    tallies = measure(paths)
    eight = {m: joint_turns(octagon(), [True], m) for m in METHODS}
    names = ", ".join(p.name for p in paths)
    print(f"\n## Largest turn at a smooth joint over every frame of {names}")
    print(
        f"  {'generator':<14} {'turn':>9} {'mean':>8} {'bend 1%':>9} {'joints':>7}"
        f" {'octagon':>9} {'(bend)':>8}  where the largest turn is"
    )
    for method, t in tallies.items():
        oct_turn = max(x[0] for x in eight[method])
        oct_bend = max(x[1] for x in eight[method])
        print(
            f"  {method:<14} {t.turn.value:>8.3f}° {t.total / max(t.count, 1):>7.3f}°"
            f" {t.bend.value:>8.3f}° {t.count:>7,} {oct_turn:>8.3f}° {oct_bend:>7.3f}°"
            f"  {t.turn.where}"
        )
    print(f"  ({time.perf_counter() - t0:.1f} s)")
    visible(paths)


def ball(radius: float) -> Drawing:
    """A closed ball of four smooth points (issue 18)."""
    rows = [
        (radius * math.cos(k * math.pi / 2), radius * math.sin(k * math.pi / 2), kind)
        for k, kind in enumerate(["start", "smooth", "smooth", "end"])
    ]
    return Drawing.from_rows(rows, closed=[0])


def visible(paths: list[Path]) -> None:
    """The visible turn (issue 18): the turn over 1 unit of arc either side of each smooth
    point less the curve's own bending there, read locally (the turn over 2 units less the
    turn over 1, the default of ``visible_turns``) and, as the issue first put it, 3 units
    away; worst (and flattest, the most negative) over every frame (every 8th in quick
    mode), and on four-point balls."""
    from inbetweener.core.measure import Bending, visible_turns

    t0 = time.perf_counter()
    # (Quick mode, which the README test runs, reads the local bending only.)
    kinds: tuple[Bending, ...] = ("local",) if common.QUICK else ("local", "away")
    worst = {(m, b): Largest() for m in METHODS for b in kinds}
    flattest = {m: 0.0 for m in METHODS}
    for path in paths:
        frames = list(load_scene(str(path)).frames())
        for frame in frames[:: 24 if common.QUICK else 1]:
            for li, layer in enumerate(frame.layers):
                keep = [k for k, st in enumerate(layer.styles) if st.curve != "polyline"]
                if not keep:
                    continue
                for method in METHODS:
                    for bending in kinds:
                        turns = visible_turns(
                            layer.drawing, method=method, strokes=keep, bending=bending
                        )
                        for v in turns:
                            where = f"{path.name} frame {frame.index} layer {li} point {v.point}"
                            worst[method, bending].update(v.excess, where)
                            if bending == "local":
                                flattest[method] = min(flattest[method], v.excess)
    print("\n## Visible turn at a smooth point (1 unit either side, less the curve's own bending)")
    print(
        f"  {'generator':<14} {'examples':>9} {'ball r=20':>10} {'r=100':>7} {'flattest':>9}"
        f" {'3 away':>8}  where the worst is (target 2°, local)"
    )
    for method in METHODS:
        w = worst[method, "local"]
        balls = [max(v.excess for v in visible_turns(ball(r), method=method)) for r in (20, 100)]
        away = "-" if common.QUICK else f"{worst[method, 'away'].value:.2f}°"
        print(
            f"  {method:<14} {w.value:>8.2f}° {balls[0]:>9.2f}° {balls[1]:>6.2f}°"
            f" {flattest[method]:>8.2f}° {away:>8}  {w.where}"
        )
    print(f"  ({time.perf_counter() - t0:.1f} s)")


if __name__ == "__main__":
    main()
