"""Scenes compiled for the preview, kept by content, and the frames asked of them.

The page sends its whole document after an edit; the document's digest (its *token*)
names the compiled scene, so frames asked for later (scrubbing, playing) need only the
token. A few recent scenes are kept, and a few hundred of their encoded frames.
"""

from __future__ import annotations

import hashlib
import pickle
import threading
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InbetweenerError
from ..scene import Scene, scene_from_json
from ..scene.context import Parsed
from ..scene.model import SceneModel as _SceneModel  # noqa: F401

# The models are imported (built) with the server, not on the first edit: in a process that
# validates a document at every edit they are faster than scene/quick_check.py's check on a
# large drawing (18 ms against 26 for 20,000 points), and scene/load.py takes them once here.
from .geometry import encode_frame, located, motion_ticks

__all__ = ["Compiled", "Previewer", "token_of"]

PREVIEW_TOLERANCE = 0.35  # pixels of the scene's canvas


def token_of(doc: Any) -> str:
    """A name for the document's content: the digest of its pickle (the floats as their
    bits, a fifth of the time of writing them as JSON). A document sent again with its keys
    in another order gets another token, and is compiled again: nothing else differs."""
    data = pickle.dumps(doc, protocol=pickle.HIGHEST_PROTOCOL)
    return hashlib.sha1(data, usedforsecurity=False).hexdigest()[:20]


@dataclass
class Compiled:
    scene: Scene
    frames: OrderedDict[tuple[int, float], dict[str, Any]] = field(default_factory=OrderedDict)


@dataclass
class Previewer:
    """Compiles documents and encodes their frames, remembering recent ones."""

    keep_scenes: int = 6
    keep_frames: int = 400
    source: str = "scene"
    _scenes: OrderedDict[str, Compiled] = field(default_factory=OrderedDict)
    _lock: threading.Lock = field(default_factory=threading.Lock)
    # The drawings and paths of the last documents, parsed: after an edit of one drawing,
    # only that one is parsed again (the rest of the compile is a few shots).
    _parsed: Parsed = field(default_factory=Parsed)

    def compile(self, doc: Any) -> tuple[str, Compiled | None, dict[str, Any] | None]:
        """(token, compiled scene or None, located error or None)."""
        token = token_of(doc)
        with self._lock:
            hit = self._scenes.get(token)
            if hit is not None:
                self._scenes.move_to_end(token)
                return token, hit, None
        try:
            scene = scene_from_json(doc, source=self.source, parsed=self._parsed)
        except InbetweenerError as exc:
            return token, None, located(exc, source=self.source)
        except RecursionError:
            return token, None, located("the document is nested too deeply", source="")
        compiled = Compiled(scene)
        with self._lock:
            self._scenes[token] = compiled
            while len(self._scenes) > self.keep_scenes:
                self._scenes.popitem(last=False)
        return token, compiled, None

    def get(self, token: str) -> Compiled | None:
        with self._lock:
            return self._scenes.get(token)

    def summary(self, compiled: Compiled) -> dict[str, Any]:
        s = compiled.scene
        count = s.frame_count
        at = np.arange(count, dtype=np.float64)
        key = np.zeros(count, dtype=bool)
        for layer in s.layers:  # as Scene.frames marks keys, without drawing the frames
            u, shown = layer.local(at)
            rows = np.flatnonzero(shown)
            if len(rows):
                key[rows] |= layer.keys(u[rows])
        return {
            "frame_count": count,
            "fps": s.fps,
            "width": s.width,
            "height": s.height,
            "keys": np.flatnonzero(key).tolist(),
            "layers": [_layer_span(layer) for layer in s.layers],
        }

    def frames(
        self, compiled: Compiled, indices: Sequence[int], *, tolerance: float = PREVIEW_TOLERANCE
    ) -> tuple[dict[str, Any], dict[str, Any] | None]:
        """Encoded frames by index (those that exist), and a located error met on the way."""
        s = compiled.scene
        wanted = sorted({int(i) for i in indices if 0 <= int(i) < s.frame_count})
        out: dict[str, Any] = {}
        missing = []
        with self._lock:
            for i in wanted:
                hit = compiled.frames.get((i, tolerance))
                if hit is not None:
                    out[str(i)] = hit
                else:
                    missing.append(i)
        if missing:
            try:
                made = {f.index: encode_frame(f, tolerance=tolerance) for f in s.frames(missing)}
            except InbetweenerError as exc:
                return out, located(exc, source=self.source)
            with self._lock:
                for i, enc in made.items():
                    compiled.frames[(i, tolerance)] = enc
                    out[str(i)] = enc
                while len(compiled.frames) > self.keep_frames:
                    compiled.frames.popitem(last=False)
        return out, None

    def ticks(self, compiled: Compiled, layer: int, shot: int) -> list[dict[str, Any]]:
        return motion_ticks(compiled.scene, layer, shot)


def _layer_span(layer: Any) -> dict[str, Any]:
    """Where a layer's shots sit on the timeline (in frames of the scene's rate)."""
    return {
        "name": layer.name,
        "start": layer.start,
        "offsets": list(layer.offsets),
    }
