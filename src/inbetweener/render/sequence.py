"""Numbered image sequences: one file per frame, resumable, safe for render farms.

A rerun writes only the frames that are missing, and redoes any frame cut short.
The folder keeps a small manifest of what made it (the scene's content, the size, the format,
the frame rate and the drawing options); a rerun with anything else refuses, naming what
differs, instead of mixing frames of two renders. Temporary files that killed renders of
this machine left behind are removed first.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import stat
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import OptionError
from ..formats.atomic import atomic_path, file_kind, remove_stale_parts, write_text_atomic
from .parallel import Finish, scene_source, write_files
from .pixels import FrameRenderer

if TYPE_CHECKING:
    from ..backends.plotter import PlotterSetup

__all__ = ["MANIFEST", "check_sequence", "sequence_name", "write_sequence"]

MANIFEST = ".inbetweener-sequence.json"
_MANIFEST_MAX = 1 << 20


def sequence_name(index: int, fmt: str) -> str:
    return f"frame_{index + 1:05d}.{fmt}"


@dataclass(frozen=True)
class SequenceFrame:
    """Writes frame files of one format into one folder (sent to worker processes)."""

    folder: str
    fmt: str
    plotter: PlotterSetup

    def __call__(self, r: FrameRenderer, index: int) -> Finish | None:
        target = Path(self.folder) / sequence_name(index, self.fmt)
        if self.fmt == "png":
            rows = r.png_rows(index)  # a copy: the renderer may draw the next frame now

            def finish() -> None:
                data = r.png_of_rows(rows)
                with atomic_path(target) as tmp:
                    tmp.write_bytes(data)

            return finish
        if self.fmt == "svg":
            write_text_atomic(target, r.svg(index))
        else:
            from ..backends.plotter import gcode, hpgl

            make = hpgl if self.fmt == "hpgl" else gcode
            canvas = (r.scene.width, r.scene.height)
            write_text_atomic(target, make([r.frame(index)], canvas=canvas, setup=self.plotter))
        return None


_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_PNG_END = b"\x00\x00\x00\x00IEND\xaeB`\x82"  # the IEND chunk every whole PNG ends with


def _png_ends(path: Path) -> tuple[int, int, bool] | None:
    """A PNG file's size from its header and whether it ends with the end chunk (what a file
    cut short lacks); None if it does not start as a PNG. Reading the two ends of the file
    only: decoding every frame of a long sequence to resume it took longer than rendering
    them all again (241 1080p frames: 4.8 s to resume, 2.2 s to render)."""
    with open(path, "rb") as f:
        head = f.read(24)
        if len(head) < 24 or head[:8] != _PNG_SIGNATURE or head[12:16] != b"IHDR":
            return None
        f.seek(0, os.SEEK_END)
        whole = f.tell() >= 24 + len(_PNG_END)
        if whole:
            f.seek(-len(_PNG_END), os.SEEK_END)
            whole = f.read() == _PNG_END
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big"), whole


def _complete(path: Path, fmt: str, size: tuple[int, int]) -> bool:
    """Whether a frame file already there is whole (a truncated one is redone). Something
    else under a frame's name (a folder, a FIFO, a picture of another size or format) is
    refused, whatever the manifest says: a sequence never mixes frames of two renders."""
    try:
        info = os.stat(path)
    except FileNotFoundError:
        return False
    except OSError as exc:
        raise OptionError(f"{path}: cannot be read ({exc.strerror})") from None
    if not stat.S_ISREG(info.st_mode):
        raise OptionError(f"{path}: is {file_kind(info.st_mode)}, not a frame; remove it")
    found: tuple[str, int, int] | None = None
    if fmt == "png":
        try:
            ends = _png_ends(path)
        except OSError as exc:
            raise OptionError(f"{path}: cannot be read ({exc.strerror})") from None
        if ends is not None:
            if (ends[0], ends[1]) == size:
                return ends[2]
            found = ("PNG", ends[0], ends[1])
    try:
        if found is not None:
            text = ""
        elif fmt == "png":  # not a PNG: what it is, for the message
            from PIL import Image

            with Image.open(path) as im:
                found = (str(im.format), *im.size)
                im.load()
        else:
            text = path.read_text(encoding="utf-8")
    except (OSError, ValueError, SyntaxError):
        if found is None or found == ("PNG", *size):
            return False  # a frame of this render, cut short: redone
        text = ""
    if fmt == "svg":
        m = _SVG_SIZE.search(text[:1000])
        if m is not None:
            found = ("SVG", int(m[1]), int(m[2]))
    if found is not None and found != (fmt.upper(), *size):
        raise OptionError(
            f"{path}: is a {found[1]}x{found[2]} {found[0]} picture; this render's frames are "
            f"{size[0]}x{size[1]} {fmt.upper()} (a sequence never mixes two renders): render "
            "into a new folder, or remove it"
        )
    if fmt == "png":
        return True
    if fmt == "svg":
        return text.rstrip().endswith("</svg>")
    if fmt == "hpgl":
        return text.rstrip().endswith("SP0;")
    return text.rstrip().endswith("M2")


_SVG_SIZE = re.compile(r'<svg\b[^>]*?\bwidth="(\d+)"[^>]*?\bheight="(\d+)"')


def _manifest(job: Any) -> dict[str, Any]:
    opts = job.options
    doc = json.dumps(job.scene.document, sort_keys=True, separators=(",", ":"))
    raster = opts.raster
    return {
        "format": opts.format,
        "scene": hashlib.sha256(doc.encode()).hexdigest(),
        "size": list(raster.size or (job.scene.width, job.scene.height)),
        "fps": job.rate,
        "tolerance_px": raster.tolerance_px,
        "crt": raster.crt,
        "plotter": asdict(opts.plotter) if opts.format in ("hpgl", "gcode") else None,
    }


def _check_manifest(folder: Path, wanted: dict[str, Any], *, write: bool = True) -> None:
    """Refuse a folder of frames of another render (and record this one's, if ``write``)."""
    path = folder / MANIFEST
    if path.exists() and not path.is_file():
        raise OptionError(
            f"{path}: is {file_kind(path.stat().st_mode)} (never read as a manifest); remove it "
            "to render here"
        )
    if path.is_file() and path.stat().st_size > _MANIFEST_MAX:
        raise OptionError(
            f"{path}: is {path.stat().st_size:,} bytes; a manifest is a few hundred (never read "
            "whole above 1 MB): remove it to render here"
        )
    try:
        found = json.loads(path.read_text(encoding="utf-8"))
    except (FileNotFoundError, NotADirectoryError):
        if write:
            write_text_atomic(path, json.dumps(wanted, indent=1) + "\n")
        return
    except (OSError, ValueError):
        found = None
    if not isinstance(found, dict):
        raise OptionError(
            f"{folder}: its {MANIFEST} is unreadable; delete it (and the frames it describes) "
            "to render here again"
        )
    differ = [k for k in wanted if found.get(k) != wanted[k]]
    if differ:
        what = differ[0]
        said = (
            "the scene has changed"
            if what == "scene"
            else (f"{what} was {found.get(what)!r}, now {wanted[what]!r}")
        )
        raise OptionError(
            f"{folder}: holds frames of another render ({said}); render into a new folder, or "
            "empty this one first"
        )


def check_sequence(job: Any) -> None:
    """Refuse, before any work, a folder that holds frames of another render."""
    if job.out.is_dir():
        _check_manifest(job.out, _manifest(job), write=False)


def write_sequence(job: Any) -> int:
    """Write the missing frames; returns how many were already there."""
    opts = job.options
    out: Path = job.out
    if out.exists() and not out.is_dir():
        raise OptionError(f"{out}: exists and is not a folder (a sequence is written to a folder)")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OptionError(f"{out}: cannot make the folder ({exc.strerror})") from None
    if not os.access(out, os.W_OK):
        raise OptionError(f"{out}: cannot write in this folder")
    remove_stale_parts(out)
    wanted = _manifest(job)
    _check_manifest(out, wanted, write=False)
    fmt = opts.format
    size = tuple(opts.raster.size or (job.scene.width, job.scene.height))
    todo = [j for j in job.indices if not _complete(out / sequence_name(j, fmt), fmt, size)]
    _check_manifest(out, wanted)  # the frames there are this render's: it is recorded
    job.advance(len(job.indices) - len(todo))
    write = SequenceFrame(str(out.resolve()), fmt, opts.plotter)
    write_files(
        job.scene,
        scene_source(job.scene, job.scene_path),
        opts.raster,
        todo,
        write,
        job.advance,
        fps=job.fps,
        workers=job.workers,
        dask=job.dask,
    )
    return len(job.indices) - len(todo)
