"""What output writers do: their options, how the flags build them, and the writing.

A writer turns frames of a scene into one output: a film, an animation, one picture, a
plotter file, an animator's sheet, or a folder holding one file per frame. Its record (name,
suffixes and the format each writes, flags, label) is in :data:`inbetweener.records.WRITERS`;
its record names the functions here. Each writer is given its format (``WriteJob.format``)
and never reads the output's suffix. Every file is written under a temporary name and
renamed when complete, so an interrupted render never leaves a broken file.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, cast

import numpy as np
from numpy.typing import NDArray

from ..errors import OptionError
from ..formats.atomic import atomic_path, write_text_atomic
from ..records import FLAGS, PLOTTER_FLAGS, TOLERANCE_PX, WRITERS, Writer
from ..scene import Scene
from .pixels import FrameRenderer, RasterOptions

if TYPE_CHECKING:
    # Imported when used: one picture needs neither Lottie's writer nor the worker pools.
    from ..backends.plotter import PlotterSetup
    from .lottie import LottieOptions
    from .parallel import Picture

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
    "writer_function",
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
    tolerance_px: float = TOLERANCE_PX


@dataclass(frozen=True)
class WriteJob:
    """Everything a writer needs: the frames to write, at which rate, and with what help."""

    scene: Scene
    out: Path
    writer: str  # its name
    format: str  # what its record says it writes to ``out``
    indices: Sequence[int]
    fps: float | None
    options: Any
    workers: int
    dask: str | None
    scene_path: Path | None
    advance: Callable[[int], None]

    @property
    def rate(self) -> float:
        return self.scene.rate(self.fps)

    def pictures(self, raster: RasterOptions) -> Iterator[Picture]:
        """Each frame's pixels and the rows it drew on (see :func:`.parallel.picture_stream`)."""
        from .parallel import picture_stream, scene_source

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


def film_options(flags: Mapping[str, Any]) -> FilmOptions:
    return FilmOptions(_raster(flags), crf=flags.get("crf"))


def animation_options(flags: Mapping[str, Any]) -> AnimationOptions:
    return AnimationOptions(_raster(flags))


def image_options(flags: Mapping[str, Any]) -> ImageOptions:
    return ImageOptions(_raster(flags))


def plotter_options(flags: Mapping[str, Any]) -> PlotterOptions:
    setup = _setup(flags, needed=True)
    assert setup is not None
    return PlotterOptions(setup, layers=flags.get("plotter_layers", "frame"))


def sheet_options(flags: Mapping[str, Any]) -> SheetOptions:
    return SheetOptions(size=flags.get("size"), tolerance_px=_tolerance(flags))


def lottie_options(flags: Mapping[str, Any]) -> LottieOptions:
    from .lottie import LottieOptions

    return LottieOptions(size=flags.get("size"), tolerance_px=_tolerance(flags))


def sequence_options(flags: Mapping[str, Any]) -> SequenceOptions:
    fmt = flags.get("sequence_format", "png")
    setup = _setup(flags, needed=fmt in ("hpgl", "gcode"))
    if setup is None:
        return SequenceOptions(fmt, _raster(flags))
    return SequenceOptions(fmt, _raster(flags), setup)


def _tolerance(flags: Mapping[str, Any]) -> float:
    return float(flags.get("tolerance", TOLERANCE_PX))


def _raster(flags: Mapping[str, Any]) -> RasterOptions:
    return RasterOptions(
        size=flags.get("size"), tolerance_px=_tolerance(flags), crt=bool(flags.get("crt"))
    )


def _setup(flags: Mapping[str, Any], *, needed: bool) -> PlotterSetup | None:
    """The plotter's setup from its flags (checked), or None when it is not needed and every
    plotter flag is left as it is (the other writers never import the plotter backend)."""
    given = {k: flags.get(k, FLAGS[k].default) for k in PLOTTER_FLAGS}
    if not needed and all(v == FLAGS[k].default for k, v in given.items()):
        return None
    from ..backends.plotter import PlotterSetup

    setup = PlotterSetup(**given)
    setup.check()
    return setup


def write_film(job: WriteJob) -> None:
    from ..backends.video import VideoWriter

    opts: FilmOptions = job.options
    size = opts.raster.size or (job.scene.width, job.scene.height)
    with (
        atomic_path(job.out) as tmp,
        VideoWriter(tmp, size=size, fps=job.rate, suffix=f".{job.format}", crf=opts.crf) as video,
    ):
        for pixels, rows in job.pictures(opts.raster):
            video.write(pixels, rows=rows)
            job.advance(1)


def write_animation(job: WriteJob) -> None:
    from ..backends.animated import write_animation

    opts: AnimationOptions = job.options

    def counted() -> Iterator[NDArray[np.uint8]]:
        for px in job.pixels(opts.raster):
            yield px.copy()
            job.advance(1)

    with atomic_path(job.out) as tmp:
        write_animation(tmp, counted(), fps=job.rate, kind=job.format)


def check_film(job: WriteJob) -> None:
    from ..backends.video import check_crf

    check_crf(f".{job.format}", job.options.crf)


def check_animation(job: WriteJob) -> None:
    from ..backends.animated import check_rate

    check_rate(job.out, job.rate, kind=job.format)


def write_image(job: WriteJob) -> None:
    opts: ImageOptions = job.options
    r = FrameRenderer(job.scene, opts.raster, fps=job.fps)
    if job.format == "png":
        data = r.png(job.indices[0])
        with atomic_path(job.out) as tmp:
            tmp.write_bytes(data)
    else:
        write_text_atomic(job.out, r.svg(job.indices[0]))
    job.advance(1)


def write_plotter(job: WriteJob) -> None:
    from ..backends.plotter import gcode, hpgl, plotter_svg

    opts: PlotterOptions = job.options
    frames = job.scene.frames(job.indices, fps=job.fps)
    canvas = (job.scene.width, job.scene.height)
    if job.format == "svg":
        text = plotter_svg(frames, canvas=canvas, setup=opts.setup, layers=opts.layers)
    else:
        make = hpgl if job.format == "hpgl" else gcode
        text = make(frames, canvas=canvas, setup=opts.setup)
    write_text_atomic(job.out, text)
    job.advance(len(job.indices))


def check_sheet(job: WriteJob) -> None:
    from .sheets import check_sheet

    check_sheet(job)


def write_sheet(job: WriteJob) -> int:
    from .sheets import write_sheet

    return write_sheet(job)


def check_lottie(job: WriteJob) -> None:
    from .lottie import check_lottie

    check_lottie(job)


def write_lottie(job: WriteJob) -> int:
    from .lottie import write_lottie

    return write_lottie(job)


def check_sequence(job: WriteJob) -> None:
    from .sequence import check_sequence

    check_sequence(job)


def write_sequence(job: WriteJob) -> int:
    from .sequence import write_sequence

    return write_sequence(job)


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
        if suffix in w.picked_by:
            return w
    known = " ".join(s for w in WRITERS.values() for s in w.picked_by)
    raise OptionError(
        f"{out}: unknown output type {out.suffix!r}; expected one of {known}, or a folder "
        "for a sequence"
    )


def writer_function(ref: str) -> Callable[..., Any]:
    """A function a writer's record names (its writing, check or options' builder)."""
    from ..records import resolve

    return cast(Callable[..., Any], resolve(ref))
