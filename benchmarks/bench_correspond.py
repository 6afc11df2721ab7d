"""Automatic correspondence of keys drawn separately (issue 19), through the command a user
runs: 20 figures, many of them symmetric (a star, a flower, an S-curve with dots, a sun...).

Each figure's second key is its first under a known similarity (a turn, mostly within
±30° and a few larger ones on figures without a symmetry that would make them ambiguous, a
scale, a small shift), slightly bent, with its strokes shuffled, loops restarted and run
the other way, open strokes reversed and other point counts: as if drawn again on a light
table. Both keys go into one SVG (two Inkscape layers); ``inbetweener import KEYS.svg
--scene`` makes the scene; its middle frame (frame 11 of 24 at twice the scene's 12 fps:
position 5.5 of 0..11, λ = 1/2) is compared with the truth, the first key carried half way
along the similarity (its principal root about its fixed point: a log-spiral) and half
bent. Chamfer distance between the densely smoothed curves, as a share of the figure's size.

Two figures per figure: the middle frame as the scene draws it (with the straight motion
paths ``import --scene`` writes for the base and tip), and the correspondence alone: both
aligned keys carried to the middle by the true similarity and averaged point by point
(what any motion path would give if it followed the similarity exactly), so that a wrong
match and a path that cuts the corner can be told apart. The turn the import chose is
printed against the true one.

    PYTHONPATH=src python3 benchmarks/bench_correspond.py
    INBETWEENER_QUICK=1 PYTHONPATH=src python3 benchmarks/bench_correspond.py  # 2 figures
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import common
from common import QUICK, inbetweener_command

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from inbetweener import Drawing, smooth

from align_scenario import chamfer

FloatArray = np.ndarray
SEED = 19  # the figure set's own seed (issue 19)
CENTRE = 200 + 200j  # both keys are drawn about here, as on a light table
CANVAS = 400


@dataclass(frozen=True)
class Stroke:
    """A stroke as a function of its point count (z, complex, about 0 with size ~100)."""

    make: Callable[[int], np.ndarray]
    count: int
    closed: bool
    sharp: bool = False  # polygon: its nodes are corners


def ring(cx: complex, r: float, wobble: Callable[[np.ndarray], np.ndarray] | None = None,
         count: int = 16) -> Stroke:  # fmt: skip
    def make(n: int) -> np.ndarray:
        t = np.linspace(0, 2 * np.pi, n, endpoint=False)
        rr = r * (1 + (wobble(t) if wobble else 0 * t))
        out: np.ndarray = cx + rr * np.exp(1j * t)
        return out

    return Stroke(make, count, True)


def polygon(vertices: np.ndarray) -> Stroke:
    """A closed polygon; n > its vertex count puts extra nodes on its edges."""
    v = np.asarray(vertices, dtype=np.complex128)

    def make(n: int) -> np.ndarray:
        k = len(v)
        extra = max(n - k, 0)
        out: list[complex] = []
        for i in range(k):
            out.append(complex(v[i]))
            for e in range(extra // k + (1 if i < extra % k else 0)):
                f = (e + 1) / (extra // k + (1 if i < extra % k else 0) + 1)
                out.append(complex(v[i] + f * (v[(i + 1) % k] - v[i])))
        return np.array(out)

    return Stroke(make, len(v), True, sharp=True)


def curve(fn: Callable[[np.ndarray], np.ndarray], count: int = 10) -> Stroke:
    """An open smooth stroke z = fn(s), s in [0, 1]."""
    return Stroke(lambda n: fn(np.linspace(0, 1, n)), count, False)


def segment(p: complex, q: complex) -> Stroke:
    return Stroke(lambda n: p + np.linspace(0, 1, max(n, 2)) * (q - p), 2, False)


def star_points(k: int, r_out: float, r_in: float, phase: float = -np.pi / 2) -> np.ndarray:
    t = phase + np.pi * np.arange(2 * k) / k
    r = np.where(np.arange(2 * k) % 2 == 0, r_out, r_in)
    out: np.ndarray = r * np.exp(1j * t)
    return out


def figures() -> dict[str, list[Stroke]]:
    """The 20 figures (size about 200 units), symmetric ones first."""
    sun_rays = [segment(68 * np.exp(1j * a), 98 * np.exp(1j * a)) for a in np.arange(8) * np.pi / 4]
    petals = [
        ring(52 * np.exp(1j * a), 28, lambda t: 0.25 * np.cos(2 * t), 12)
        for a in np.arange(5) * 2 * np.pi / 5
    ]
    return {
        "star": [polygon(star_points(5, 100, 40))],
        "flower": [ring(0, 22, None, 10), *petals],
        "S-curve with dots": [
            curve(lambda s: 80 * np.sin(np.pi * (2 * s - 1)) * 0.6 + 1j * 90 * (2 * s - 1), 12),
            ring(-45 + 60j, 9, None, 8),
            ring(45 - 60j, 9, None, 8),
        ],
        "sun": [ring(0, 55, None, 14), *sun_rays],
        "snowflake": [
            *(segment(0, 100 * np.exp(1j * a)) for a in np.arange(6) * np.pi / 3),
            polygon(40 * np.exp(1j * np.arange(6) * np.pi / 3)),
        ],
        "gear": [polygon(star_points(8, 100, 80)), ring(0, 30, None, 10)],
        "clover": [
            ring(45 * np.exp(1j * a), 38, None, 12) for a in np.arange(3) * 2 * np.pi / 3 + 0.3
        ],
        "rose": [ring(0, 80, lambda t: 0.2 * np.cos(6 * t), 30)],
        "ring of dots": [ring(80 * np.exp(1j * a), 12, None, 8) for a in np.arange(6) * np.pi / 3],
        "square with cross": [
            polygon(np.array([-90 - 90j, 90 - 90j, 90 + 90j, -90 + 90j])),
            segment(-90 - 90j, 90 + 90j),
            segment(90 - 90j, -90 + 90j),
        ],
        "triangle and circle": [
            polygon(100 * np.exp(1j * (np.arange(3) * 2 * np.pi / 3 - np.pi / 2))),
            ring(0, 45, None, 12),
        ],
        "pentagon with star": [
            polygon(100 * np.exp(1j * (np.arange(5) * 2 * np.pi / 5 - np.pi / 2))),
            polygon(star_points(5, 70, 28, np.pi / 2)),
        ],
        # Figures without a symmetry of turns: these also take the larger turns.
        "face": [
            ring(0, 95, lambda t: 0.08 * np.sin(t), 16),
            ring(-35 - 25j, 12, None, 8),
            ring(35 - 25j, 14, None, 8),
            curve(lambda s: (-40 + 80 * s) + 1j * (45 + 15 * np.sin(np.pi * s)), 7),
        ],
        "heart": [Stroke(heart, 24, True)],
        "fish": [
            ring(0, 70, lambda t: -0.45 * np.sin(t) ** 2, 18),
            polygon(np.array([65 + 0j, 110 - 35j, 110 + 35j])),
            ring(-35 - 8j, 6, None, 6),
        ],
        "spiral": [curve(lambda s: 10 * np.exp(2.2 * s) * np.exp(1j * 4 * np.pi * s) * 1.0, 24)],
        "leaf": [
            Stroke(leaf, 20, True),
            curve(lambda s: (-90 + 160 * s) + 1j * 8 * np.sin(np.pi * s), 6),
        ],
        "wave and dot": [
            curve(lambda s: (-100 + 200 * s) + 1j * 35 * np.sin(3 * np.pi * s) * (1 - 0.5 * s), 16),
            ring(60 - 70j, 12, None, 8),
        ],
        "house": [
            polygon(np.array([-80 + 100j, 80 + 100j, 80 - 10j, 0 - 100j, -80 - 10j])),
            polygon(np.array([-20 + 100j, 20 + 100j, 20 + 40j, -20 + 40j])),
            ring(40 + 10j, 12, None, 8),
        ],
        "key": [
            ring(-60, 35, None, 12),
            polygon(np.array([-25 - 8j, 100 - 8j, 100 + 25j, 85 + 25j, 85 + 8j, -25 + 8j])),
        ],
    }


def heart(n: int) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    x = 16 * np.sin(t) ** 3
    y = 13 * np.cos(t) - 5 * np.cos(2 * t) - 2 * np.cos(3 * t) - np.cos(4 * t)
    out: np.ndarray = 6.0 * (x - 1j * y)
    return out


def leaf(n: int) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return 100 * np.cos(t) + 1j * 45 * np.sin(t) * (1 - 0.35 * np.cos(t))


# Known turns: the issue's four, then -30..30 and a few larger ones on the figures that have
# no symmetry of turns (a larger turn of a star is as much a smaller one the other way).
ISSUE_TURNS = {"star": -22.0, "flower": 11.5, "S-curve with dots": 9.6, "sun": -10.0}
LARGE_TURNS = {"face": 75.0, "heart": -60.0, "fish": 120.0, "key": -150.0, "house": 45.0}


@dataclass(frozen=True)
class Case:
    name: str
    turn: float  # degrees, key 1 to key 2
    scale: float
    shift: complex
    bend: float  # units
    key_a: list[tuple[np.ndarray, bool, bool]]
    key_b: list[tuple[np.ndarray, bool, bool]]

    @property
    def w(self) -> complex:
        return complex(self.scale * np.exp(1j * np.radians(self.turn)))

    def deform(self, z: np.ndarray, lam: float) -> np.ndarray:
        """The slight bend, growing with λ: a sideways wave along the figure's height."""
        return z + lam * self.bend * np.sin((z - CENTRE).imag / 40.0)

    def carry(self, z: np.ndarray, lam: float) -> np.ndarray:
        """The true similarity's λ-th power (about its fixed point) after the bend."""
        w = self.w
        t = CENTRE + self.shift - w * CENTRE  # z ↦ w·z + t turns about CENTRE, then shifts
        fixed = t / (1 - w)
        w_lam = abs(w) ** lam * np.exp(1j * np.angle(w) * lam)
        out: np.ndarray = fixed + w_lam * (self.deform(z, lam) - fixed)
        return out


def make_cases(seed: int = SEED) -> list[Case]:
    rng = np.random.default_rng(seed)
    cases = []
    for name, strokes in figures().items():
        turn = ISSUE_TURNS.get(name, LARGE_TURNS.get(name, float(rng.uniform(-30, 30))))
        scale = float(rng.uniform(0.85, 1.2))
        shift = complex(rng.uniform(-6, 6), rng.uniform(-6, 6))
        bend = float(rng.uniform(1.0, 3.0))
        key_a = [(s.make(s.count) + CENTRE, s.closed, s.sharp) for s in strokes]
        case = Case(name, turn, scale, shift, bend, key_a, [])
        key_b = []
        for s in strokes:
            more = s.count + int(rng.integers(1, 6)) if s.sharp else None
            n = more if more is not None else max(s.count + int(rng.integers(-3, 6)), 4)
            z = case.carry(s.make(n) + CENTRE, 1.0)
            if s.closed:
                if rng.random() < 0.5:
                    z = z[::-1]
                z = np.roll(z, int(rng.integers(0, len(z))))
            elif rng.random() < 0.5:
                z = z[::-1]
            key_b.append((z, s.closed, s.sharp))
        order = rng.permutation(len(key_b))
        cases.append(Case(name, turn, scale, shift, bend, key_a, [key_b[i] for i in order]))
    return cases


def _path(z: np.ndarray, closed: bool, sharp: bool) -> str:
    """SVG path data: a polygon's straight edges, or a Catmull-Rom spline's cubic pieces."""

    def xy(p: complex) -> str:
        return f"{p.real:.3f} {p.imag:.3f}"

    if sharp or len(z) == 2:
        return "M " + " L ".join(xy(p) for p in z) + (" Z" if closed else "")
    n = len(z)
    ext = np.concatenate([z[-1:], z, z[:2]]) if closed else np.concatenate([z[:1], z, z[-1:]])
    out = [f"M {xy(z[0])}"]
    for i in range(n if closed else n - 1):
        p0, p1, p2, p3 = ext[i : i + 4]
        out.append(f"C {xy(p1 + (p2 - p0) / 6)} {xy(p2 - (p3 - p1) / 6)} {xy(p2)}")
    return " ".join(out) + (" Z" if closed else "")


def svg(case: Case) -> str:
    layers = []
    for label, key in (("key 1", case.key_a), ("key 2", case.key_b)):
        paths = "".join(
            f'<path d="{_path(z, c, s)}" fill="none" stroke="#000" stroke-width="2"/>'
            for z, c, s in key
        )
        layers.append(f'<g inkscape:groupmode="layer" inkscape:label="{label}">{paths}</g>')
    return (
        '<svg xmlns="http://www.w3.org/2000/svg" '
        'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" '
        f'width="{CANVAS}" height="{CANVAS}">' + "".join(layers) + "</svg>"
    )


def dense(d: Drawing) -> np.ndarray:
    return np.concatenate(smooth(d, tolerance=0.05))


def as_z(d: Drawing) -> np.ndarray:
    z: np.ndarray = d.points @ np.array([1.0, 1j])
    return z


def measure(case: Case, folder: Path) -> dict[str, float | str]:
    """Import the case's keys with the command, then its middle frame against the truth."""
    from inbetweener.scene import load_scene

    src = folder / f"{re.sub(r'[^a-z]+', '-', case.name)}.svg"
    out = src.with_suffix(".json")
    src.write_text(svg(case), encoding="utf-8")
    done = subprocess.run(
        [*inbetweener_command(), "import", str(src), "--scene", "-o", str(out)],
        capture_output=True, text=True, env=common.ORIGINAL_ENV, check=False,
    )  # fmt: skip
    if done.returncode != 0:
        return {"name": case.name, "error": done.stderr.strip().splitlines()[-1]}
    found = re.search(r"turned (-?[\d.]+)°", done.stderr)
    scene = load_scene(str(out))
    doc = json.loads(out.read_text())
    key1 = scene.drawings["key 1"]
    key2 = scene.drawings["key 2"]
    truth = case.carry(as_z(key1), 0.5)
    truth_d = key1.with_points(np.c_[truth.real, truth.imag])
    size = float(np.ptp(dense(truth_d), axis=0).max())
    mid = scene.frame(11, fps=2 * doc["canvas"]["fps"]).layers[0].drawing
    # The correspondence alone: both keys carried to the middle by the true similarity.
    w = case.w
    t = CENTRE + case.shift - w * CENTRE
    back = (as_z(key2) - t) / w  # key 2 carried back onto key 1 (bend left in)
    half = 0.5 * (case.carry(as_z(key1), 0.0) + back)
    fixed = t / (1 - w)
    w_half = np.sqrt(abs(w)) * np.exp(0.5j * np.angle(w))
    only = fixed + w_half * (half - fixed)
    only_d = key1.with_points(np.c_[only.real, only.imag])
    return {
        "name": case.name,
        "turn": case.turn,
        "found": float(found.group(1)) if found else float("nan"),
        "scene": chamfer(dense(mid), dense(truth_d))[0] / size,
        "match": chamfer(dense(only_d), dense(truth_d))[0] / size,
    }


def main() -> None:
    cases = make_cases()
    if QUICK:
        cases = cases[:2]
    with tempfile.TemporaryDirectory() as tmp:
        rows = [measure(c, Path(tmp)) for c in cases]
    print(f"{len(rows)} figures (seed {SEED}); chamfer of the middle frame, share of size")
    print(f"  {'figure':<22} {'true turn':>9} {'found':>8} {'scene':>8} {'match only':>10}")
    ok = [r for r in rows if "error" not in r]
    for r in rows:
        if "error" in r:
            print(f"  {r['name']:<22} FAILED: {r['error']}")
            continue
        print(
            f"  {r['name']:<22} {r['turn']:>8.1f}° {r['found']:>7.1f}° "
            f"{100 * float(r['scene']):>7.3f}% {100 * float(r['match']):>9.3f}%"
        )
    labels = (("scene", "middle frame, import --scene"), ("match", "correspondence alone"))
    for key, label in labels:
        vals = np.array([float(r[key]) for r in ok])
        print(
            f"  {label}: median {100 * np.median(vals):.3f}%, worst {100 * vals.max():.3f}% "
            f"({len(ok)} of {len(rows)} imported)"
        )


if __name__ == "__main__":
    main()
