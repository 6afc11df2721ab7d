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
        from .core.drawing import DrawingError
        from .core.timing import TimingError
        from .formats.jsonio import FormatError

        try:
            return fn(*args, **kwargs)
        except (FormatError, DrawingError, TimingError) as exc:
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
