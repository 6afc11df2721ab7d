"""Rendering a scene's frames to files: the writer is picked from the output's name.

Rendering a frame range is a pure function of the scene, the range and the frame rate, so
frames can be drawn by several processes (``workers``) or on a Dask cluster, and a render
farm can render one range per job. Every file is written under a temporary name and
renamed when complete: an interrupted render never leaves a broken file under the final
name, and a rerun of a sequence writes only the frames still missing.
"""

from __future__ import annotations

import dataclasses
import os
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, cast

from ..errors import OptionError, OutputError
from ..formats.atomic import check_writable, remove_stale_parts
from ..limits import (
    H264_MAX_MACROBLOCKS,
    MAX_ANIMATION_BYTES,
    MAX_FRAME_PIXELS,
    MAX_SIDE,
    VP9_MAX_PIXELS,
    describe_bytes,
)
from ..records import MAX_FPS, check_fps
from ..scene import Scene
from .pixels import FrameRenderer, RasterOptions, encode_png
from .writers import (
    WRITERS,
    AnimationOptions,
    FilmOptions,
    ImageOptions,
    PlotterOptions,
    SequenceOptions,
    SheetOptions,
    WriteJob,
    Writer,
    writer_for,
    writer_function,
)

__all__ = [
    "MAX_FPS",
    "WRITERS",
    "AnimationOptions",
    "FilmOptions",
    "FrameRenderer",
    "ImageOptions",
    "PlotterOptions",
    "RasterOptions",
    "RenderSummary",
    "SequenceOptions",
    "SheetOptions",
    "Writer",
    "encode_png",
    "render",
    "writer_for",
    "writer_function",
]

Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class RenderSummary:
    writer: str
    output: str
    frames: int  # selected
    skipped: int = 0  # of those, already there (a resumed sequence)

    @property
    def written(self) -> int:
        return self.frames - self.skipped


def _check_output(out: Path, writer: Writer, scene: Scene, scene_path: Path | None) -> None:
    """Refuse an output that would overwrite the scene, or cannot be written at all."""
    if scene_path is not None:
        try:
            same = out.exists() and os.path.samefile(out, scene_path)
        except OSError:
            same = False
        if same or out.resolve() == scene_path.resolve():
            raise OptionError(f"{out}: is the scene itself; choose another output")
    if writer.holds == "folder":
        if out.exists() and not out.is_dir():
            raise OptionError(
                f"{out}: exists and is not a folder (a sequence is written to a folder)"
            )
        existing = out
        while not existing.exists() and existing != existing.parent:
            existing = existing.parent
        if not existing.is_dir():
            raise OptionError(f"{out}: cannot make the folder; {existing} is not a folder")
        check_writable(out, existing)
        return
    if out.is_dir():
        raise OptionError(f"{out}: is a folder; a {writer.name} output is a file")
    if str(out).endswith(("/", "\\")):
        raise OptionError(f"{out}: names a folder; a {writer.name} output is a file")
    folder = out.parent
    if not folder.is_dir():
        raise OptionError(f"{out}: the folder {folder} does not exist")
    if out.exists() and not out.is_file():
        raise OptionError(f"{out}: exists and is not a regular file")
    check_writable(out)  # a read-only folder or file system, a folder that takes no files


def _nothing(n: int) -> None:
    return None


def _format(out: Path, w: Writer) -> str:
    """What ``w`` writes to ``out``: its record's format for the suffix, fixed once here."""
    try:
        return w.format_of(out.suffix)
    except OptionError as exc:
        raise OptionError(f"{out}: {exc}") from None


def _check_cost(out: Path, w: Writer, opts: Any, scene: Scene, count: int) -> None:
    """Refuse, before any work, pixels that would not fit: a raster frame above 8192x8192,
    a film above its codec's largest frame, an animation whose frames (all kept until it is
    written) would not fit in memory. The message says what it would take."""
    raster = getattr(opts, "raster", None)
    if not isinstance(raster, RasterOptions):
        return
    if isinstance(opts, (ImageOptions, SequenceOptions)) and (
        w.name == "svg" or getattr(opts, "format", "png") != "png"
    ):
        return  # vector or plotter files: no pixels
    width, height = raster.size or (scene.width, scene.height)
    pixels = width * height
    given = "--size" if raster.size else "the canvas"
    if pixels > MAX_FRAME_PIXELS:
        raise OptionError(
            f"{out}: {given} {width}x{height} needs {describe_bytes(4 * pixels)} of memory a "
            f"frame (RGBA), several times over; a raster frame is at most "
            f"{MAX_SIDE}x{MAX_SIDE} ({describe_bytes(4 * MAX_FRAME_PIXELS)}): choose a smaller "
            "--size, or .svg"
        )
    if w.name == "mp4":
        blocks = -(-width // 16) * -(-height // 16)
        if blocks > H264_MAX_MACROBLOCKS:
            raise OptionError(
                f"{out}: {given} {width}x{height} is {blocks:,} macroblocks a frame; H.264 "
                f"allows at most {H264_MAX_MACROBLOCKS:,} (level 6.2, e.g. 8192x4352): choose a "
                "smaller --size, or a PNG sequence"
            )
    if w.name == "webm" and pixels > VP9_MAX_PIXELS:
        raise OptionError(
            f"{out}: {given} {width}x{height} would need about {describe_bytes(100 * pixels)} "
            f"of memory in the VP9 encoder; a WebM film is at most {VP9_MAX_PIXELS:,} pixels "
            "(4096x4096): choose a smaller --size, .mp4 or a PNG sequence"
        )
    if isinstance(opts, AnimationOptions):
        kept = count * pixels * (1 if w.name == "gif" else 3)
        if kept > MAX_ANIMATION_BYTES:
            raise OptionError(
                f"{out}: a .{w.name} keeps every frame until it is written: {count:,} frames "
                f"of {width}x{height} need {describe_bytes(kept)}; at most "
                f"{describe_bytes(MAX_ANIMATION_BYTES)}: choose fewer frames (--frames), a "
                "smaller --size, or a film"
            )


def render(
    scene: Scene,
    out: str | os.PathLike[str],
    *,
    writer: str | None = None,
    options: Any = None,
    frames: Sequence[int] | None = None,
    fps: float | None = None,
    workers: int = 1,
    dask: str | None = None,
    scene_path: str | os.PathLike[str] | None = None,
    progress: Progress | None = None,
) -> RenderSummary:
    """Render ``scene`` to ``out`` with the writer its name (or ``writer``) asks for.

    ``options`` are the writer's own (e.g. :class:`FilmOptions`); ``frames`` are 0-based
    indices at ``fps`` (default: the scene's; another rate resamples time and keeps every
    duration); ``workers`` processes or a ``dask`` cluster ("local" or an address) draw
    the frames. ``progress(done, total)`` is called as frames are written.
    """
    out = Path(out)
    path = Path(scene_path) if scene_path is not None else None
    w = writer_for(out, writer)
    fmt = _format(out, w)
    kind = cast(type, writer_function(w.options))
    opts = kind() if options is None else options
    if not isinstance(opts, kind):
        raise OptionError(
            f"options: the {w.name} writer takes {kind.__name__}, not {type(opts).__name__}"
        )
    check_fps(fps)
    if not 1 <= workers <= 256:
        raise OptionError(f"workers: expected 1 to 256 processes, got {workers}")
    if dask is not None:
        from .cluster import check_dask_address

        dask = check_dask_address(dask)  # in seconds, before any work
    count = scene.frame_count_at(fps)
    indices: Sequence[int] = range(count) if frames is None else list(frames)
    if not indices:
        raise OptionError("frames: the selection holds no frame")
    bad = [] if isinstance(indices, range) else [j for j in indices if not 0 <= j < count]
    if bad:
        raise OptionError(f"frames: frame {bad[0] + 1} does not exist; the scene has {count}")
    if w.holds == "one frame" and len(indices) != 1:
        raise OptionError(
            f"{out}: a .{w.name} file holds one frame and {len(indices)} are selected; select "
            "one frame, or render to a folder for a sequence"
        )
    _check_cost(out, w, opts, scene, len(indices))
    _check_output(out, w, scene, path)
    total = len(indices)
    job = WriteJob(scene, out, w.name, fmt, indices, fps, opts, workers, dask, path, _nothing)
    if w.check is not None:
        writer_function(w.check)(job)  # the writer's own refusals, before any work
    tick = progress or (lambda done, total: None)
    done = 0

    def advance(n: int) -> None:
        nonlocal done
        done += n
        tick(done, total)

    if w.holds != "folder":
        remove_stale_parts(out.parent, name=out.name)  # what a killed render of it left
        tick(0, total)  # checked: the work starts (a sequence ticks once it has checked its folder)
    try:
        skipped = writer_function(w.write)(dataclasses.replace(job, advance=advance)) or 0
    except Exception as exc:
        # Only worker pools import concurrent.futures.process (and multiprocessing): a
        # render of one frame never does.
        pool = sys.modules.get("concurrent.futures.process")
        if pool is None or not isinstance(exc, pool.BrokenProcessPool):
            raise
        kept = (
            "the frames already written are kept"
            if w.holds == "folder"
            else ("nothing was written under its name")
        )
        raise OutputError(
            f"{out}: a worker process ended before its frames were done (killed by a signal, "
            f"perhaps for lack of memory); {kept}: render again"
        ) from None
    return RenderSummary(w.name, str(out), total, skipped)
