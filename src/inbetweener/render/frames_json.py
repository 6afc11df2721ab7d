"""Every frame of a scene as JSON: typed points, and optionally smoothed polylines."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from ..backends.pen import stroke_polylines
from ..scene import Scene

FRAMES_FORMAT = "inbetweener/frames"


def frames_document(
    scene: Scene,
    *,
    smooth_tolerance: float | None = None,
    fps: float | None = None,
    indices: Iterable[int] | None = None,
) -> dict[str, Any]:
    """The frames JSON of ``indices`` (0-based, default: every frame) at ``fps``; each
    frame's ``index`` is its 0-based index, as in the Python API."""
    frames = []
    for frame in scene.frames(indices, fps=fps):
        layers = []
        for layer in frame.layers:
            d = layer.drawing
            entry: dict[str, Any] = {
                "layer": layer.name,
                "opacity": layer.opacity,
                "points": [[x, y, k] for x, y, k in d.rows()],
                "closed": [i for i, c in enumerate(d.closed) if c],
            }
            if smooth_tolerance is not None:
                entry["polylines"] = [
                    line.tolist() for line in stroke_polylines(layer, tolerance=smooth_tolerance)
                ]
            layers.append(entry)
        frames.append(
            {"index": frame.index, "time": frame.time, "key": frame.is_key, "layers": layers}
        )
    rate = scene.rate(fps)
    return {
        "format": FRAMES_FORMAT,
        "version": 2,
        "canvas": {"width": scene.width, "height": scene.height, "fps": rate},
        "frame_count": scene.frame_count_at(fps),
        "frames": frames,
    }
