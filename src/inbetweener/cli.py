"""The ``inbetweener`` command line: a docstring and one call into the library per command.

Bad input ends with a one-line message naming the file and the place, and exit code 2.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from functools import wraps
from pathlib import Path
from typing import Any, TypeVar

import click

from . import __version__

F = TypeVar("F", bound=Callable[..., Any])


def user_errors(fn: F) -> F:
    """Turn the library's input errors into a clear message and exit code 2."""

    @wraps(fn)
    def run(*args: Any, **kwargs: Any) -> Any:
        from .errors import InbetweenerError

        try:
            return fn(*args, **kwargs)
        except InbetweenerError as exc:
            click.echo(f"error: {exc}", err=True)
            sys.exit(2)

    return run  # type: ignore[return-value]


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="inbetweener")
def main() -> None:
    """Computer-assisted cartoon animation after Miura, Iwata and Tsuda (Hitachi, 1967).

    Key drawings are series of typed points; the computer draws smooth curves through them
    and makes every frame between two keys along hand-drawn motion paths.
    """


METHOD_CHOICE = click.Choice(["analog", "quadratic", "cubic", "catmull_rom"])


@main.command("smooth")
@click.argument("drawing", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--method", type=METHOD_CHOICE, default="analog", show_default=True, help="Curve generator."
)
@click.option(
    "--tolerance",
    type=click.FloatRange(min=0, min_open=True),
    default=0.05,
    show_default=True,
    help="Largest distance from the exact curve, in drawing units.",
)
@user_errors
def smooth_command(drawing: Path, method: str, tolerance: float) -> None:
    """Print the smoothed polylines of a DRAWING file as JSON."""
    from .core.smooth import smooth
    from .formats.drawing_json import load_drawing

    d = load_drawing(drawing)
    lines = smooth(d, method=method, tolerance=tolerance)  # type: ignore[arg-type]
    json.dump({"strokes": [line.tolist() for line in lines]}, sys.stdout)
    sys.stdout.write("\n")


@main.command("frames")
@click.argument("scene", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Write the JSON here (atomically) instead of to standard output.",
)
@click.option(
    "--smooth", "with_smooth", is_flag=True, help="Also write each stroke's smoothed polyline."
)
@click.option(
    "--tolerance",
    type=click.FloatRange(min=0, min_open=True),
    default=0.25,
    show_default=True,
    help="Smoothing tolerance in pixels (with --smooth).",
)
@user_errors
def frames_command(scene: Path, output: Path | None, with_smooth: bool, tolerance: float) -> None:
    """Write every frame of SCENE as typed points (and, with --smooth, polylines) in JSON."""
    from .formats.frames_json import frames_document
    from .formats.scene import load_scene

    doc = frames_document(load_scene(scene), smooth_tolerance=tolerance if with_smooth else None)
    text = json.dumps(doc, separators=(",", ":")) + "\n"
    if output is None:
        sys.stdout.write(text)
        return
    from .formats.atomic import write_text_atomic

    _check_output_folder(output)
    write_text_atomic(output, text)
    click.echo(f"wrote {doc['frame_count']} frames to {output}", err=True)


def _check_output_folder(output: Path) -> None:
    from .formats.jsonio import FormatError

    parent = output.parent if str(output.parent) else Path(".")
    if not parent.is_dir():
        raise FormatError(f"{output}: the folder {parent} does not exist")


def _progress(quiet: bool, total_hint: str) -> Any:
    """A rich progress bar with frames/s and time left (or nothing with --quiet)."""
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
        TextColumn(f"[bold]{total_hint}"),
        BarColumn(),
        MofNCompleteColumn(),
        Rate(),
        TimeRemainingColumn(),
        disable=quiet,
        transient=False,
    )


def _render_to(
    scene_path: Path | None, scene: Any, output: Path, options: Any, quiet: bool
) -> dict[str, Any]:
    from .render import render

    with _progress(quiet, output.name or str(output)) as bar:
        task = bar.add_task("render", total=None)

        def tick(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        summary: dict[str, Any] = render(
            scene, output, options=options, scene_path=scene_path, progress=tick
        )
    return summary


@main.command("render")
@click.argument("scene", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(path_type=Path),
    required=True,
    help="OUT: .mp4 .webm .gif .apng .webp .png .svg .hpgl .gcode, or a folder "
    "for a numbered sequence.",
)
@click.option("--size", help="Output size WIDTHxHEIGHT in pixels (default: the scene's canvas).")
@click.option(
    "--fps",
    type=click.FloatRange(min=0, min_open=True, max=240),
    help="Frames per second (default: the scene's).",
)
@click.option(
    "--frames",
    "frame_range",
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
    type=click.Choice(["png", "svg", "hpgl", "gcode"]),
    default="png",
    show_default=True,
    help="File type of a folder sequence.",
)
@click.option(
    "--paper", default="a4", show_default=True, help="Plotter paper (a5 a4 a3 a2 letter tabloid)."
)
@click.option("--portrait", is_flag=True, help="Plotter paper upright.")
@click.option(
    "--margin",
    type=click.FloatRange(min=0),
    default=10.0,
    show_default=True,
    help="Plotter margin in mm.",
)
@click.option(
    "--plotter",
    "device",
    default="hpgl",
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
@click.option("-q", "--quiet", is_flag=True, help="No progress bar.")
@user_errors
def render_command(
    scene: Path,
    output: Path,
    size: str | None,
    fps: float | None,
    frame_range: str | None,
    workers: int,
    dask: str | None,
    sheet: str | None,
    sequence_format: str,
    paper: str,
    portrait: bool,
    margin: float,
    device: str,
    plotter_svg: bool,
    plotter_layers: str,
    crt: bool,
    quiet: bool,
) -> None:
    """Render SCENE to a film, images, a sheet or plotter files (picked from OUT's name)."""
    from .backends.plotter import PlotterSetup, devices, paper_size
    from .formats.jsonio import FormatError
    from .formats.scene import load_scene
    from .render import RenderOptions, parse_frame_range, parse_size

    loaded = load_scene(scene)
    try:
        paper_size(paper)
    except ValueError as exc:
        raise FormatError(f"--paper: {exc}") from None
    if device not in devices():
        raise FormatError(f"--plotter: unknown profile {device!r}; known: {', '.join(devices())}")
    if output.suffix.lower() in (".gcode", ".nc") and device == "hpgl":
        device = "gcode-z"
    options = RenderOptions(
        size=parse_size(size) if size else None,
        fps=fps,
        frames=parse_frame_range(frame_range, loaded.frame_count) if frame_range else None,
        workers=workers,
        dask=dask,
        sheet=sheet,  # type: ignore[arg-type]
        sequence_format=sequence_format,
        plotter=PlotterSetup(paper=paper, portrait=portrait, margin=margin, device=device),
        plotter_svg=plotter_svg,
        crt=crt,
        plotter_layers=plotter_layers,  # type: ignore[arg-type]
    )
    summary = _render_to(scene, loaded, output, options, quiet)
    if not quiet:
        skipped = f" ({summary['skipped']} already there)" if summary["skipped"] else ""
        click.echo(f"wrote {summary['frames']} frames to {output}{skipped}")


@main.command("demo")
@click.option("-q", "--quiet", is_flag=True, help="No progress bar.")
@user_errors
def demo_command(quiet: bool) -> None:
    """Render the bundled scene (Pip hops and waves) into demo.mp4 and demo.gif here."""
    from importlib import resources

    from .formats.scene import scene_from_json
    from .render import RenderOptions

    text = resources.files("inbetweener").joinpath("data/wave.json").read_text("utf-8")
    scene = scene_from_json(json.loads(text), source="bundled wave.json")
    written = []
    for name in ("demo.mp4", "demo.gif"):
        out = Path(name)
        _render_to(None, scene, out, RenderOptions(), quiet)
        written.append(out.resolve())
    click.echo("Pip hops across and waves: " + " and ".join(str(p) for p in written))
