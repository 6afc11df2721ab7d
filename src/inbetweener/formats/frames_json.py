"""Every frame of a scene as JSON: typed points, and optionally smoothed polylines."""

from __future__ import annotations

from typing import Any

from ..core.smooth import smooth
from .scene import Scene

FRAMES_FORMAT = "inbetweener/frames"


def frames_document(scene: Scene, *, smooth_tolerance: float | None = None) -> dict[str, Any]:
    frames = []
    for frame in scene.frames():
        layers = []
        for layer in frame.layers:
            d = layer.drawing
            entry: dict[str, Any] = {
                "points": [[x, y, k] for x, y, k in d.rows()],
                "closed": [i for i, c in enumerate(d.closed) if c],
            }
            if smooth_tolerance is not None:
                entry["polylines"] = [
                    line.tolist()
                    for line in smooth(d, method=layer.styles[0].curve, tolerance=smooth_tolerance)
                ]
            layers.append(entry)
        frames.append({"index": frame.index, "key": frame.is_key, "layers": layers})
    return {
        "format": FRAMES_FORMAT,
        "version": 1,
        "canvas": {"width": scene.width, "height": scene.height, "fps": scene.fps},
        "frame_count": scene.frame_count,
        "frames": frames,
    }
