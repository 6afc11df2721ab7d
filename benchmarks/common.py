"""Shared benchmark helpers: one core for numpy, best-of-N timing, whole processes timed,
and a plain report."""

from __future__ import annotations

import os

# Child processes (ours and the peers) run in the environment this one was started in.
ORIGINAL_ENV = dict(os.environ)
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import resource  # noqa: E402  (threads are set above, before numpy loads)
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable, Sequence  # noqa: E402
from dataclasses import dataclass, field  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402

from inbetweener import Drawing  # noqa: E402

# INBETWEENER_QUICK=1 runs every benchmark on small sizes, once: the README test uses it to
# check that the commands it shows still work. The figures are only meaningful without it.
QUICK = bool(os.environ.get("INBETWEENER_QUICK"))


def best_time(fn: Callable[[], object], *, repeat: int = 7, min_time: float = 0.0) -> float:
    """The best wall time of ``repeat`` runs (the least disturbed by a shared machine)."""
    best = float("inf")
    for _ in range(1 if QUICK else repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return max(best, min_time)


def wiggly_drawing(n: int, *, seed: int = 1, stroke_len: int = 1000) -> Drawing:
    """n points of a hand-like scribble (spacing 4 units), strokes of ``stroke_len`` points
    with about 2% corners: the kind of input a tablet gives."""
    rng = np.random.default_rng(seed)
    angle = np.cumsum(rng.normal(0.0, 0.35, n))
    pts = np.cumsum(np.c_[np.cos(angle), np.sin(angle)] * 4.0, axis=0)
    codes = np.ones(n, dtype=np.int8)
    codes[rng.integers(0, n, n // 50)] = 2
    codes[0::stroke_len] = 0
    codes[stroke_len - 1 :: stroke_len] = 3
    codes[-1] = 3
    return Drawing.from_arrays(pts, codes)


def size(full: int, quick: int) -> int:
    """A benchmark's size: ``full`` normally, ``quick`` in quick mode."""
    return quick if QUICK else full


def report(title: str, rows: list[tuple[str, float, str]]) -> None:
    print(f"\n## {title}")
    width = max(len(name) for name, _, _ in rows)
    for name, value, unit in rows:
        print(f"  {name:<{width}}  {value:>14,.3f}  {unit}")


@dataclass
class Runs:
    """Wall and CPU seconds (user + system) of repeated runs of one command."""

    name: str
    wall: list[float] = field(default_factory=list)
    cpu: list[float] = field(default_factory=list)

    @property
    def best(self) -> float:
        return min(self.wall)

    @property
    def median(self) -> float:
        return statistics.median(self.wall)

    @property
    def best_cpu(self) -> float:
        return min(self.cpu)


def run_process(cmd: Sequence[str], runs: Runs, **kwargs: Any) -> subprocess.CompletedProcess[str]:
    """Run a whole process to its end; add its wall and CPU time (its children's too) to
    ``runs``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    kwargs.setdefault("env", ORIGINAL_ENV)
    done = subprocess.run(list(cmd), check=True, capture_output=True, text=True, **kwargs)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    runs.wall.append(wall)
    runs.cpu.append(
        after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime,
    )
    return done


def load() -> str:
    """The machine's load: 1-minute load average over its cores."""
    one, _, _ = os.getloadavg()
    return f"load average {one:.2f} on {os.cpu_count()} cores"


def inbetweener_command() -> list[str]:
    """How this interpreter starts the command line (a venv's interpreter is a user's)."""
    return [sys.executable, "-m", "inbetweener"]


def bytecode_env(tmp: Path, src: Path | None) -> dict[str, str]:
    """The environment of a child process that runs ``src`` (a checkout's src folder; None:
    as this one) with its bytecode cached in ``tmp``, as an installed package has it (pip
    compiles it): a source tree run with ``PYTHONDONTWRITEBYTECODE=1``, as on the shared
    machine, compiles every module of its own at each start."""
    env = dict(ORIGINAL_ENV)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env["PYTHONPYCACHEPREFIX"] = str(tmp / "pycache")
    if src is not None:
        env["PYTHONPATH"] = str(src.resolve())
    return env


def warm_up(scene: Path, env: dict[str, str], tmp: Path) -> None:
    """One frame of ``scene`` rendered with ``env``: its bytecode cached, its files read."""
    cmd = [*inbetweener_command(), "render", str(scene), "-o", str(tmp / "warm.png")]
    run_process([*cmd, "--frames", "1-1", "-q"], Runs("warm-up"), env=env)


SPIN = "s = 0\nfor i in range(4_000_000):\n    s += i"


def core_throughput(cores: int) -> float:
    """How many times one process's throughput ``cores`` CPU-bound processes give at once."""
    alone = float("inf")
    for _ in range(2):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", SPIN], check=True)
        alone = min(alone, time.perf_counter() - t0)
    t0 = time.perf_counter()
    procs = [subprocess.Popen([sys.executable, "-c", SPIN]) for _ in range(cores)]
    for proc in procs:
        proc.wait()
    together = time.perf_counter() - t0
    return cores * alone / together
