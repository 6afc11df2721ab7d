"""Benchmark of Type I without drawn paths (issue 18): turns measured against ground truth.

Run:  python benchmarks/bench_turn_paths.py

Keys related by known similarities (turns of 30, 90, 120 and 180 degrees about a moving
pivot, a scale of 2 with a turn, an elbow bending 60 degrees as a nested part): the middle
frame made with no drawn paths, beside the plain linear blend, against the truth (the first
key turned and scaled halfway about the pivot moved halfway). Two keys do not say where
the pivot is; the truth's pivot here is the reference vector's centre, which the paths made
from the keys move straight. The last column measures the same frame against a truth that
pivots about the base instead, to show what the keys cannot tell. Then drawn paths out of
step (true arcs drawn through 5 points) with and without ``keep_size``, and the time of
Type I with paths made from the keys against the same positions given as paths.
"""

from __future__ import annotations

import cmath
import itertools
import math

import numpy as np

import common  # (imported first: one thread before numpy loads)
from common import best_time, report, size, wiggly_drawing
from inbetweener import Drawing, MotionPath, Part, inbetween, smooth, type1
from inbetweener.core.similarity import spiral_paths


def circle(cx: float, cy: float, r: float, n: int) -> list[tuple[float, float, str]]:
    return [
        (cx + r * math.cos(2 * math.pi * i / n), cy + r * math.sin(2 * math.pi * i / n),
         "start" if i == 0 else "end" if i == n - 1 else "smooth")
        for i in range(n)
    ]  # fmt: skip


def face() -> Drawing:
    """Five strokes: head, two eyes (closed), nose and mouth. Tip 0, base 6."""
    rows = (
        circle(300, 200, 60, 12) + circle(278, 185, 8, 6) + circle(322, 185, 8, 6)
        + [(300, 195, "start"), (295, 212, "corner"), (303, 214, "end")]
        + [(275, 230, "start"), (300, 240, "smooth"), (325, 230, "end")]
    )  # fmt: skip
    return Drawing.from_rows(rows, closed=[0, 1, 2])


def arm(bend: float, lift: float) -> Drawing:
    """An upper arm and a forearm, closed outlines; the forearm's first point is the elbow
    (the joint), the upper arm lifted about its own centre, the forearm bent at the elbow."""
    upper = [
        complex(30 + 30 * math.cos(a), 8 * math.sin(a)) for a in np.linspace(0, 2 * math.pi, 9)[:-1]
    ]
    fore = [
        complex(60 + 25 - 25 * math.cos(a), 6 * math.sin(a))
        for a in np.linspace(0, 2 * math.pi, 9)[:-1]
    ]
    rot_b, rot_l = cmath.exp(1j * math.radians(bend)), cmath.exp(1j * math.radians(lift))
    z = [30 + (p - 30) * rot_l for p in upper] + [
        30 + (60 + (p - 60) * rot_b - 30) * rot_l for p in fore
    ]
    kinds = (["start"] + ["smooth"] * 6 + ["end"]) * 2
    rows = [(p.real + 200, p.imag + 200, k) for p, k in zip(z, kinds, strict=True)]
    return Drawing.from_rows(rows, closed=[0, 1])


def as_z(d: Drawing) -> np.ndarray:
    return np.asarray(d.points[:, 0] + 1j * d.points[:, 1])


def from_z(d: Drawing, z: np.ndarray) -> Drawing:
    return d.with_points(np.c_[z.real, z.imag])


def lines(d: Drawing) -> list[np.ndarray]:
    return smooth(d, tolerance=0.02)


def area(d: Drawing) -> float:
    total = 0.0
    for k, line in enumerate(lines(d)):
        if d.closed[k]:
            x, y = line[:, 0], line[:, 1]
            total += 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))
    return total


def dense(d: Drawing, step: float = 0.5) -> np.ndarray:
    out = []
    for line in lines(d):
        for a, b in itertools.pairwise(line):
            n = max(1, int(np.hypot(*(b - a)) / step))
            out.append(a + (b - a) * np.linspace(0, 1, n, endpoint=False)[:, None])
        out.append(line[-1:])
    return np.concatenate(out)


def chamfer(a: Drawing, b: Drawing) -> float:
    """The symmetric mean distance between the two drawings' curves."""
    pa, pb = dense(a), dense(b)
    d = np.hypot(*(pa[:, None, :] - pb[None, :, :]).transpose(2, 0, 1))
    return float((d.min(axis=1).mean() + d.min(axis=0).mean()) / 2)


def figure_size(d: Drawing) -> float:
    p = d.points
    return float(np.hypot(*(p.max(axis=0) - p.min(axis=0))))


def turned(
    d: Drawing, degrees: float, scale: float, pivot: complex, shift: complex, lam: float
) -> Drawing:
    """``d`` turned and scaled by the fraction ``lam`` of the move about ``pivot``, which moves
    by ``lam`` of ``shift``."""
    m = scale**lam * cmath.exp(1j * math.radians(degrees) * lam)
    return from_z(d, pivot + lam * shift + m * (as_z(d) - pivot))


def accuracy() -> None:
    d = face()
    z = as_z(d)
    centre = (z[0] + z[6]) / 2
    print("\n## Middle frame without drawn paths, against the truth")
    print("  (area / truth's; chamfer as % of the figure's size; linear blend beside)")
    cols = f"{'area':>7} {'chamfer':>8} {'lin area':>9} {'lin chamfer':>12} {'base pivot':>11}"
    print(f"  {'case':<28} {cols}")
    cases = [(30, 1.0), (90, 1.0), (120, 1.0), (180, 1.0), (60, 2.0)]
    for degrees, scale in cases:
        shift = 80 - 30j
        e = turned(d, degrees, scale, centre, shift, 1.0)
        truth = turned(d, degrees, scale, centre, shift, 0.5)
        # The same keys, but the truth pivots about the base (moving to its second place).
        other = turned(d, degrees, scale, z[6], as_z(e)[6] - z[6], 0.5)
        auto = type1(d, e, tip=0, base=6, frames=13)[6]
        lin = type1(d, e, tip=0, base=6, frames=13, method="linear")[6]
        s = figure_size(truth) / 100
        name = f"turn {degrees}°" + (f", scale {scale:g}" if scale != 1 else "")
        print(f"  {name:<28} {area(auto) / area(truth):7.4f} {chamfer(auto, truth) / s:7.3f}% "
              f"{area(lin) / area(truth):9.4f} {chamfer(lin, truth) / s:11.3f}% "
              f"{chamfer(auto, other) / s:10.2f}%")  # fmt: skip
    # The elbow: the whole arm lifted 20° (no paths), the forearm bent 60° (nested, no paths).
    a, b, truth = arm(0, 0), arm(60, 20), arm(30, 10)
    parts = [Part(0, 15, tip=4, base=0), Part(8, 15, tip=12, base=8, parent=0)]
    auto = inbetween(a, b, parts=parts, frames=13)[6]
    lin = inbetween(a, b, parts=parts, frames=13, method="linear")[6]
    s = figure_size(truth) / 100
    print(f"  {'elbow 60° (nested part)':<28} {area(auto) / area(truth):7.4f} "
          f"{chamfer(auto, truth) / s:7.3f}% {area(lin) / area(truth):9.4f} "
          f"{chamfer(lin, truth) / s:11.3f}% {'':>11}")  # fmt: skip


def out_of_step() -> None:
    """Drawn paths: the true arcs of a turn of 120° about a pivot moving 100 units, drawn
    through 5 evenly spaced points each and timed by arc length."""
    d = face()
    pivot, shift = complex(300, 200), 100 + 0j
    e = turned(d, 120, 1.0, pivot, shift, 1.0)

    def drawn(i: int) -> MotionPath:
        pts = [as_z(turned(d, 120, 1.0, pivot, shift, lam))[i] for lam in np.linspace(0, 1, 5)]
        kinds = ["start", "smooth", "smooth", "smooth", "end"]
        return MotionPath(
            Drawing.from_rows([(p.real, p.imag, k) for p, k in zip(pts, kinds, strict=True)])
        )

    tp, bp = drawn(0), drawn(6)
    truth = turned(d, 120, 1.0, pivot, shift, 0.5)
    rows = []
    for keep in (False, True):
        f = type1(d, e, tip=0, base=6, tip_path=tp, base_path=bp, frames=13, keep_size=keep)
        sizes = [area(g) / area(d) for g in f]
        rows.append((f"keep_size={keep}: middle frame's area / key's", area(f[6]) / area(d), ""))
        rows.append((f"keep_size={keep}: smallest area of any frame / key's", min(sizes), ""))
        rows.append(
            (
                f"keep_size={keep}: middle chamfer, % of size",
                chamfer(f[6], truth) / figure_size(truth) * 100,
                "%",
            )
        )
    report("Drawn paths out of step (120°, pivot moving, paths through 5 points)", rows)


def timing() -> None:
    n, frames = size(10_000, 500), size(240, 24)
    s = wiggly_drawing(n, seed=3)
    angle = 2.5
    rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    e = s.with_points(s.points @ rot.T * 1.2 + [300.0, -40.0])
    tip, base = 0, n - 1
    zs, ze = as_z(s), as_z(e)
    tz, bz = spiral_paths(zs[tip], zs[base], ze[tip], ze[base], np.linspace(0, 1, frames))
    tp, bp = np.c_[tz.real, tz.imag], np.c_[bz.real, bz.imag]
    auto = type1(s, e, tip=tip, base=base, frames=frames)
    given = type1(s, e, tip=tip, base=base, tip_path=tp, base_path=bp)
    diff = float(np.abs(auto.points - given.points).max())
    t_auto, t_given = [], []
    for _ in range(1 if common.QUICK else 5):  # alternate, the machine is shared
        t_given.append(
            best_time(lambda: type1(s, e, tip=tip, base=base, tip_path=tp, base_path=bp), repeat=3)
        )
        t_auto.append(best_time(lambda: type1(s, e, tip=tip, base=base, frames=frames), repeat=3))
    report(
        f"Type I on {n:,} points x {frames} frames: paths made from the keys vs given",
        [
            ("given paths (the same positions), best", min(t_given) * 1e3, "ms"),
            ("paths made from the keys, best", min(t_auto) * 1e3, "ms"),
            ("ratio made / given", min(t_auto) / min(t_given), "x (goal ≤ 1.10)"),
            ("largest difference between the two", diff, "units"),
        ],
    )


def main() -> None:
    accuracy()
    out_of_step()
    timing()


if __name__ == "__main__":
    main()
