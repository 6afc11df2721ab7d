"""How closely an imported SVG draws like the file: our import rendered by our PNG backend
against rsvg-convert (librsvg), on a held-out sample of real clip art.

The corpus is Debian's ``openclipart-svg`` package (see ``benchmarks/svg_corpus.py``)::

    apt-get install -y librsvg2-bin
    apt-get download openclipart-svg
    dpkg-deb -x openclipart-svg_*.deb "$INBETWEENER_SVG_CORPUS"
    PYTHONPATH=src python3 benchmarks/bench_svg_fidelity.py --sample 150

The sample is held out: ``--seed`` draws it at random from the corpus's files less the ones
``tests/test_svg_corpus.py`` and ``benchmarks/svg_corpus.py`` import (every k-th file for
their samples of 150 and 300), so nothing was tuned on it.

Per file: rsvg-convert draws it at its own size (zoomed down so the larger side is at most
``--size`` pixels), on transparent; we import it (tolerance ``--tolerance``) and draw the
import's layers with :class:`inbetweener.backends.raster.RasterCanvas` at the same size and
with rsvg's mapping (the same zoom from the top left corner: rsvg rounds its size up and
does not centre), on the import's background colour if it found one. Both are put on white.
The ink of a picture is its pixels that differ from white by more than ``--threshold`` (of
255, default 8: antialiasing and rounding aside, any difference) in a channel; each ink mask
is dilated by a disc of 2 pixels and the score is the IoU (intersection over union) of the
two dilated masks, 1.0 when neither has ink. A file we refuse scores 0 (1 when it draws
nothing, we say so, and rsvg draws nothing either). The same figures
with ink at more than 32 off white are printed too: there faint ink (hairlines, the pale
end of a gradient, which we paint in its mean colour) falls either side of the threshold.

``--worst N`` writes side-by-side pictures (rsvg left, ours right, the masks' difference
below) of the N worst files to ``--pictures``.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from svg_corpus import corpus_files

__all__ = ["Score", "held_out", "ink", "ink_iou", "score_file"]

WHITE = (1.0, 1.0, 1.0, 1.0)
# The second, stricter ink threshold reported beside --threshold: faint ink (hairlines, the
# pale end of a gradient) then counts as paper, and whether it does differs between renderers.
STRICT = 32


@dataclass(frozen=True)
class Score:
    path: str
    # "ok", "refused" (FormatError), "empty" (refused as drawing nothing, and rsvg draws
    # nothing either: scored 1), "rsvg" (rsvg-convert failed: not scored), "crash", "hang"
    status: str
    iou: float
    size: tuple[int, int] = (0, 0)
    seconds: float = 0.0
    message: str = ""
    warnings: str = ""
    strict: float = 0.0  # the IoU with ink at STRICT off white


def held_out(root: Path, sample: int, seed: int) -> list[Path]:
    """``sample`` files drawn by ``seed`` from those the corpus tests and benchmark never
    import."""
    files = sorted(p for p in root.rglob("*") if p.suffix.lower() in (".svg", ".svgz"))
    used = set(corpus_files(root, 150)) | set(corpus_files(root, 300))
    rest = [f for f in files if f not in used]
    return sorted(random.Random(seed).sample(rest, min(sample, len(rest))))


def ink(rgba: np.ndarray[Any, Any], threshold: int) -> np.ndarray[Any, Any]:
    """Pixels of an RGBA picture that, put on white, differ from white by more than
    ``threshold`` in a channel."""
    rgb = rgba[..., :3].astype(np.float64)
    a = rgba[..., 3:4].astype(np.float64) / 255.0
    on_white = rgb * a + 255.0 * (1.0 - a)  # rsvg's PNG is not premultiplied
    out: np.ndarray[Any, Any] = (255.0 - on_white).max(axis=2) > threshold
    return out


def _disc(radius: int) -> np.ndarray[Any, Any]:
    y, x = np.mgrid[-radius : radius + 1, -radius : radius + 1]
    out: np.ndarray[Any, Any] = x * x + y * y <= radius * radius
    return out


def ink_iou(a: np.ndarray[Any, Any], b: np.ndarray[Any, Any], *, dilate: int = 2) -> float:
    """IoU of two ink masks, each dilated by a disc of ``dilate`` pixels."""
    from scipy.ndimage import binary_dilation

    if dilate > 0:
        a = binary_dilation(a, structure=_disc(dilate))
        b = binary_dilation(b, structure=_disc(dilate))
    union = int(np.count_nonzero(a | b))
    return 1.0 if union == 0 else int(np.count_nonzero(a & b)) / union


def _rsvg(path: str, out: str, size: int) -> tuple[np.ndarray[Any, Any], float]:
    """rsvg-convert's picture (zoomed so its larger side is at most ``size``) and the zoom."""
    from PIL import Image

    def draw(*zoom: str) -> np.ndarray[Any, Any]:
        data = subprocess.run(
            ["rsvg-convert", "-f", "png", *zoom, path], capture_output=True, timeout=60, check=True
        ).stdout
        Path(out).write_bytes(data)
        with Image.open(out) as im:
            return np.asarray(im.convert("RGBA")).copy()

    pixels = draw()
    h, w = pixels.shape[:2]
    if max(w, h) <= size:
        return pixels, 1.0
    zoom = float(f"{size / max(w, h):.6f}")
    return draw("-z", f"{zoom:.6f}"), zoom


def _ours(
    path: str, size: tuple[int, int], zoom: float, tolerance: float
) -> tuple[np.ndarray[Any, Any], str]:
    """Our import drawn as rsvg draws the file: ``zoom`` pixels a canvas unit from the top
    left corner (rsvg rounds its picture's size up, and does not centre the drawing)."""
    from inbetweener import import_svg
    from inbetweener.backends.raster import RasterCanvas
    from inbetweener.frame import Frame

    imp = import_svg(path, tolerance=tolerance)
    scene = (size[0] / zoom, size[1] / zoom)
    canvas = RasterCanvas(scene, size, background=imp.background or WHITE)
    return canvas.render(Frame(0, imp.layers())).copy(), " ".join(imp.warnings)


def render_pair(
    path: str, *, size: int, tolerance: float
) -> tuple[np.ndarray[Any, Any], np.ndarray[Any, Any], str]:
    """rsvg-convert's picture and ours, at rsvg's size."""
    with tempfile.TemporaryDirectory() as tmp:
        theirs, zoom = _rsvg(path, os.path.join(tmp, "rsvg.png"), size)
    h, w = theirs.shape[:2]
    ours, warnings = _ours(path, (w, h), zoom, tolerance)
    return theirs, ours, warnings


def score_file(path: str, size: int, tolerance: float, threshold: int) -> Score:
    from inbetweener import FormatError

    start = time.perf_counter()
    try:
        with tempfile.TemporaryDirectory() as tmp:
            theirs, zoom = _rsvg(path, os.path.join(tmp, "rsvg.png"), size)
    except (subprocess.SubprocessError, OSError) as exc:
        return Score(path, "rsvg", float("nan"), message=type(exc).__name__)
    h, w = theirs.shape[:2]
    try:
        ours, warnings = _ours(path, (w, h), zoom, tolerance)
    except FormatError as exc:
        seconds = time.perf_counter() - start
        if "nothing to import" in str(exc) and not ink(theirs, threshold).any():
            return Score(path, "empty", 1.0, (w, h), seconds, str(exc)[:200], strict=1.0)
        return Score(path, "refused", 0.0, (w, h), seconds, str(exc)[:200])
    except Exception as exc:  # a crash: counted, and scored 0
        return Score(path, "crash", 0.0, (w, h), time.perf_counter() - start, repr(exc)[:200])
    iou = ink_iou(ink(theirs, threshold), ink(ours, threshold))
    strict = ink_iou(ink(theirs, STRICT), ink(ours, STRICT))
    seconds = time.perf_counter() - start
    return Score(path, "ok", iou, (w, h), seconds, warnings=warnings, strict=strict)


def run(files: list[Path], *, workers: int, limit: float, **options: Any) -> list[Score]:
    """Score every file in a pool; one that overruns ``limit`` seconds is a hang (scored 0)."""
    ctx = mp.get_context("fork")
    todo = [str(f) for f in files]
    done: dict[str, Score] = {}
    args = (options["size"], options["tolerance"], options["threshold"])
    while todo:
        pool = ctx.Pool(workers)
        pending = {p: pool.apply_async(score_file, (p, *args)) for p in todo}
        started = time.monotonic()
        hung: str | None = None
        for k, (p, result) in enumerate(pending.items()):
            wait = limit * (1 + k // workers) - (time.monotonic() - started)
            try:
                done[p] = result.get(timeout=max(wait, 1.0))
            except mp.TimeoutError:
                hung = p
                break
        pool.terminate()
        pool.join()
        if hung is not None:
            done[hung] = Score(hung, "hang", 0.0, message=f"no answer within {limit:g} s")
        todo = [p for p in todo if p not in done]
    return [done[str(f)] for f in files]


def picture(path: str, out: Path, *, size: int, tolerance: float, threshold: int) -> None:
    """rsvg's picture and ours side by side on white, and below them the ink masks: grey
    both, red rsvg only, blue ours only."""
    from PIL import Image

    theirs, ours, _ = render_pair(path, size=size, tolerance=tolerance)

    def on_white(rgba: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
        a = rgba[..., 3:4].astype(np.float64) / 255.0
        return (rgba[..., :3] * a + 255.0 * (1 - a)).astype(np.uint8)

    a, b = ink(theirs, threshold), ink(ours, threshold)
    diff = np.full(theirs.shape[:2] + (3,), 255, dtype=np.uint8)
    diff[a & b] = (160, 160, 160)
    diff[a & ~b] = (255, 0, 0)
    diff[b & ~a] = (0, 0, 255)
    top = np.concatenate([on_white(theirs), on_white(ours)], axis=1)
    bottom = np.concatenate([diff, np.full_like(diff, 255)], axis=1)
    Image.fromarray(np.concatenate([top, bottom], axis=0)).save(out)


def _quantile(values: list[float], q: float) -> float:
    return float(np.quantile(np.array(values), q)) if values else float("nan")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("corpus", nargs="?", default=os.environ.get("INBETWEENER_SVG_CORPUS"))
    parser.add_argument("--sample", type=int, default=150)
    parser.add_argument("--seed", type=int, default=19)
    parser.add_argument("--size", type=int, default=512, help="largest side in pixels")
    parser.add_argument("--tolerance", type=float, default=0.5)
    parser.add_argument("--threshold", type=int, default=8, help="ink: off white by this")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 2)
    parser.add_argument("--limit", type=float, default=60.0, help="seconds per file")
    parser.add_argument("--worst", type=int, default=0, help="pictures of the N worst files")
    parser.add_argument("--pictures", type=Path, default=Path("/tmp/svg_fidelity"))
    parser.add_argument("--verbose", action="store_true", help="one line per file")
    args = parser.parse_args(argv)
    if not args.corpus or not Path(args.corpus).is_dir():
        print("no corpus: set INBETWEENER_SVG_CORPUS to the unpacked openclipart-svg folder")
        return 2
    if shutil.which("rsvg-convert") is None:
        print("no rsvg-convert: apt-get install -y librsvg2-bin")
        return 2
    files = held_out(Path(args.corpus), args.sample, args.seed)
    start = time.perf_counter()
    options = {"size": args.size, "tolerance": args.tolerance, "threshold": args.threshold}
    scores = run(files, workers=args.workers, limit=args.limit, **options)
    wall = time.perf_counter() - start
    scored = [s for s in scores if s.status != "rsvg"]
    ok = [s.iou for s in scored if s.status == "ok"]
    every = [s.iou for s in scored]
    if args.verbose:
        for s in sorted(scored, key=lambda s: s.iou):
            head = f"{s.iou:.4f} {s.strict:.4f} {s.status:8s}"
            print(head, s.path, s.message[:60], s.warnings[-160:])
    print(
        f"{len(files)} files (seed {args.seed}) in {wall:.0f} s, {args.workers} workers, "
        f"{args.size} px, tolerance {args.tolerance:g}, ink threshold {args.threshold}"
    )
    kinds = ("ok", "empty", "refused", "crash", "hang")
    counts = {k: sum(s.status == k for s in scores) for k in kinds}
    counts["rsvg failed (not scored)"] = sum(s.status == "rsvg" for s in scores)
    print("  " + ", ".join(f"{k} {v}" for k, v in counts.items()))
    strict_ok = [s.strict for s in scored if s.status == "ok"]
    rows = (
        (f"imported, ink off white by > {args.threshold}", ok),
        (f"all scored (refused = 0), ink > {args.threshold}", every),
        (f"imported, ink off white by > {STRICT}", strict_ok),
    )
    for name, values in rows:
        print(
            f"  {name}: median {_quantile(values, 0.5):.4f}, "
            f"10th percentile {_quantile(values, 0.1):.4f}, "
            f"mean {float(np.mean(values)) if values else float('nan'):.4f}, "
            f"under 0.95: {sum(v < 0.95 for v in values)}"
        )
    if args.worst:
        args.pictures.mkdir(parents=True, exist_ok=True)
        for s in sorted(scored, key=lambda s: s.iou)[: args.worst]:
            out = args.pictures / f"{s.iou:.3f}_{Path(s.path).stem}.png"
            try:
                picture(s.path, out, **options)
                print(f"  {s.iou:.3f} {s.path} -> {out}")
            except Exception as exc:  # a refused file has no picture of ours
                print(f"  {s.iou:.3f} {s.path}: {type(exc).__name__}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
