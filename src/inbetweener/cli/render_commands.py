"""``render`` and ``demo``: scenes to films, images, sheets and plotter files."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from .types import FPS, FRAMES, PAPER, SIZE, FrameRange, frame_indices, tolerance_type

__all__ = ["COMMANDS"]


class _Silent:
    """What --quiet shows: nothing (and rich is not even imported)."""

    def start(self) -> None:
        return None

    def stop(self) -> None:
        return None

    def add_task(self, description: str, total: float | None = None) -> int:
        return 0

    def update(self, task: int, **fields: Any) -> None:
        return None


def progress_bar(quiet: bool, label: str) -> Any:
    """A rich progress bar on standard error, with frames/s and time left (or nothing with
    --quiet). Standard output is kept for data."""
    if quiet:
        return _Silent()
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        ProgressColumn,
        Task,
        TextColumn,
        TimeRemainingColumn,
    )
    from rich.text import Text

    class Rate(ProgressColumn):
        def render(self, task: Task) -> Text:
            speed = task.finished_speed or task.speed
            return Text(f"{speed:5.1f} frames/s" if speed else "  …  frames/s", style="cyan")

    return Progress(
        TextColumn(f"[bold]{label}"),
        BarColumn(),
        MofNCompleteColumn(),
        Rate(),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        transient=False,
    )


def render_with_progress(scene: Any, output: Path, *, quiet: bool, **kwargs: Any) -> Any:
    from ..render import render

    bar = progress_bar(quiet, output.name or str(output))
    task: int | None = None

    def tick(done: int, total: int) -> None:
        # The first call comes when the output and the options have been checked and the
        # work starts: a refused render draws no bar.
        nonlocal task
        if task is None:
            bar.start()
            task = bar.add_task("render", total=total)
        bar.update(task, completed=done, total=total)

    try:
        return render(scene, output, progress=tick, **kwargs)
    finally:
        if task is not None:
            bar.stop()


def writer_options(writer: Any, **flags: Any) -> Any:
    """The chosen writer's own options, from the command line's flags (the plotter's are
    checked when a plotter writer or a plotter flag asks for them)."""
    from ..render import (
        AnimationOptions,
        FilmOptions,
        ImageOptions,
        PlotterOptions,
        RasterOptions,
        SequenceOptions,
        SheetOptions,
    )
    from ..render.lottie import LottieOptions

    raster = RasterOptions(size=flags["size"], tolerance_px=flags["tolerance"], crt=flags["crt"])
    plotter = {k: flags[k] for k in PLOTTER_DEFAULTS}
    needs_setup = writer.options is PlotterOptions or (
        writer.options is SequenceOptions and flags["sequence_format"] in ("hpgl", "gcode")
    )
    setup: Any = None
    if needs_setup or plotter != PLOTTER_DEFAULTS:
        from ..backends.plotter import PlotterSetup

        setup = PlotterSetup(**plotter)
        setup.check()
    make: dict[type, Callable[[], Any]] = {
        FilmOptions: lambda: FilmOptions(raster, crf=flags["crf"]),
        AnimationOptions: lambda: AnimationOptions(raster),
        ImageOptions: lambda: ImageOptions(raster),
        PlotterOptions: lambda: PlotterOptions(setup, layers=flags["plotter_layers"]),
        SheetOptions: lambda: SheetOptions(size=flags["size"], tolerance_px=flags["tolerance"]),
        SequenceOptions: lambda: (
            SequenceOptions(flags["sequence_format"], raster, setup)
            if setup is not None
            else SequenceOptions(flags["sequence_format"], raster)
        ),
        LottieOptions: lambda: LottieOptions(size=flags["size"], tolerance_px=flags["tolerance"]),
    }
    return make[writer.options]()


# The plotter flags' defaults, PlotterSetup's own (a test checks): when all are left as they
# are, the other writers never import the plotter backend.
PLOTTER_DEFAULTS: dict[str, Any] = {
    "paper": "a4",
    "portrait": False,
    "margin": 10.0,
    "device": "hpgl",
}


@click.command("render")
@click.argument("scene", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(path_type=Path),
    required=True,
    help="OUT: .mp4 .webm .gif .apng .webp .png .svg .hpgl .gcode .lottie, or a folder "
    "for a numbered sequence.",
)
@click.option("--size", type=SIZE, help="Output size in pixels (default: the scene's canvas).")
@click.option(
    "--fps",
    type=FPS,
    help="Frames per second (default: the scene's). Time is resampled: durations stay.",
)
@click.option(
    "--frames",
    "frame_range",
    type=FRAMES,
    help="Frames A-B, 1-based and inclusive (render farms call one range per chunk).",
)
@click.option(
    "--workers",
    type=click.IntRange(min=1, max=256),
    default=1,
    show_default=True,
    help="Processes drawing frames in parallel.",
)
@click.option("--dask", help="Send chunks of frames to a Dask cluster: an address, or 'local'.")
@click.option(
    "--sheet",
    type=click.Choice(["contact", "onion"]),
    help="Write an animator's sheet (.png or .svg) instead of frames.",
)
@click.option(
    "--format",
    "sequence_format",
    type=click.Choice(["png", "svg", "hpgl", "gcode", "lottie"]),
    default="png",
    show_default=True,
    help="File type of a folder sequence; or lottie, to write a Lottie animation to OUT.json.",
)
@click.option(
    "--paper",
    type=PAPER,
    default=PLOTTER_DEFAULTS["paper"],
    show_default=True,
    help="Plotter paper.",
)
@click.option("--portrait", is_flag=True, help="Plotter paper upright.")
@click.option(
    "--margin",
    type=tolerance_type(0.0, 500.0),
    default=PLOTTER_DEFAULTS["margin"],
    show_default=True,
    help="Plotter margin in mm.",
)
@click.option(
    "--plotter",
    "device",
    default=PLOTTER_DEFAULTS["device"],
    show_default=True,
    help="Plotter profile (hpgl, gcode-z, gcode-servo).",
)
@click.option(
    "--plotter-svg",
    is_flag=True,
    help="With .svg: millimetre SVG for plotters, one layer per frame.",
)
@click.option(
    "--plotter-layers",
    type=click.Choice(["frame", "pen"]),
    default="frame",
    show_default=True,
    help="Plotter SVG: one layer per frame, or one per pen colour.",
)
@click.option(
    "--crt",
    is_flag=True,
    help="Raster and film: a glowing phosphor trace on a dark screen that fades over a few "
    "frames, like the paper's cathode-ray tube.",
)
@click.option(
    "--tolerance",
    type=tolerance_type(1e-3, 100.0),
    default=0.2,
    show_default=True,
    help="Largest distance between a drawn curve and the exact one, in output pixels.",
)
@click.option(
    "--crf",
    type=click.IntRange(0, 63),
    help="Film quality (constant rate factor; lower is better and larger).",
)
@click.option("-q", "--quiet", is_flag=True, help="No progress bar.")
def render_command(
    scene: Path,
    output: Path,
    frame_range: FrameRange | None,
    fps: float | None,
    workers: int,
    dask: str | None,
    sheet: str | None,
    plotter_svg: bool,
    quiet: bool,
    **flags: Any,
) -> None:
    """Render SCENE to a film, images, a sheet or plotter files (picked from OUT's name)."""
    from ..errors import OptionError
    from ..render import writer_for
    from ..scene import load_scene

    loaded = load_scene(scene)
    name = sheet or ("plotter-svg" if plotter_svg and output.suffix.lower() == ".svg" else None)
    if flags["sequence_format"] == "lottie":
        name = "lottie"
    elif output.suffix.lower() == ".json":
        raise OptionError(f"{output}: a .json output is a Lottie animation: add --format lottie")
    if output.suffix.lower() in (".gcode", ".nc") and flags["device"] == "hpgl":
        flags["device"] = "gcode-z"
    writer = writer_for(output, name)
    options = writer_options(writer, **flags)
    if writer.name in ("mp4", "webm"):
        size = flags["size"] or (loaded.width, loaded.height)
        if size[0] % 2 or size[1] % 2:
            even = (size[0] + size[0] % 2, size[1] + size[1] % 2)
            given = "--size" if flags["size"] else f"{scene}: the canvas"
            click.echo(
                f"warning: {given} {size[0]}x{size[1]}: a film's sides are even (yuv420p); "
                f"writing {even[0]}x{even[1]}, the last row or column repeated",
                err=True,
            )
    count = loaded.frame_count_at(fps)
    summary = render_with_progress(
        loaded,
        output,
        quiet=quiet,
        writer=writer.name,
        options=options,
        frames=frame_indices(frame_range, count) if frame_range else None,
        fps=fps,
        workers=workers,
        dask=dask,
        scene_path=scene,
    )
    if not quiet:
        skipped = f" ({summary.skipped} already there)" if summary.skipped else ""
        click.echo(f"wrote {summary.written} frames to {output}{skipped}", err=True)


@click.command("demo")
@click.option("-q", "--quiet", is_flag=True, help="No progress bar.")
def demo_command(quiet: bool) -> None:
    """Render the bundled scene (Pip hops and waves) into demo.mp4 and demo.gif here."""
    from importlib import resources

    from ..scene import scene_from_json

    text = resources.files("inbetweener").joinpath("data/examples/wave.json").read_text("utf-8")
    scene = scene_from_json(json.loads(text), source="bundled wave.json")
    written = []
    for name in ("demo.mp4", "demo.gif"):
        out = Path(name)
        render_with_progress(scene, out, quiet=quiet)
        written.append(out.resolve())
    click.echo("Pip hops across and waves: " + " and ".join(str(p) for p in written), err=True)


COMMANDS = [render_command, demo_command]
