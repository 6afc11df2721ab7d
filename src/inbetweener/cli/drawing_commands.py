"""``smooth`` and ``align``: drawing files, one at a time or two keys together."""

from __future__ import annotations

import json
from pathlib import Path

import click

from ..records import CURVE_NAMES, CURVES, DEFAULT_CURVE, FLAGS
from .types import flag_option, turn_option

__all__ = ["COMMANDS"]


def _method_help() -> str:
    # The choices, the default and each one's line come from the records (one owner).
    return "Curve generator: " + "; ".join(f"{n}, {CURVES[n].summary}" for n in CURVE_NAMES) + "."


@click.command("smooth")
@click.argument("drawing", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--method",
    type=click.Choice(CURVE_NAMES),
    default=DEFAULT_CURVE,
    show_default=True,
    help=_method_help(),
)
@flag_option(FLAGS["tolerance"], help="Largest distance from the exact curve, in drawing units.")
def smooth_command(drawing: Path, method: str, tolerance: float) -> None:
    """Print the smoothed polylines of a DRAWING file as JSON."""
    from ..core.smooth import smooth
    from ..errors import InbetweenerError, OptionError
    from ..formats.drawing_json import load_drawing
    from . import data_output

    out = data_output()
    d = load_drawing(drawing)
    try:
        lines = smooth(d, method=method, tolerance=tolerance)  # type: ignore[arg-type]
    except InbetweenerError as exc:
        raise OptionError(f"{drawing}: {exc}") from None
    json.dump({"strokes": [line.tolist() for line in lines]}, out)
    out.write("\n")
    out.flush()


def _pairs(text: str | None) -> list[tuple[int, int]]:
    """'3:5,10:12' -> [(3, 5), (10, 12)]."""
    if not text:
        return []
    out = []
    for item in text.split(","):
        try:
            a, b = item.split(":")
            out.append((int(a), int(b)))
        except ValueError:
            raise click.BadParameter(
                f"expected A:B pairs such as 3:5,10:12, got {item!r}", param_hint="'--pairs'"
            ) from None
    return out


@click.command("align")
@click.argument("first", type=click.Path(dir_okay=False, path_type=Path))
@click.argument("second", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o", "--output", nargs=2, required=True,
    type=click.Path(dir_okay=False, path_type=Path),
    help="The two aligned drawing files to write (FIRST's, then SECOND's).",
)  # fmt: skip
@click.option(
    "--pairs",
    help="Points that correspond, each in its own drawing's numbering: A:B,A:B,… "
    "(a representative point drawn as point 12 of FIRST and point 15 of SECOND: 12:15).",
)
@click.option("--keep", help="Points (the same index in both) kept as anchors: 3,17,…", default="")
@click.option(
    "--auto", is_flag=True,
    help="Keys drawn separately: first find which strokes correspond, up to a similarity "
    "(strokes reordered, reversed, loops restarted).",
)  # fmt: skip
@turn_option(needs="--auto (implied)", first="FIRST")
def align_command(
    first: Path,
    second: Path,
    output: tuple[Path, Path],
    pairs: str | None,
    keep: str,
    auto: bool,
    turn: float | None,
) -> None:
    """Make two key drawings correspond point by point, for Type I inbetweens.

    Each stroke is resampled along its curve, keeping ends, corners and the named points
    as anchors that correspond one to one."""
    from ..core.align import align
    from ..core.drawing import DrawingError
    from ..errors import OptionError
    from ..formats.drawing_json import load_drawing, save_drawing

    for out in output:
        for src in (first, second):
            if out.resolve() == src.resolve():
                raise OptionError(f"{out}: is an input drawing; choose other outputs")
    if output[0].resolve() == output[1].resolve():
        raise OptionError(f"{output[0]}: given twice; the two outputs need two names")
    from ..formats.atomic import check_output_file

    for out in output:
        check_output_file(out)
    try:
        kept = [int(k) for k in keep.split(",") if k.strip()]
    except ValueError:
        raise click.BadParameter(f"expected indices such as 3,17, got {keep!r}",
                                 param_hint="'--keep'") from None  # fmt: skip
    a, b = load_drawing(first), load_drawing(second)
    try:
        result = align(a, b, keep=kept, pairs=_pairs(pairs), auto=auto, turn=turn)
    except DrawingError as exc:
        raise OptionError(f"{first} and {second}: {exc}") from None
    save_drawing(result.start, output[0])
    save_drawing(result.end, output[1])
    click.echo(
        f"wrote {output[0]} and {output[1]}: {len(result.start)} corresponding points "
        f"(from {len(a)} and {len(b)})"
        + (
            ""
            if result.turn is None
            else f"; {second} matched turned {result.turn:.1f}° (scale {result.scale:.3g})"
            + (
                "; fitting about as well: "
                + ", ".join(f"{deg:.1f}°" for deg, _ in result.rivals)
                + " (choose one with --turn DEGREES)"
                if result.rivals
                else ""
            )
        ),
        err=True,
    )


COMMANDS = [smooth_command, align_command]
