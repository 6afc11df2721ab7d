"""Output writers, registered by name and file suffix, each with its own small options.

A writer turns frames of a scene into one output: a film, an animation, one picture, a
plotter file, an animator's sheet, or a folder holding one file per frame. Adding a format
is one function and one entry in :data:`WRITERS`. Every file is written under a temporary
name and renamed when complete, so an interrupted render never leaves a broken file.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import NDArray

from ..errors import OptionError
from ..formats.atomic import atomic_path, write_text_atomic
from ..scene import Scene
from .lottie import LottieOptions
from .parallel import Picture, picture_stream, scene_source
from .pixels import FrameRenderer, RasterOptions

if TYPE_CHECKING:
    from ..backends.plotter import PlotterSetup

__all__ = [
    "WRITERS",
    "AnimationOptions",
    "FilmOptions",
    "ImageOptions",
    "PlotterOptions",
    "SequenceOptions",
    "SheetOptions",
    "WriteJob",
    "Writer",
    "writer_for",
]


def _plotter_setup() -> PlotterSetup:
    # Imported when asked for: the plotter backend is not needed to start other writers.
    from ..backends.plotter import PlotterSetup

    return PlotterSetup()


@dataclass(frozen=True)
class FilmOptions:
    """MP4 (H.264) or WebM (VP9): pixels, and the encoder's constant quality (lower is
    better and larger; None: the default tuned for line art, see backends/video.py)."""

    raster: RasterOptions = field(default_factory=RasterOptions)
    crf: int | None = None


@dataclass(frozen=True)
class AnimationOptions:
    """GIF, APNG or WebP animations: pixels."""

    raster: RasterOptions = field(default_factory=RasterOptions)


@dataclass(frozen=True)
class ImageOptions:
    """One frame as a PNG or SVG picture."""

    raster: RasterOptions = field(default_factory=RasterOptions)


@dataclass(frozen=True)
class PlotterOptions:
    """HPGL, G-code or plotter SVG: the paper and device, and (plotter SVG) one layer per
    frame or per pen colour."""

    setup: PlotterSetup = field(default_factory=_plotter_setup)
    layers: Literal["frame", "pen"] = "frame"


@dataclass(frozen=True)
class SequenceOptions:
    """A folder of numbered files, one per frame (PNG, SVG, HPGL or G-code); resumable."""

    format: Literal["png", "svg", "hpgl", "gcode"] = "png"
    raster: RasterOptions = field(default_factory=RasterOptions)
    plotter: PlotterSetup = field(default_factory=_plotter_setup)


@dataclass(frozen=True)
class SheetOptions:
    """An animator's sheet (.png or .svg): ``size`` is the onion skin's (a contact sheet
    is laid out from the frame count)."""

    size: tuple[int, int] | None = None
    tolerance_px: float = 0.3


@dataclass(frozen=True)
class WriteJob:
    """Everything a writer needs: the frames to write, at which rate, and with what help."""

    scene: Scene
    out: Path
    indices: Sequence[int]
    fps: float | None
    options: Any
    workers: int
    dask: str | None
    scene_path: Path | None
    advance: Callable[[int], None]

    @property
    def rate(self) -> float:
        return self.fps or self.scene.fps

    def pictures(self, raster: RasterOptions) -> Iterator[Picture]:
        """Each frame's pixels and the rows it drew on (see :func:`.parallel.picture_stream`)."""
        return picture_stream(
            self.scene,
            scene_source(self.scene, self.scene_path),
            raster,
            self.indices,
            fps=self.fps,
            workers=self.workers,
            dask=self.dask,
        )

    def pixels(self, raster: RasterOptions) -> Iterator[NDArray[np.uint8]]:
        return (pixels for pixels, _ in self.pictures(raster))


@dataclass(frozen=True)
class Writer:
    """A registered output: its name, the suffixes that pick it, its options' type, and
    whether it writes one file, one file of one frame, or a folder."""

    name: str
    suffixes: tuple[str, ...]
    options: type
    write: Callable[[WriteJob], int | None]
    holds: Literal["frames", "one frame", "folder"] = "frames"
    description: str = ""
    check: Callable[[WriteJob], None] | None = None  # refusals made before any work


def _film(job: WriteJob) -> None:
    from ..backends.video import VideoWriter

    opts: FilmOptions = job.options
    size = opts.raster.size or (job.scene.width, job.scene.height)
    with atomic_path(job.out) as tmp:
        kind = ".webm" if job.out.suffix.lower() == ".webm" else ".mp4"
        with VideoWriter(tmp, size=size, fps=job.rate, suffix=kind, crf=opts.crf) as video:
            for pixels, rows in job.pictures(opts.raster):
                video.write(pixels, rows=rows)
                job.advance(1)


def _animation(job: WriteJob) -> None:
    from ..backends.animated import write_animation

    opts: AnimationOptions = job.options

    def counted() -> Iterator[NDArray[np.uint8]]:
        for px in job.pixels(opts.raster):
            yield px.copy()
            job.advance(1)

    kind = job.out.suffix.lower().lstrip(".")
    with atomic_path(job.out) as tmp:
        write_animation(tmp, counted(), fps=job.rate, kind=kind)


def _check_animation(job: WriteJob) -> None:
    from ..backends.animated import check_rate

    check_rate(job.out, job.rate, kind=job.out.suffix.lower().lstrip("."))


def _png(job: WriteJob) -> None:
    opts: ImageOptions = job.options
    r = FrameRenderer(job.scene, opts.raster, fps=job.fps)
    data = r.png(job.indices[0])
    with atomic_path(job.out) as tmp:
        tmp.write_bytes(data)
    job.advance(1)


def _svg(job: WriteJob) -> None:
    opts: ImageOptions = job.options
    r = FrameRenderer(job.scene, opts.raster, fps=job.fps)
    write_text_atomic(job.out, r.svg(job.indices[0]))
    job.advance(1)


def _plotter(language: str) -> Callable[[WriteJob], None]:
    def write(job: WriteJob) -> None:
        from ..backends.plotter import gcode, hpgl, plotter_svg

        opts: PlotterOptions = job.options
        frames = job.scene.frames(job.indices, fps=job.fps)
        canvas = (job.scene.width, job.scene.height)
        if language == "svg":
            text = plotter_svg(frames, canvas=canvas, setup=opts.setup, layers=opts.layers)
        else:
            make = hpgl if language == "hpgl" else gcode
            text = make(frames, canvas=canvas, setup=opts.setup)
        write_text_atomic(job.out, text)
        job.advance(len(job.indices))

    return write


def _check_sheet(which: str) -> Callable[[WriteJob], None]:
    def check(job: WriteJob) -> None:
        from .sheets import check_sheet

        check_sheet(job, which)

    return check


def _check_lottie(job: WriteJob) -> None:
    from .lottie import check_lottie

    check_lottie(job)


def _check_sequence(job: WriteJob) -> None:
    from .sequence import check_sequence

    check_sequence(job)


def _sheet(which: str) -> Callable[[WriteJob], None]:
    def write(job: WriteJob) -> None:
        from .sheets import write_sheet

        write_sheet(job, which)

    return write


def _lottie(job: WriteJob) -> int:
    from .lottie import write_lottie

    return write_lottie(job)


def _sequence(job: WriteJob) -> int:
    from .sequence import write_sequence

    return write_sequence(job)


WRITERS: dict[str, Writer] = {
    w.name: w
    for w in (
        Writer("mp4", (".mp4",), FilmOptions, _film, description="film, H.264"),
        Writer("webm", (".webm",), FilmOptions, _film, description="film, VP9"),
        Writer(
            "gif",
            (".gif",),
            AnimationOptions,
            _animation,
            description="animated GIF",
            check=_check_animation,
        ),
        Writer(
            "apng",
            (".apng",),
            AnimationOptions,
            _animation,
            description="animated PNG",
            check=_check_animation,
        ),
        Writer(
            "webp",
            (".webp",),
            AnimationOptions,
            _animation,
            description="animated WebP",
            check=_check_animation,
        ),
        Writer("png", (".png",), ImageOptions, _png, "one frame", "one frame, pixels"),
        Writer("svg", (".svg",), ImageOptions, _svg, "one frame", "one frame, vector"),
        Writer("hpgl", (".hpgl", ".plt"), PlotterOptions, _plotter("hpgl"), description="HPGL"),
        Writer("gcode", (".gcode", ".nc"), PlotterOptions, _plotter("gcode"), description="G-code"),
        Writer("plotter-svg", (), PlotterOptions, _plotter("svg"), description="plotter SVG, mm"),
        Writer(
            "contact",
            (),
            SheetOptions,
            _sheet("contact"),
            description="contact sheet",
            check=_check_sheet("contact"),
        ),
        Writer(
            "onion",
            (),
            SheetOptions,
            _sheet("onion"),
            description="onion-skin sheet",
            check=_check_sheet("onion"),
        ),
        Writer(
            "lottie",
            (".lottie",),
            LottieOptions,
            _lottie,
            description="Lottie animation",
            check=_check_lottie,
        ),
        Writer(
            "sequence",
            (),
            SequenceOptions,
            _sequence,
            "folder",
            "one file per frame",
            check=_check_sequence,
        ),
    )
}


def writer_for(out: Path, name: str | None = None) -> Writer:
    """The writer that ``name`` or, without it, ``out``'s suffix asks for (a folder, or a
    name without suffix, is a sequence)."""
    if name is not None:
        if name not in WRITERS:
            raise OptionError(f"writer: unknown {name!r}; expected one of {', '.join(WRITERS)}")
        return WRITERS[name]
    if out.is_dir() or str(out).endswith(("/", "\\")) or not out.suffix:
        return WRITERS["sequence"]
    suffix = out.suffix.lower()
    for w in WRITERS.values():
        if suffix in w.suffixes:
            return w
    known = " ".join(s for w in WRITERS.values() for s in w.suffixes)
    raise OptionError(
        f"{out}: unknown output type {out.suffix!r}; expected one of {known}, or a folder "
        "for a sequence"
    )
