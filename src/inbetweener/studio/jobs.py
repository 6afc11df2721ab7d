"""Exports run by the renderer in a background thread, with progress the page can ask for."""

from __future__ import annotations

import itertools
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

from ..errors import InbetweenerError
from ..records import WRITERS

__all__ = ["EXPORTS", "Export", "Job", "Jobs"]


class Export(NamedTuple):
    """One choice of the export panel: its label, and the suffix of the file it writes."""

    label: str
    suffix: str


# What the export panel offers, from the writers' records, by writer name.
EXPORTS: dict[str, Export] = {
    w.name: Export(w.label, w.suffixes[0]) for w in WRITERS.values() if w.label is not None
}


class Cancelled(Exception):
    pass


@dataclass
class Job:
    id: str
    output: str
    writer: str
    state: str = "running"  # running, done, failed, cancelled
    done: int = 0
    total: int = 0
    error: str | None = None
    started: float = field(default_factory=time.time)
    finished: float | None = None
    cancel: threading.Event = field(default_factory=threading.Event)

    def public(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "output": self.output,
            "writer": self.writer,
            "state": self.state,
            "done": self.done,
            "total": self.total,
            "error": self.error,
            "seconds": (self.finished or time.time()) - self.started,
        }


class Jobs:
    """Running and finished exports (the last few dozen)."""

    def __init__(self) -> None:
        self._jobs: dict[str, Job] = {}
        self._ids = itertools.count(1)
        self._lock = threading.Lock()

    def start(self, scene: Any, out: Path, shown: str, writer: str) -> Job:
        from ..render import render

        job = Job(f"job{next(self._ids)}", shown, writer)
        with self._lock:
            self._jobs[job.id] = job
            for old in list(self._jobs)[:-40]:
                if self._jobs[old].state != "running":
                    del self._jobs[old]

        def tick(done: int, total: int) -> None:
            job.done, job.total = done, total
            if job.cancel.is_set():
                raise Cancelled

        def run() -> None:
            try:
                job.total = scene.frame_count
                render(scene, out, writer=writer, progress=tick)
                job.state = "done"
            except Cancelled:
                job.state = "cancelled"
            except InbetweenerError as exc:
                job.state, job.error = "failed", str(exc)
            except Exception as exc:  # an unexpected failure is shown, not swallowed
                job.state, job.error = "failed", f"{type(exc).__name__}: {exc}"
            finally:
                job.finished = time.time()

        threading.Thread(target=run, name=f"export-{job.id}", daemon=True).start()
        return job

    def get(self, job_id: str) -> Job | None:
        with self._lock:
            return self._jobs.get(job_id)
