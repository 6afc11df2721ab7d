"""Animator's sheets as files: a contact sheet of every frame, or an onion skin."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from ..errors import OptionError
from ..formats.atomic import atomic_path, write_text_atomic
from .pixels import encode_png

__all__ = ["MAX_CELLS", "MAX_PIXELS", "check_sheet", "write_sheet"]

MAX_CELLS = 2000  # frames on one contact sheet
MAX_PIXELS = 120_000_000  # a sheet's pixels (RGBA: about 480 MB)


def _canvas_size(job: Any, which: str) -> tuple[Any, tuple[int, int]]:
    from ..backends import sheets

    scene = job.scene
    scene_size = (float(scene.width), float(scene.height))
    if len(job.indices) > MAX_CELLS:
        raise OptionError(
            f"{job.out}: a {which} sheet of {len(job.indices)} frames is too many to read (at "
            f"most {MAX_CELLS}); choose a range of frames"
        )
    if which == "contact":
        layout = sheets.contact_layout(len(job.indices), scene_size)
        size = layout.size
    else:
        layout = None
        size = job.options.size or (scene.width, scene.height)
    if size[0] * size[1] > MAX_PIXELS:
        mb = size[0] * size[1] * 4 / 1e6
        raise OptionError(
            f"{job.out}: a sheet of {size[0]}x{size[1]} pixels would take {mb:,.0f} MB; "
            "choose fewer frames or a smaller size"
        )
    return layout, size


def check_sheet(job: Any) -> None:
    """Refuse a sheet that cannot be written (its size), before any work."""
    _canvas_size(job, job.writer)


def write_sheet(job: Any) -> int:
    """Write the job's writer's sheet (a contact sheet or an onion skin) of its frames, in
    its format (png or svg)."""
    from ..backends import sheets
    from ..backends.pen import fit_transform

    which = job.writer
    check_sheet(job)
    scene = job.scene
    scene_size = (float(scene.width), float(scene.height))
    layout, size = _canvas_size(job, which)
    frames = scene.frames(job.indices, fps=job.fps)
    border = dataclasses.replace(sheets.LABEL_STYLE, width=1.0, color=(0.75, 0.75, 0.78, 1.0))
    tolerance = job.options.tolerance_px

    def draw(pen: Any) -> None:
        if which == "contact":
            sheets.draw_contact_sheet(
                frames, pen, layout, scene_size=scene_size, border=border, tolerance_px=tolerance
            )
        else:
            sheets.draw_onion_skin(
                frames,
                scene.motion_paths(),
                pen,
                transform=fit_transform(scene_size, size),
                tolerance=tolerance,
            )

    if job.format == "png":
        import skia

        from ..backends.raster import SkiaPen, _colour

        pixels = np.zeros((size[1], size[0], 4), dtype=np.uint8)
        surface = skia.Surface(pixels)
        canvas = surface.getCanvas()
        canvas.clear(_colour(scene.background))
        draw(SkiaPen(canvas))
        surface.flushAndSubmit()
        data = encode_png(pixels, level=6)
        with atomic_path(job.out) as tmp:
            tmp.write_bytes(data)
    else:
        from ..backends.svg import SvgPen, svg_document

        pen = SvgPen()
        draw(pen)
        write_text_atomic(
            job.out,
            svg_document(
                size[0], size[1], pen.elements, background=scene.background, title=f"{which} sheet"
            ),
        )
    job.advance(len(job.indices))
    return 0
