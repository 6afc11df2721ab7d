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
    from ..formats.atomic import check_output_file

    check_output_file(output)


@click.command("check")
@click.argument("scene", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON.")
def check_command(scene: Path, as_json: bool) -> None:
    """Validate SCENE and summarise it: layers, shots, frames, duration, figures, surfaces."""
    from ..scene import load_scene
    from ..scene.summary import summary, summary_text
    from . import data_output

    out = data_output()
    info = summary(load_scene(scene))
    text = json.dumps(info, indent=1) if as_json else summary_text(info, name=str(scene))
    out.write(text + "\n")
    out.flush()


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
    if not isinstance(doc, dict):
        kind = {list: "a list", str: "a string", type(None): "null", bool: "a boolean"}.get(
            type(doc), "a number"
        )
        raise OptionError(f"{old}: expected a JSON object (a version 1 scene), got {kind}")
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
    from ..render.frames_json import write_frames
    from ..scene import load_scene

    if output is not None and _same_file(output, scene):
        raise OptionError(f"{output}: is the scene itself; choose another output")
    if output is not None:
        _output_folder(output)
    else:
        from . import data_output

        data_output()
    loaded = load_scene(scene)
    count = loaded.frame_count_at(fps)
    indices = frame_indices(frame_range, count) if frame_range else range(count)
    check_frames_size(loaded, indices, fps=fps, smooth=with_smooth)
    options: dict[str, Any] = {
        "smooth_tolerance": tolerance if with_smooth else None,
        "fps": fps,
        "indices": indices,
    }
    if output is None:
        write_frames(sys.stdout, loaded, **options)
        sys.stdout.flush()
        return
    from ..formats.atomic import atomic_path

    with atomic_path(output) as tmp, tmp.open("w", encoding="utf-8") as f:
        written = write_frames(f, loaded, **options)
    click.echo(f"wrote {written} frames to {output}", err=True)


# What frames JSON may hold: about 30 bytes a point (more with --smooth's polylines).
MAX_FRAMES_JSON = 4 << 30
_BYTES_A_POINT = 30


def check_frames_size(scene: Any, indices: range, *, fps: float | None, smooth: bool) -> None:
    """Refuse, before any work, frames JSON that would exceed 4 GiB, saying how large."""
    from ..errors import OptionError
    from ..limits import describe_bytes

    if not len(indices):
        return
    first = scene.frame(indices[0], fps=fps)
    points = max(1, sum(len(layer.drawing) for layer in first.layers))
    size = len(indices) * (points * _BYTES_A_POINT * (4 if smooth else 1) + 60)
    if size > MAX_FRAMES_JSON:
        raise OptionError(
            f"{scene.source}: {len(indices):,} frames of {points:,} points would be about "
            f"{describe_bytes(size)} of frames JSON; at most {describe_bytes(MAX_FRAMES_JSON)}: "
            "choose fewer frames with --frames"
        )


COMMANDS = [check_command, upgrade_command, frames_command]
