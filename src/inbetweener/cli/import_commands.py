"""``import``: drawings from SVG files made by vector programs (Inkscape, Illustrator, …)."""

from __future__ import annotations

from pathlib import Path

import click

from ..records import CURVE_NAMES, DEFAULT_CURVE
from .types import tolerance_type, turn_option

__all__ = ["COMMANDS"]


def _starts_like_json(path: Path) -> bool:
    """Whether a file's first character (after blanks) opens a JSON object or array."""
    try:
        with path.open("rb") as f:
            head = f.read(256).lstrip()
    except OSError:
        return False  # the importer says why it cannot read it
    return head[:1] in (b"{", b"[")


@click.command("import")
@click.argument("svg", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o", "--output", type=click.Path(dir_okay=False, path_type=Path),
    help="Where to write (default: the SVG's name with .json).",
)  # fmt: skip
@click.option(
    "--scene", is_flag=True,
    help="Write a scene: with two or more Inkscape layers, they are the keys of one Type I "
    "shot, made to correspond (strokes paired, loops turned to match); else one layer.",
)  # fmt: skip
@click.option(
    "--layers", is_flag=True,
    help="With --scene: keep each Inkscape layer a layer of its own (held), not a key.",
)  # fmt: skip
@turn_option(needs="--scene (keys)", first="the first key")
@click.option(
    "--tolerance", type=tolerance_type(1e-3, 1e4), default=0.5, show_default=True,
    help="Largest distance between the original and our redraw, in SVG user units.",
)  # fmt: skip
@click.option(
    "--method", type=click.Choice(CURVE_NAMES), default=DEFAULT_CURVE, show_default=True,
    help="The curve generator the points are fitted for.",
)  # fmt: skip
def import_command(
    svg: Path,
    output: Path | None,
    scene: bool,
    layers: bool,
    turn: float | None,
    tolerance: float,
    method: str,
) -> None:
    """Turn the paths, lines, polygons, rects, circles and ellipses of SVG into typed points:
    the fewest points whose curves redraw the original within --tolerance. Colours, widths
    and fills become styles."""
    from ..errors import OptionError
    from ..formats.atomic import check_output_file
    from ..formats.jsonio import check_input_file
    from ..formats.svg_import import write_import

    check_input_file(svg)  # a FIFO or a device is refused, never opened (it would block)
    if svg.suffix.lower() == ".json" or _starts_like_json(svg):
        raise OptionError(
            f"{svg}: import expects an SVG file and this is JSON (a scene or a drawing is "
            "rendered, checked or smoothed, not imported)"
        )
    out = output or svg.with_suffix(".json")
    if out.resolve() == svg.resolve():
        raise OptionError(f"{out}: is the SVG itself; choose another output")
    check_output_file(out)
    summary = write_import(
        svg, out, scene=scene, keys=None if scene and not layers else False,
        tolerance=tolerance, method=method, turn=turn,
    )  # fmt: skip
    for line in summary.lines():
        click.echo(line, err=True)
    what = "scene" if summary.scene else "drawing"
    click.echo(f"wrote {out} ({what}{', keys' if summary.keys else ''})", err=True)


COMMANDS = [import_command]
