"""Import a fixed sample of real-world clip art and count what imports, what is refused, what
crashes and what hangs.

The corpus is Debian's ``openclipart-svg`` package (drawings made by other people with other
programs), unpacked into a folder that ``INBETWEENER_SVG_CORPUS`` (or the first argument)
names::

    apt-get download openclipart-svg
    dpkg-deb -x openclipart-svg_*.deb "$INBETWEENER_SVG_CORPUS"
    python3 benchmarks/svg_corpus.py --sample 300

The sample is every k-th file of the sorted list (k chosen for ``--sample`` files), so it is
the same on every machine. Each file is imported in a worker process with a time limit; a
worker that overruns it is killed and counted as a hang. Exit status 1 if anything crashed
(an exception other than FormatError) or hung.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import sys
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

__all__ = ["Outcome", "corpus_files", "import_one", "run"]


@dataclass(frozen=True)
class Outcome:
    path: str
    status: str  # "ok", "refused" (FormatError), "crash" (anything else), "hang"
    seconds: float
    message: str = ""
    points: int = 0
    strokes: int = 0
    error: float = 0.0


def corpus_files(root: Path, sample: int) -> list[Path]:
    files = sorted(p for p in root.rglob("*") if p.suffix.lower() in (".svg", ".svgz"))
    if not files:
        return []
    step = max(len(files) // sample, 1)
    return files[::step][:sample]


def import_one(path: str, tolerance: float) -> Outcome:
    from inbetweener import FormatError, import_svg

    start = time.perf_counter()
    try:
        imp = import_svg(path, tolerance=tolerance)
    except FormatError as exc:
        return Outcome(path, "refused", time.perf_counter() - start, str(exc))
    except Exception as exc:  # a crash: what this benchmark looks for
        tb = traceback.format_exception_only(type(exc), exc)[-1].strip()
        return Outcome(path, "crash", time.perf_counter() - start, tb)
    return Outcome(
        path,
        "ok",
        time.perf_counter() - start,
        points=sum(len(d) for d in imp.drawings.values()),
        strokes=sum(len(d.strokes) for d in imp.drawings.values()),
        error=imp.error,
    )


def _limit_memory(megabytes: int) -> None:
    """Pool initializer: a worker that needs more memory than this fails with MemoryError
    (counted as a crash) instead of exhausting the machine."""
    try:
        import resource

        cap = megabytes * 1024 * 1024
        resource.setrlimit(resource.RLIMIT_AS, (cap, cap))
    except (ImportError, ValueError, OSError):  # pragma: no cover - not on this platform
        pass


def run(
    files: list[Path],
    *,
    workers: int,
    limit: float,
    tolerance: float,
    memory: int = 4096,
    verbose: bool = False,
) -> list[Outcome]:
    """Import every file in a pool; a file that overruns ``limit`` seconds is a hang (its
    pool is killed and the files left are given to a fresh one)."""
    ctx = mp.get_context("fork" if sys.platform != "win32" else "spawn")
    todo = [str(f) for f in files]
    done: dict[str, Outcome] = {}
    while todo:
        pool = ctx.Pool(workers, initializer=_limit_memory, initargs=(memory,))
        pending = {p: pool.apply_async(import_one, (p, tolerance)) for p in todo}
        started = time.monotonic()
        hung: str | None = None
        for k, (p, result) in enumerate(pending.items()):
            # A file may wait for the workers before it: allow for the ones ahead of it.
            wait = limit * (1 + k // workers) - (time.monotonic() - started)
            try:
                done[p] = result.get(timeout=max(wait, 1.0))
                if verbose:
                    o = done[p]
                    head = f"{o.seconds:6.2f} s {o.status:8s} {o.points:7d} pts err {o.error:.3f}"
                    print(head, p, o.message[:80])
                    sys.stdout.flush()
            except mp.TimeoutError:
                hung = p
                break
        pool.terminate()
        pool.join()
        if hung is not None:
            done[hung] = Outcome(hung, "hang", limit, f"no answer within {limit:g} s")
        todo = [p for p in todo if p not in done]
    return [done[str(f)] for f in files]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("corpus", nargs="?", default=os.environ.get("INBETWEENER_SVG_CORPUS"))
    parser.add_argument("--sample", type=int, default=300)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 2)
    parser.add_argument("--limit", type=float, default=30.0, help="seconds per file")
    parser.add_argument("--tolerance", type=float, default=1.0)
    parser.add_argument("--memory", type=int, default=4096, help="MB per worker at most")
    parser.add_argument("--verbose", action="store_true", help="one line per file")
    args = parser.parse_args(argv)
    if not args.corpus or not Path(args.corpus).is_dir():
        print("no corpus: set INBETWEENER_SVG_CORPUS to the unpacked openclipart-svg folder")
        return 2
    files = corpus_files(Path(args.corpus), args.sample)
    start = time.perf_counter()
    outcomes = run(
        files,
        workers=args.workers,
        limit=args.limit,
        tolerance=args.tolerance,
        memory=args.memory,
        verbose=args.verbose,
    )
    wall = time.perf_counter() - start
    by = {s: [o for o in outcomes if o.status == s] for s in ("ok", "refused", "crash", "hang")}
    n = len(outcomes)
    print(f"{n} files in {wall:.0f} s ({args.workers} workers, tolerance {args.tolerance:g})")
    for status, items in by.items():
        print(f"  {status:8s} {len(items):4d}  ({100 * len(items) / max(n, 1):.1f}%)")
    ok = by["ok"]
    if ok:
        secs = sorted(o.seconds for o in ok)
        print(
            f"  imported: median {secs[len(secs) // 2]:.2f} s, slowest {secs[-1]:.1f} s; "
            f"{sum(o.strokes for o in ok)} strokes, {sum(o.points for o in ok)} points; "
            f"largest achieved error {max(o.error for o in ok):.3f}"
        )
    reasons: dict[str, int] = {}
    for o in by["refused"]:
        reason = o.message.split(": ", 1)[1] if ": " in o.message else o.message
        reason = reason.split(":")[-1].strip() if reason.startswith("<") else reason
        reasons[reason[:70]] = reasons.get(reason[:70], 0) + 1
    for reason, count in sorted(reasons.items(), key=lambda kv: -kv[1])[:8]:
        print(f"  refused x{count}: {reason}")
    for o in by["crash"] + by["hang"]:
        print(f"  {o.status.upper()}: {o.path}: {o.message}")
    return 1 if by["crash"] or by["hang"] else 0


if __name__ == "__main__":
    raise SystemExit(main())
