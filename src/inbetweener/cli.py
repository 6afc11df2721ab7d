"""The ``inbetweener`` command line."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import click

from . import __version__


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="inbetweener")
def main() -> None:
    """Computer-assisted cartoon animation after Miura, Iwata and Tsuda (Hitachi, 1967)."""


@main.command("smooth")
@click.argument("drawing", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--method",
    type=click.Choice(["analog", "quadratic", "cubic", "catmull_rom"]),
    default="analog",
    show_default=True,
    help="Curve generator.",
)
@click.option(
    "--tolerance",
    type=float,
    default=0.05,
    show_default=True,
    help="Largest distance from the exact curve, in drawing units.",
)
def smooth_command(drawing: Path, method: str, tolerance: float) -> None:
    """Print the smoothed polylines of a DRAWING file as JSON."""
    from .core.smooth import smooth
    from .formats.drawing_json import load_drawing

    d = load_drawing(drawing)
    lines = smooth(d, method=method, tolerance=tolerance)  # type: ignore[arg-type]
    json.dump({"strokes": [line.tolist() for line in lines]}, sys.stdout)
    sys.stdout.write("\n")
