"""``render`` and ``demo``: scenes to films, images, sheets and plotter files."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import click

from ..records import FLAGS, SEQUENCE_FORMATS, WRITERS, Writer
from . import stop_requested
from .types import FPS, FRAMES, FrameRange, flag_option, frame_indices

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
        stop_requested()  # a Ctrl-C that Python dropped on the way stops at the next frame
        if task is None:
            bar.start()
            task = bar.add_task("render", total=total)
        bar.update(task, completed=done, total=total)

    try:
        return render(scene, output, progress=tick, **kwargs)
    finally:
        if task is not None:
            bar.stop()


def writer_options(writer: Writer, **flags: Any) -> Any:
    """The chosen writer's own options, built from the command line's flags by the function
    its record names (the plotter's are checked when a plotter writer or a plotter flag asks
    for them)."""
    from ..render import writer_function

    return writer_function(writer.build)(flags)


def _writer_flags(function: Any) -> Any:
    """The writers' flags, each declared once by its record, its help naming who reads it."""
    for flag in reversed(FLAGS.values()):
        readers = [w.name for w in WRITERS.values() if flag.name in w.flags]
        others = [w.name for w in WRITERS.values() if flag.name not in w.flags]
        also = (
            f"(For {', '.join(readers)}.)"
            if len(readers) <= len(others)
            else f"(For every output but {', '.join(others)}.)"
        )
        function = flag_option(flag, also=also)(function)
    return function


_PICKED = " ".join(s for w in WRITERS.values() for s in w.picked_by)
_SHEETS = [w.name for w in WRITERS.values() if w.options.endswith(":SheetOptions")]


@click.command("render")
@click.argument("scene", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(path_type=Path),
    required=True,
    help=f"OUT: {_PICKED}, or a folder for a numbered sequence.",
)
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
    type=click.Choice(_SHEETS),
    help="Write an animator's sheet (.png or .svg) instead of frames.",
)
@click.option(
    "--format",
    "sequence_format",
    type=click.Choice([*SEQUENCE_FORMATS, "lottie"]),
    default="png",
    show_default=True,
    help="File type of a folder sequence; or lottie, to write a Lottie animation to OUT.json.",
)
@click.option(
    "--plotter-svg",
    is_flag=True,
    help="With .svg: millimetre SVG for plotters, one layer per frame.",
)
@_writer_flags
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
