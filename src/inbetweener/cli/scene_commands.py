"""``check``, ``upgrade`` and ``frames``: scene files validated, summarised, converted."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import click

from ..records import FLAGS
from .types import FPS, FRAMES, FrameRange, flag_option, frame_indices

__all__ = ["COMMANDS"]


def _same_file(a: Path, b: Path) -> bool:
    try:
        return a.resolve() == b.resolve() or (b.exists() and a.samefile(b))
    except OSError:
        return False


def _output_folder(output: Path) -> None:
    from ..errors import OptionError

    parent = output.parent if str(output.parent) else Path(".")
    if not parent.is_dir():
        raise OptionError(f"{output}: the folder {parent} does not exist")
    if output.is_dir():
        raise OptionError(f"{output}: is a folder; give a file name")


@click.command("check")
@click.argument("scene", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON.")
def check_command(scene: Path, as_json: bool) -> None:
    """Validate SCENE and summarise it: layers, shots, frames, duration, figures, surfaces."""
    from ..scene import load_scene
    from ..scene.summary import summary, summary_text

    info = summary(load_scene(scene))
    if as_json:
        click.echo(json.dumps(info, indent=1))
    else:
        click.echo(summary_text(info, name=str(scene)))


@click.command("upgrade")
@click.argument("old", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o", "--output", type=click.Path(dir_okay=False, path_type=Path), required=True,
    help="Where to write the version 2 scene.",
)  # fmt: skip
def upgrade_command(old: Path, output: Path) -> None:
    """Write the version 1 scene OLD as a version 2 scene (the same frames)."""
    from ..errors import OptionError
    from ..formats.atomic import write_text_atomic
    from ..formats.jsonio import dumps_readable, read_json
    from ..scene import scene_from_json
    from ..scene.upgrade import is_v1, upgrade_v1

    if _same_file(output, old):
        raise OptionError(f"{output}: is the scene being upgraded; choose another output")
    _output_folder(output)
    doc = read_json(old)
    if not is_v1(doc):
        raise OptionError(f"{old}: is already a version {doc.get('version')} scene")
    scene_from_json(doc, source=str(old))  # refuse to write what does not load
    write_text_atomic(output, dumps_readable(upgrade_v1(doc, source=str(old))))
    click.echo(f"wrote {output} (version 2)", err=True)


@click.command("frames")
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
@flag_option(FLAGS["tolerance"], also="(With --smooth.)")
@click.option("--fps", type=FPS, help="Frames per second (default: the scene's).")
@click.option(
    "--frames",
    "frame_range",
    type=FRAMES,
    help="Frames A-B, 1-based and inclusive, as render's (each frame's index in the JSON "
    "counts from 0, as in the Python API).",
)
def frames_command(
    scene: Path,
    output: Path | None,
    with_smooth: bool,
    tolerance: float,
    fps: float | None,
    frame_range: FrameRange | None,
) -> None:
    """Write every frame of SCENE (or --frames A-B) as typed points (and, with --smooth,
    polylines) in JSON."""
    from ..errors import OptionError
    from ..render.frames_json import frames_document
    from ..scene import load_scene

    if output is not None and _same_file(output, scene):
        raise OptionError(f"{output}: is the scene itself; choose another output")
    if output is not None:
        _output_folder(output)
    loaded = load_scene(scene)
    count = loaded.frame_count_at(fps)
    doc: dict[str, Any] = frames_document(
        loaded,
        smooth_tolerance=tolerance if with_smooth else None,
        fps=fps,
        indices=frame_indices(frame_range, count) if frame_range else None,
    )
    text = json.dumps(doc, separators=(",", ":")) + "\n"
    if output is None:
        sys.stdout.write(text)
        return
    from ..formats.atomic import write_text_atomic

    write_text_atomic(output, text)
    click.echo(f"wrote {len(doc['frames'])} frames to {output}", err=True)


COMMANDS = [check_command, upgrade_command, frames_command]
