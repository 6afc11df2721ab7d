"""A vpype plugin: scenes' frames as vpype layers (``pip install "inbetweener[plotter]"``).

    vpype inbetweener --frames 1-12 scene.json linesort write out.hpgl

vpype reads a command's options only before its arguments (here, the scene), as for its own.

Each chosen frame becomes one layer (numbered as the frame), every stroke a line, drawn at
the scene's canvas size in pixels (vpype's own unit), on a page of the canvas's size; with
``--sheet`` the frames are laid out in a grid on one layer, as on a contact sheet. This
module is imported by vpype only (it is the entry point of the ``vpype.plugins`` group).
"""

from __future__ import annotations

from typing import Any

import click
import vpype
import vpype_cli

from .cli.types import FPS, FRAMES, TOLERANCE, FrameRange, frame_indices

__all__ = ["inbetweener"]


def _frame_lines(frame: Any, transform: Any, tolerance: float) -> list[Any]:
    from .backends.pen import draw_frame
    from .backends.plotter import StrokeCollector

    pen = StrokeCollector()
    draw_frame(frame, pen, tolerance=tolerance, transform=transform)
    return [line[:, 0] + 1j * line[:, 1] for _, line in pen.strokes]


@click.command("inbetweener")
@click.argument("scene", type=click.Path(exists=True, dir_okay=False))
@click.option("--frames", "frame_range", type=FRAMES, help="Frames A-B (1-based, inclusive).")
@click.option("--fps", type=FPS, help="Frames per second (default: the scene's).")
@click.option("--sheet", is_flag=True, help="Lay the frames out in a grid on one layer.")
@TOLERANCE
@vpype_cli.global_processor  # type: ignore[untyped-decorator]
def inbetweener(
    document: vpype.Document,
    scene: str,
    frame_range: FrameRange | None,
    fps: float | None,
    sheet: bool,
    tolerance: float,
) -> vpype.Document:
    """Frames of an inbetweener SCENE as layers (one per frame, or one sheet)."""
    from .backends.pen import Transform
    from .backends.sheets import contact_layout
    from .errors import InbetweenerError
    from .scene import load_scene

    try:
        loaded = load_scene(scene)
        count = loaded.frame_count_at(fps)
        indices = frame_indices(frame_range, count) if frame_range else range(count)
        size = (float(loaded.width), float(loaded.height))
        frames = loaded.frames(indices, fps=fps)
        if sheet:
            layout = contact_layout(len(indices), size)
            lines = vpype.LineCollection()
            for k, frame in enumerate(frames):
                for line in _frame_lines(frame, layout.transform(k, size), tolerance):
                    lines.append(line)
            document.add(lines, layer_id=document.free_id())
            document.page_size = (float(layout.size[0]), float(layout.size[1]))
            return document
        for frame in frames:
            lines = vpype.LineCollection(_frame_lines(frame, Transform(), tolerance))
            document.add(lines, layer_id=frame.index + 1)
        document.page_size = size
    except InbetweenerError as exc:
        raise click.BadParameter(str(exc), param_hint="SCENE") from None
    return document


inbetweener.help_group = "Plugins"  # type: ignore[attr-defined]
