"""Sweeps: a slider's figure at every one of the slider's positions, for the page to keep.

The tables and their answers (which of them are kept, and the thread that fills a head's
table: :mod:`.sweep`).

While a slider is dragged, the page draws at each display frame the figure at the position
the slider is at, from a table the server sent when the pointer came over the slider or the
drag began: no round trip per frame, and still nothing computed in the page. The positions
are the slider's own (its range in :data:`SWEEP_STEPS` steps, the other sliders as they
are), so the figure drawn at a position is the figure the live request would draw there.

- An analog figure's sweep is one evaluation of its equations at every position (one matrix
  product per curve, SPEC section 5). The strokes that no position changes are sent once;
  the first answer has the positions nearest the slider's (about :data:`FIRST_BYTES`), the
  page asks for the rest at once.
  A figure too large for :data:`MAX_SWEEP_BYTES` at every position is swept at every other
  position (or every fourth …): the page then draws the nearest one, and asks the live
  socket for the exact one.
- A turning head's sweep is one projection per position (SPEC section 6, some 20 ms each),
  made in the background: the slider's position first, then the whole range coarsely and
  finer (every 64th position, every 32nd, down to every 16th), so the page soon has a near
  position to draw everywhere; then the positions nearest where the slider is (the page
  says so when it asks for more, until the table is full). A live request at one of the
  positions is answered from the sweep (made at once if it is not made yet), and a sweep
  nobody asked about for :data:`IDLE` seconds is not made further.

An answer (``application/octet-stream``) is a 4-byte little-endian length, a JSON header,
spaces up to a multiple of 4 bytes, then float32 (x, y) pairs: the shared strokes first
(``shared.counts``: a count per stroke, null for a stroke that is not shared), then each
row's own strokes in order (``rows[i].counts``: null where the row has the shared stroke).
"""

from __future__ import annotations

import json
import secrets
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._types import FloatArray
from ..backends.pen import stroke_polylines
from ..errors import InbetweenerError
from ..frame import Layer
from ..scene import Scene
from .geometry import located
from .live import LIVE_TOLERANCE

__all__ = [
    "FIRST_BYTES",
    "IDLE",
    "MAX_SWEEP_BYTES",
    "SWEEP_STEPS",
    "Sweep",
    "analog_sweep",
    "coarse_to_fine",
]

SWEEP_STEPS = 200  # a slider's positions: low + k (high - low) / SWEEP_STEPS, k = 0 … 200
MAX_SWEEP_BYTES = 24 * 1024 * 1024  # the float32 points of one sweep, at most
FIRST_BYTES = 1024 * 1024  # the first answer's points: the positions nearest the slider's
IDLE = 5.0  # seconds: a head's sweep nobody asked about for this long is not made further


@dataclass(frozen=True)
class _Row:
    k: int
    counts: list[int | None]  # per stroke; None: the shared stroke
    closed: list[bool]
    data: bytes  # float32 (x, y) of the row's own strokes
    error: str | None = None


def _f32(lines: Sequence[FloatArray]) -> bytes:
    if not lines:
        return b""
    return np.ascontiguousarray(np.concatenate(lines), dtype="<f4").tobytes()


def coarse_to_fine(first: int, steps: int = SWEEP_STEPS) -> list[int]:
    """Positions 0 … steps in the order a sweep makes them: ``first``, then every 64th
    position, every 32nd, … every one, each round nearest to ``first`` first."""
    order = [first]
    seen = {first}
    stride = 1
    while stride * 2 <= steps:
        stride *= 2
    while stride >= 1:
        round_ = sorted(
            ({*range(0, steps + 1, stride), steps} - seen), key=lambda k: (abs(k - first), k)
        )
        order += round_
        seen.update(round_)
        stride //= 2
    return order


class Sweep:
    """One slider's figure at its positions ``k`` (the value ``low + k (high - low) /
    steps``), each made once, kept in the order they were made."""

    def __init__(
        self, *, kind: str, pot: str, low: float, high: float, positions: list[int]
    ) -> None:
        self.id = secrets.token_hex(8)
        self.kind = kind
        self.pot = pot
        self.low = float(low)
        self.high = float(high)
        self.steps = SWEEP_STEPS
        self.positions = positions  # in the order they are made
        self.shared_counts: list[int | None] | None = None
        self.shared_data = b""
        self.rows: list[_Row] = []
        self.size = 0  # bytes of float32 points kept
        self.error: str | None = None
        self.touched = time.monotonic()
        self.scene: Scene | None = None  # a head's: frame j is position positions[j]
        self.layers: dict[int, Layer] = {}  # a head's, by position (for live answers)
        self._claimed: set[int] = set()
        self._next = 0
        # The first position, then every 16th (about a dozen), are made first, in order.
        self._coarse = 1 + len({*range(0, SWEEP_STEPS + 1, 16), SWEEP_STEPS})
        self.focus: int | None = None  # where the slider was last seen (a head's sweep)
        self.cond = threading.Condition()

    @property
    def done(self) -> bool:
        return self.error is not None or len(self.rows) >= len(self.positions)

    def value(self, k: int) -> float:
        return self.low + k * (self.high - self.low) / self.steps

    def index(self, v: Any) -> int | None:
        """The position whose value is ``v`` (as a slider gives it), or None."""
        if not isinstance(v, (int, float)) or isinstance(v, bool) or self.high <= self.low:
            return None
        k = round((float(v) - self.low) / (self.high - self.low) * self.steps)
        if not 0 <= k <= self.steps or abs(self.value(k) - v) > 1e-6 * (self.high - self.low):
            return None
        return k

    def touch(self) -> None:
        self.touched = time.monotonic()

    def share(self, lines: Sequence[FloatArray], shared: Sequence[bool]) -> None:
        """Strokes every position draws alike, sent once."""
        self.shared_counts = [
            len(line) if s else None for line, s in zip(lines, shared, strict=True)
        ]
        self.shared_data = _f32([line for line, s in zip(lines, shared, strict=True) if s])
        self.size += len(self.shared_data)

    def add(
        self,
        k: int,
        lines: Sequence[FloatArray],
        closed: Sequence[bool],
        *,
        error: str | None = None,
    ) -> None:
        shared = self.shared_counts or [None] * len(lines)
        own = [line for line, c in zip(lines, shared, strict=False) if c is None]
        counts: list[int | None] = [
            len(line) if c is None else None for line, c in zip(lines, shared, strict=False)
        ]
        row = _Row(k, counts, [bool(c) for c in closed], _f32(own), error)
        with self.cond:
            self.rows.append(row)
            self.size += len(row.data)
            self.cond.notify_all()

    def fail(self, message: str) -> None:
        with self.cond:
            self.error = message
            self.cond.notify_all()

    def aim(self, v: Any) -> None:
        """The slider is at ``v`` now: after the coarse positions, make those near it."""
        if isinstance(v, (int, float)) and not isinstance(v, bool) and self.high > self.low:
            k = round((float(v) - self.low) / (self.high - self.low) * self.steps)
            self.focus = min(self.steps, max(0, k))

    def claim(self) -> int | None:
        """The next position nobody is making yet (now claimed), or None: the positions in
        their order down to every 16th, then the one nearest the slider's."""
        with self.cond:
            while self._next < min(self._coarse, len(self.positions)):
                k = self.positions[self._next]
                self._next += 1
                if k not in self._claimed:
                    self._claimed.add(k)
                    return k
            free = [k for k in self.positions if k not in self._claimed]
            if not free:
                return None
            f = self.focus if self.focus is not None else self.positions[0]
            k = min(free, key=lambda k: (abs(k - f), k))
            self._claimed.add(k)
            return k

    # -- a head's positions ---------------------------------------------------------------
    def make(self, k: int) -> Layer | None:
        """Project position ``k`` (a head's sweep) and keep it; its layer, or None where
        nothing of the head is drawn."""
        assert self.scene is not None
        j = self.positions.index(k)
        try:
            layer: Layer | None = self.scene.frame(j).layers[0]
        except InbetweenerError as exc:
            layer = None
            self.add(k, [], [], error=located(exc, source="scene")["message"])
        if layer is not None:
            lines = stroke_polylines(layer, tolerance=LIVE_TOLERANCE)
            if self.size + 8 * sum(len(line) for line in lines) > MAX_SWEEP_BYTES:
                self.fail("the sweep is too large to keep; the slider asks for each position")
                return layer
            with self.cond:
                self.layers[k] = layer
            self.add(k, lines, layer.drawing.closed)
        return layer

    def layer_at(self, k: int, *, wait: float = 0.25) -> Layer | None:
        """The head at position ``k``: kept, made now, or (being made) waited for."""
        self.focus = k
        with self.cond:
            if k in self.layers:
                return self.layers[k]
            mine = k not in self._claimed
            self._claimed.add(k)
            if not mine:
                self.cond.wait_for(lambda: k in self.layers or self.done, timeout=wait)
                return self.layers.get(k)
        return self.make(k)

    # -- answers ------------------------------------------------------------------------
    def answer(self, since: int = 0, *, wait: float = 0.0, limit: int | None = None) -> bytes:
        """The rows made after the first ``since`` (waiting up to ``wait`` seconds for one;
        about ``limit`` bytes of points at most, the rest left for the next answer), with
        the shared strokes when ``since`` is 0. ``done``: the page has every row."""
        with self.cond:
            self.touch()
            if wait > 0 and len(self.rows) <= since and not self.done:
                self.cond.wait_for(lambda: len(self.rows) > since or self.done, timeout=wait)
            rows = self.rows[since:]
            if limit is not None:
                size = len(self.shared_data) if since == 0 else 0
                for n, r in enumerate(rows):
                    size += len(r.data)
                    if size > limit and n > 0:
                        rows = rows[:n]
                        break
            done = self.done and since + len(rows) == len(self.rows)
            error = self.error
        head: dict[str, Any] = {
            "id": self.id,
            "kind": self.kind,
            "pot": self.pot,
            "low": self.low,
            "high": self.high,
            "steps": self.steps,
            "positions": len(self.positions),
            "done": done,
            "next": since + len(rows),
            "shared": {"counts": self.shared_counts} if since == 0 and self.shared_counts else None,
            "rows": [
                {"k": r.k, "counts": r.counts, "closed": r.closed}
                | ({"error": r.error} if r.error else {})
                for r in rows
            ],
        }
        if error:
            head["error"] = error
        text = json.dumps(head, separators=(",", ":")).encode("utf-8")
        text += b" " * (-len(text) % 4)
        parts = [len(text).to_bytes(4, "little"), text]
        if head["shared"] is not None:
            parts.append(self.shared_data)
        parts += [r.data for r in rows]
        return b"".join(parts)


def analog_sweep(
    fig: Any,
    pot: str,
    others: dict[str, float],
    *,
    near: float | None = None,
    max_bytes: int = MAX_SWEEP_BYTES,
) -> Sweep:
    """The figure ``fig`` at every position of ``pot``, the other pots at ``others``; the
    positions nearest to the value ``near`` first (what a drag from there needs first)."""
    p = next(q for q in fig.pots if q.name == pot)
    drawn = fig.draw(others)  # at one setting: the template and the styles
    template, styles = drawn.drawing, drawn.styles
    first = stroke_polylines(Layer(template, styles), tolerance=LIVE_TOLERANCE)
    per_row = 8 * sum(len(line) for line in first)
    stride = 1
    while stride < SWEEP_STEPS and (SWEEP_STEPS // stride + 1) * per_row * 1.25 > max_bytes:
        stride *= 2
    ks = list(range(0, SWEEP_STEPS + 1, stride))
    if ks[-1] != SWEEP_STEPS:
        ks.append(SWEEP_STEPS)
    span = p.high - p.low
    k0 = (near - p.low) / span * SWEEP_STEPS if near is not None and span > 0 else 0.0
    ks.sort(key=lambda k: (abs(k - k0), k))
    sweep = Sweep(kind="analog", pot=pot, low=p.low, high=p.high, positions=ks)
    grid = np.array([sweep.value(k) for k in ks])
    # At t = 0 and frame 0, as ``Figure.draw`` draws a single setting.
    z = np.concatenate(fig.evaluate({**others, pot: grid}, frames=len(ks), t=0.0, f=0.0), axis=1)
    # Strokes whose curves do not name the pot are sent once (decided from the figure's
    # expressions: comparing the drawn points would hang on their last bits).
    shared = [not moved for moved in fig.moved_by(pot)]
    rows = []
    for r in range(len(ks)):
        xy = np.stack([z[r].real, z[r].imag], axis=1)
        rows.append(
            stroke_polylines(Layer(template.with_points(xy), styles), tolerance=LIVE_TOLERANCE)
        )
    sweep.share(rows[0], shared)
    for k, lines in zip(ks, rows, strict=True):
        sweep.add(k, lines, template.closed)
    return sweep
