"""The latest sweeps, by what they sweep, and the worker thread that makes a turning head's
positions in the background (the tables themselves, and their answers: :mod:`.sweep_table`).
"""

from __future__ import annotations

import json
import logging
import threading
import time
from collections import OrderedDict
from typing import Any

import numpy as np

from ..errors import InbetweenerError
from ..frame import Layer
from ..scene import scene_from_json
from .geometry import encode_layer_binary, located
from .live import (
    LIVE_TOLERANCE,
    TURN_AXES,
    LiveError,
    LiveFigures,
    live_shot,
    pot_values,
    turn_document,
)
from .sweep_table import (
    FIRST_BYTES,
    IDLE,
    MAX_SWEEP_BYTES,
    SWEEP_STEPS,
    Sweep,
    analog_sweep,
    coarse_to_fine,
)

__all__ = [
    "FIRST_BYTES",
    "IDLE",
    "KEEP",
    "MAX_SWEEP_BYTES",
    "SWEEP_STEPS",
    "Sweep",
    "Sweeps",
    "analog_sweep",
    "coarse_to_fine",
]

log = logging.getLogger(__name__)

KEEP = 3  # sweeps kept (the latest ones)


class Sweeps:
    """The latest sweeps, by what they sweep; a worker thread makes the heads' positions."""

    def __init__(self, live: LiveFigures, *, keep: int = KEEP, max_bytes: int = MAX_SWEEP_BYTES):
        self.live = live
        self.keep = keep
        self.max_bytes = max_bytes
        self._by_key: OrderedDict[str, Sweep] = OrderedDict()
        self._lock = threading.Lock()
        self._wake = threading.Event()
        self._worker: threading.Thread | None = None

    def start(self, doc: Any, layer: int, shot: int, pot: str, values: dict[str, Any]) -> Sweep:
        """The sweep of slider ``pot`` of a shot (an analog figure's pot, or a head's yaw,
        pitch or roll), the other sliders at ``values``: kept, or begun."""
        s = live_shot(doc, layer, shot)
        if s.get("kind") == "analog":
            fig = self.live.figure(doc, layer, shot)
            if pot not in fig.pot_names:
                raise LiveError(
                    f"layers[{layer}].shots[{shot}]: figure {fig.name!r} has no pot {pot!r} "
                    f"(pots: {', '.join(fig.pot_names)})"
                )
            others = {n: v for n, v in pot_values(fig, values).items() if n != pot}
            key = json.dumps([self.live.figure_key(doc, layer, shot), pot, sorted(others.items())])
            found = self._found(key)
            if found is not None:
                return found
            v = pot_values(fig, values).get(pot)
            made = analog_sweep(fig, pot, others, near=v, max_bytes=self.max_bytes)
            return self._keep(key, made)
        if s.get("kind") != "turn":
            raise LiveError(f"layers[{layer}].shots[{shot}]: not an analog shot or a turning head")
        if pot not in TURN_AXES:
            raise LiveError(f"a head turns by {', '.join(TURN_AXES)}, not {pot!r}")
        key = self._turn_key(doc, layer, shot, pot, values)
        found = self._found(key)
        if found is not None:
            return found
        lo, hi = TURN_AXES[pot]
        v = values.get(pot)
        v = float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else 0.0
        k0 = int(np.clip(round((v - lo) / (hi - lo) * SWEEP_STEPS), 0, SWEEP_STEPS))
        sweep = Sweep(kind="turn", pot=pot, low=lo, high=hi, positions=coarse_to_fine(k0))
        along = [sweep.value(k) for k in sweep.positions]
        mini = turn_document(doc, layer, shot, values, axis=pot, along=along)
        try:
            sweep.scene = scene_from_json(mini, source="scene")  # checks the first position
        except InbetweenerError as exc:
            raise LiveError(located(exc, source="scene")["message"]) from None
        self._keep(key, sweep)
        self._start_worker()
        return sweep

    def get(self, sweep_id: str) -> Sweep | None:
        with self._lock:
            return next((s for s in self._by_key.values() if s.id == sweep_id), None)

    def turn_binary(
        self, doc: Any, layer: int, shot: int, values: dict[str, Any], extra: dict[str, Any]
    ) -> bytes:
        """A live redraw of a head: from the sweep of the slider being dragged
        (``values["sweep"]``) when the values are one of its positions, else projected."""
        drawn = self._from_sweep(doc, layer, shot, values)
        if drawn is None:
            return self.live.turn_binary(doc, layer, shot, values, extra)
        return encode_layer_binary(drawn, tolerance=LIVE_TOLERANCE, extra=extra)

    def _from_sweep(self, doc: Any, layer: int, shot: int, values: dict[str, Any]) -> Layer | None:
        axis = values.get("sweep")
        if axis not in TURN_AXES:
            return None
        try:
            key = self._turn_key(doc, layer, shot, axis, values)
        except LiveError:
            return None
        with self._lock:
            sweep = self._by_key.get(key)
        if sweep is None or sweep.error is not None:
            return None
        k = sweep.index(values.get(axis))
        if k is None:
            return None
        sweep.touch()
        return sweep.layer_at(k)

    def _turn_key(self, doc: Any, layer: int, shot: int, axis: str, values: dict[str, Any]) -> str:
        mini = turn_document(doc, layer, shot, values)
        mini["layers"][0]["shots"][0]["tracks"].pop(axis, None)  # swept: not part of the key
        return json.dumps([mini, axis], sort_keys=True)

    def _found(self, key: str) -> Sweep | None:
        with self._lock:
            hit = self._by_key.get(key)
            if hit is not None and hit.error is None:
                self._by_key.move_to_end(key)
                hit.touch()
                self._wake.set()
                return hit
        return None

    def _keep(self, key: str, sweep: Sweep) -> Sweep:
        with self._lock:
            self._by_key[key] = sweep
            self._by_key.move_to_end(key)
            while len(self._by_key) > self.keep:
                self._by_key.popitem(last=False)
        return sweep

    # -- the worker ---------------------------------------------------------------------
    def _start_worker(self) -> None:
        with self._lock:
            if self._worker is None or not self._worker.is_alive():
                self._worker = threading.Thread(target=self._work, name="sweeps", daemon=True)
                self._worker.start()
        self._wake.set()

    def _pending(self) -> Sweep | None:
        """The latest head's sweep someone asks about that has positions to make."""
        now = time.monotonic()
        with self._lock:
            for s in reversed(self._by_key.values()):
                if s.kind == "turn" and not s.done and now - s.touched < IDLE:
                    return s
        return None

    def _work(self) -> None:
        while True:
            sweep = self._pending()
            k = sweep.claim() if sweep is not None else None
            if sweep is None or k is None:
                self._wake.wait(1.0)
                self._wake.clear()
                continue
            try:
                sweep.make(k)
            except Exception as exc:  # a bug: stop this sweep, keep the worker
                log.exception("sweep of %s failed", sweep.pot)
                sweep.fail(f"the sweep failed: {exc}")
