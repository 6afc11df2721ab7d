"""Benchmark of a turning head (issue 12): one frame of examples/head_turn.json.

Run:  python benchmarks/bench_turn.py

Each frame lifts the face's features onto the clay model, turns and projects them, cuts
what the head hides, fills what is left of closed features, and finds the outline (the
body's silhouette). Timed over 24 views of each of the example's two shots: orthographic,
and in perspective with the wireframe; the best of a few passes.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import common  # noqa: F401  (sets one thread before numpy loads)
from common import best_time, report
from inbetweener.surface import Surface, View, project_features

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "head_turn.json"


def main() -> None:
    from inbetweener.scene import load_scene

    scene = load_scene(str(EXAMPLE))
    features = scene.drawings["face"]
    head = Surface.head()
    frontal = View((320.0, 250.0), 160.0)
    yaws = np.linspace(-75.0, 75.0, 24)
    rows = []
    for name, projection, wireframe in (
        ("orthographic", "orthographic", False),
        ("perspective, wireframe", "perspective", True),
    ):
        views = [
            View(
                (320.0, 250.0),
                160.0,
                yaw=float(yaw),
                pitch=-6.0,
                projection=projection,  # type: ignore[arg-type]
                distance=5.0,
            )
            for yaw in yaws
        ]

        def frames(views: list[View] = views, wireframe: bool = wireframe) -> None:
            for view in views:
                project_features(features, head, view, frontal=frontal, wireframe=wireframe)

        rows.append((name, best_time(frames, repeat=5) / len(views) * 1e3, "ms per frame"))
    report("turning head, head_turn.json's face on Surface.head() (one core)", rows)


if __name__ == "__main__":
    main()
