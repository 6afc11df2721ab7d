"""Benchmark of the analog computer method (issue 5): Oba-Q evaluated in real time.

Run:  python benchmarks/bench_analog.py [--against OTHER/src]

The whole Oba-Q figure, 256 samples per curve, for many settings of its pots at once
(vectorised across frames, curves and samples), against a plain per-sample Python loop
measured in the same run. The ALS-2000 redrew its figure 3,000 times a second: the live
``figure.draw`` (one setting, as a slider gives) is measured against that rate and against
the batched path with a Drawing checked from scratch (what it did before), in the same run.
Each call of ``figure.draw`` gets a new setting (200 random ones in turn, every pot changing,
so nothing made for the last setting serves the next); one slider moving alone (``look``,
the other pots still) is measured too. ``--against OTHER/src`` (another checkout, e.g.
``git worktree add OTHER main``) times the same ``figure.draw`` calls in fresh processes of
this tree and the other, alternating, so both see the same minutes of a noisy machine.
"""

from __future__ import annotations

import argparse
import cmath
import dataclasses
import math
import statistics
import sys
from pathlib import Path

import numpy as np

import common  # noqa: F401  (one thread before numpy loads)
from common import ORIGINAL_ENV, QUICK, Runs, best_time, load, report, run_process, size
from inbetweener import Drawing
from inbetweener.analog import Figure, builtin


def with_samples(fig: Figure, samples: int) -> Figure:
    return dataclasses.replace(
        fig, curves=tuple(dataclasses.replace(c, samples=samples) for c in fig.curves)
    )


def loop_figure(fig: Figure, values: dict[str, float]) -> list[list[complex]]:
    """The same figure, one sample at a time in plain Python (math, no numpy)."""
    env: dict[str, float] = {p.name: values.get(p.name, p.default) for p in fig.pots}
    env |= {"t": 0.0, "f": 0.0}
    out = []
    for c in fig.curves:
        p = {k: float(e(env)) for k, e in c.params.items()}
        steps = [(n, [float(x(env)) for x in consts]) for n, consts in c.transforms]
        pts = []
        for k in range(c.samples):
            u = k / c.samples if c.closed else k / (c.samples - 1)
            if c.kind == "circle":
                z = p["r"] * cmath.exp(1j * math.radians(p["a0"] + p["sweep"] * u))
            elif c.kind == "ellipse":
                a = math.radians(p["a0"] + p["sweep"] * u)
                z = complex(p["rx"] * math.cos(a), p["ry"] * math.sin(a))
            elif c.kind == "spiral":
                zeta = p["zeta"]
                wd = math.sqrt(1 - zeta * zeta)
                t = 2 * math.pi * p["turns"] / wd * u
                d = p["r"] * math.exp(-zeta * t)
                z = complex(
                    d * (math.cos(wd * t) + zeta / wd * math.sin(wd * t)), d * math.sin(wd * t) / wd
                )
            elif c.kind == "parabola":
                x = p["x0"] + (p["x1"] - p["x0"]) * u
                z = complex(x, p["a"] * x * x)
            elif c.kind == "hyperbola":
                s = p["s0"] + (p["s1"] - p["s0"]) * u
                z = complex(p["a"] * math.cosh(s), p["b"] * math.sinh(s))
            else:
                z = complex(p["x0"] + (p["x1"] - p["x0"]) * u, p["y0"] + (p["y1"] - p["y0"]) * u)
            for name, k_ in steps:
                x, y = z.real, z.imag
                if name == "move":
                    x, y = x + k_[0], y + k_[1]
                elif name == "rotate":
                    r = cmath.exp(1j * math.radians(k_[0])) * complex(x, y)
                    x, y = r.real, r.imag
                elif name == "scale":
                    x, y = x * k_[0], y * k_[1]
                elif name == "bend_x":
                    x = x + k_[0] * y * y
                elif name == "bend_y":
                    y = y + k_[0] * x * x
                elif name == "taper_x":
                    x = x * (1 + k_[0] * y)
                else:
                    y = y * (1 + k_[0] * x)
                z = complex(x, y)
            pts.append(
                complex(fig.origin[0] + fig.scale * z.real, fig.origin[1] - fig.scale * z.imag)
            )
        out.append(pts)
    return out


def settings(fig: Figure, n: int = 200) -> tuple[list[dict[str, float]], list[dict[str, float]]]:
    """n random settings of every pot, and n of one slider (the first pot's moving)."""
    rng = np.random.default_rng(22)
    every = [{p.name: float(rng.uniform(p.low, p.high)) for p in fig.pots} for _ in range(n)]
    still = {p.name: p.default for p in fig.pots}
    moving = [p for p in fig.pots if p.name == "look"] or list(fig.pots[:1])
    slider = [
        {**still, moving[0].name: float(v)} for v in np.linspace(moving[0].low, moving[0].high, n)
    ]
    return every, slider


def draw_times(fig: Figure) -> tuple[float, float]:
    """Seconds per ``figure.draw`` call: each a new setting of every pot; one slider."""
    out = []
    for batch in settings(fig):
        fig.draw(batch[0])

        def run(b: list[dict[str, float]] = batch) -> None:
            for s in b:
                fig.draw(s)

        out.append(best_time(run, repeat=7) / len(batch))
    return out[0], out[1]


def against(other: Path, rounds: int) -> None:
    """figure.draw in fresh processes of this tree and ``other``, alternating."""
    here = Path(__file__).resolve().parent.parent / "src"
    rates: dict[str, list[float]] = {"this tree": [], "the other tree": []}
    for _ in range(rounds):
        for label, src in (("this tree", here), ("the other tree", other.resolve())):
            env = {**ORIGINAL_ENV, "PYTHONPATH": str(src)}
            done = run_process([sys.executable, __file__, "--child"], Runs(label), env=env)
            rates[label].append(float(done.stdout.split()[-1]))
    rows = [(f"figure.draw, new setting each call, {k}", max(v), f"figures/s best, "
             f"{statistics.median(v):,.0f} median") for k, v in rates.items()]  # fmt: skip
    rows.append(("this tree / the other, best", max(rates["this tree"]) / max(
        rates["the other tree"]), "x"))  # fmt: skip
    report(f"Oba-Q figure.draw, {rounds} rounds alternating ({load()})", rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", type=Path, help="another checkout's src folder")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        print(1 / draw_times(with_samples(builtin("obaq"), 256))[0])
        return
    if args.against:
        against(args.against, 1 if QUICK else args.rounds)
        return
    rng = np.random.default_rng(0)
    base = builtin("obaq")
    fig = with_samples(base, 256)
    one = {"blink": 0.3, "wave": 0.5, "hop": 0.2, "look": -0.4}
    # Both ways give the same picture.
    vec = np.concatenate(fig.evaluate({k: [v] for k, v in one.items()}, frames=1, t=0.0), axis=1)
    ref = np.concatenate([np.array(c) for c in loop_figure(fig, one)])
    np.testing.assert_allclose(vec[0], ref, atol=1e-6)

    rows = []
    for samples in (128, 256, 512):
        f = with_samples(base, samples)
        batch = size(1000, 20)
        values = {
            "blink": rng.random(batch),
            "wave": rng.uniform(-1, 1, batch),
            "hop": rng.random(batch),
            "look": rng.uniform(-1, 1, batch),
        }

        def run(f: Figure = f, v: dict[str, np.ndarray] = values, n: int = batch) -> object:
            return f.evaluate(v, frames=n)

        t = best_time(run, repeat=7)
        rows.append((f"batched, {samples} samples/curve", batch / t, "figures/s"))
        if samples == 256:
            fast = batch / t
    t_loop = best_time(lambda: loop_figure(fig, one), repeat=3)
    t_draw, t_slider = draw_times(fig)

    def general() -> object:
        # One setting through the batched path and a Drawing checked from scratch: what
        # figure.draw did before it had a path of its own.
        curves = fig.evaluate({k: [v] for k, v in one.items()}, frames=1)
        return Drawing.from_polylines(
            [np.stack([z[0].real, z[0].imag], axis=1) for z in curves],
            closed=[c.closed for c in fig.curves],
        )

    t_general = best_time(general, repeat=50)
    rows += [
        (
            "live figure.draw(values), 256 samples, a new setting each call",
            1 / t_draw,
            "figures/s (goal >= 9,000)",
        ),
        ("live figure.draw, one slider (look) moving", 1 / t_slider, "figures/s"),
        ("one setting by evaluate + a checked Drawing", 1 / t_general, "figures/s"),
        ("per-sample Python loop, 256 samples", 1 / t_loop, "figures/s"),
        ("ratio batched / loop (256)", fast * t_loop, "x"),
        ("ratio batched / ALS-2000 (3,000/s)", fast / 3000, "x (goal: 30,000/s, 10x)"),
        ("ratio draw / ALS-2000 (3,000/s)", 1 / t_draw / 3000, "x (goal >= 1x)"),
        ("ratio draw / evaluate + checked Drawing", t_general / t_draw, "x"),
    ]
    report(f"Oba-Q, {len(fig.curves)} curves (one core)", rows)


if __name__ == "__main__":
    main()
