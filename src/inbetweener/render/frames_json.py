"""Every frame of a scene as JSON: typed points, and optionally smoothed polylines.

The document is written as a stream, one frame at a time (:func:`write_frames`), so a
long scene costs the memory of one frame, not of the whole file.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator
from typing import IO, Any

from ..backends.pen import stroke_polylines
from ..formats.drawing_json import point_rows
from ..frame import Frame, Layer
from ..scene import Scene

__all__ = ["FRAMES_FORMAT", "frames_document", "write_frames"]

FRAMES_FORMAT = "inbetweener/frames"


def _layer_entry(layer: Layer, smooth_tolerance: float | None) -> dict[str, Any]:
    d = layer.drawing
    entry: dict[str, Any] = {
        "layer": layer.name,
        "opacity": layer.opacity,
        "points": point_rows(d),  # [x, y, kind], with the width factor where there is one
        "closed": [i for i, c in enumerate(d.closed) if c],
    }
    if smooth_tolerance is not None:
        entry["polylines"] = [
            line.tolist() for line in stroke_polylines(layer, tolerance=smooth_tolerance)
        ]
    return entry


def _frame_entry(frame: Frame, smooth_tolerance: float | None) -> dict[str, Any]:
    layers = [_layer_entry(layer, smooth_tolerance) for layer in frame.layers]
    return {"index": frame.index, "time": frame.time, "key": frame.is_key, "layers": layers}


def _head(scene: Scene, fps: float | None) -> dict[str, Any]:
    return {
        "format": FRAMES_FORMAT,
        "version": 2,
        "canvas": {"width": scene.width, "height": scene.height, "fps": scene.rate(fps)},
        "frame_count": scene.frame_count_at(fps),
    }


def frames_document(
    scene: Scene,
    *,
    smooth_tolerance: float | None = None,
    fps: float | None = None,
    indices: Iterable[int] | None = None,
) -> dict[str, Any]:
    """The frames JSON of ``indices`` (0-based, default: every frame) at ``fps``; each
    frame's ``index`` is its 0-based index, as in the Python API."""
    frames = [_frame_entry(f, smooth_tolerance) for f in scene.frames(indices, fps=fps)]
    return {**_head(scene, fps), "frames": frames}


def frames_chunks(
    scene: Scene,
    *,
    smooth_tolerance: float | None = None,
    fps: float | None = None,
    indices: Iterable[int] | None = None,
) -> Iterator[str]:
    """:func:`frames_document` as compact JSON text, in pieces of one frame each."""
    head = json.dumps(_head(scene, fps), separators=(",", ":"))
    yield head[:-1] + ',"frames":['
    # A layer that shows the same drawing as in the frame before (a hold, a layer that
    # stopped moving) is written from the text made then.
    last: dict[int, tuple[Any, str, float, str]] = {}
    for n, frame in enumerate(scene.frames(indices, fps=fps)):
        texts = []
        for k, layer in enumerate(frame.layers):
            seen = last.get(k)
            if seen is not None and seen[:3] == (layer.drawing, layer.name, layer.opacity):
                texts.append(seen[3])
                continue
            text = json.dumps(_layer_entry(layer, smooth_tolerance), separators=(",", ":"))
            last[k] = (layer.drawing, layer.name, layer.opacity, text)
            texts.append(text)
        key = "true" if frame.is_key else "false"
        yield (
            f'{"," if n else ""}{{"index":{frame.index},"time":{json.dumps(frame.time)},'
            f'"key":{key},"layers":[{",".join(texts)}]}}'
        )
    yield "]}\n"


def write_frames(
    stream: IO[str],
    scene: Scene,
    *,
    smooth_tolerance: float | None = None,
    fps: float | None = None,
    indices: Iterable[int] | None = None,
) -> int:
    """Write the frames JSON to ``stream`` one frame at a time; returns the frames written."""
    count = -1
    for text in frames_chunks(scene, smooth_tolerance=smooth_tolerance, fps=fps, indices=indices):
        stream.write(text)
        count += 1
    return count - 1
