"""Benchmark of the analog computer method (issue 5): Oba-Q evaluated in real time.

Run:  python benchmarks/bench_analog.py

The whole Oba-Q figure, 256 samples per curve, for many settings of its pots at once
(vectorised across frames, curves and samples), against a plain per-sample Python loop
measured in the same run. The ALS-2000 redrew its figure 3,000 times a second: the live
``figure.draw`` (one setting, as a slider gives) is measured against that rate and against
the batched path with a Drawing checked from scratch (what it did before), in the same run.
"""

from __future__ import annotations

import cmath
import dataclasses
import math

import numpy as np

import common  # noqa: F401  (one thread before numpy loads)
from common import best_time, report, size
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


def main() -> None:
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
    t_draw = best_time(lambda: fig.draw(one), repeat=200)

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
        ("live figure.draw(values), 256 samples", 1 / t_draw, "figures/s (goal >= 3,000)"),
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
