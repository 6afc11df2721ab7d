"""One record per kind: every output writer, shot kind and curve generator, and the limits
they share.

Each kind has one owner, here: what it is called, what it shows in the studio, which
suffixes and flags it takes, which functions make it. Everything else is derived from
these records: the render's choice of writer, the command line's choices and help, the
studio's export panel and shot editor, the scene model's union of shots and its compilers
(as pygfx registers its renderers and vpype's commands declare their parameters).

This module imports no numpy and nothing above the ground floor: the command line reads it
when it starts. The functions a record names are *references*, ``"module:attribute"``
strings resolved (imported) only when the kind is used, so a record never imports the
floor that does the work (see :func:`resolve`).
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

from .errors import OptionError

__all__ = [
    "CURVES",
    "CURVE_NAMES",
    "DEFAULT_CURVE",
    "FLAGS",
    "MAX_FPS",
    "MIN_FPS",
    "SHOT_KINDS",
    "TOLERANCE_PX",
    "TOLERANCE_RANGE",
    "WRITERS",
    "CurveGenerator",
    "Flag",
    "ShotKind",
    "Writer",
    "check_fps",
    "curve_generator",
    "resolve",
]

# Frame rates, wherever one is given (a scene's canvas, --fps, render(fps=...), a preview).
MIN_FPS = 0.01
MAX_FPS = 240.0

# The largest distance between a drawn curve and the exact one, in output pixels: the
# default of --tolerance and of every picture in pixels.
TOLERANCE_PX = 0.2
TOLERANCE_RANGE = (1e-3, 100.0)


def check_fps(fps: float | None, *, what: str = "fps") -> None:
    """Refuse a rate outside [MIN_FPS, MAX_FPS] (None: the scene's own rate, always fine)."""
    if fps is not None and not (math.isfinite(fps) and MIN_FPS <= fps <= MAX_FPS):
        raise OptionError(
            f"{what}: expected a rate from {MIN_FPS:g} to {MAX_FPS:g} frames a second, got {fps!r}"
        )


def resolve(ref: str) -> Any:
    """The object a reference ``"package.module:attribute"`` names (importing the module)."""
    module, _, attribute = ref.partition(":")
    return getattr(importlib.import_module(module), attribute)


# -- output writers ----------------------------------------------------------------------


@dataclass(frozen=True)
class Flag:
    """A command-line flag that writers' options are built from: its declarations, its
    value (``type``: a number ``range``, ``choices``, or a named type of ``cli.types``), its
    default and help. The writers that read it are the records that name it."""

    name: str  # the keyword the command receives
    decls: tuple[str, ...]
    help: str
    type: Literal["float", "int", "choice", "flag", "size", "paper", "text"] = "text"
    default: Any = None
    range: tuple[float, float] | None = None
    choices: tuple[str, ...] = ()


FLAGS: dict[str, Flag] = {
    f.name: f
    for f in (
        Flag("size", ("--size",), "Output size in pixels (default: the scene's canvas).", "size"),
        Flag(
            "tolerance",
            ("--tolerance",),
            "Largest distance between a drawn curve and the exact one, in output pixels.",
            "float",
            TOLERANCE_PX,
            TOLERANCE_RANGE,
        ),
        Flag(
            "crt",
            ("--crt",),
            "A glowing phosphor trace on a dark screen that fades over a few frames, like "
            "the paper's cathode-ray tube.",
            "flag",
            False,
        ),
        Flag(
            "crf",
            ("--crf",),
            "Film quality, the constant rate factor: lower is better and larger (MP4 0-51, "
            "default 34 at 1080 rows, down to 28 at 480 rows and fewer; hairlines keep more "
            "a few lower; WebM 0-63, default 32).",
            "int",
            None,
            (0, 63),
        ),
        Flag("paper", ("--paper",), "Plotter paper.", "paper", "a4"),
        Flag("portrait", ("--portrait",), "Plotter paper upright.", "flag", False),
        Flag("margin", ("--margin",), "Plotter margin in mm.", "float", 10.0, (0.0, 500.0)),
        Flag(
            "device",
            ("--plotter", "device"),
            "Plotter profile (hpgl, gcode-z, gcode-servo).",
            "text",
            "hpgl",
        ),
        Flag(
            "plotter_layers",
            ("--plotter-layers", "plotter_layers"),
            "One layer per frame, or one per pen colour.",
            "choice",
            "frame",
            choices=("frame", "pen"),
        ),
    )
}
PLOTTER_FLAGS = ("paper", "portrait", "margin", "device")
RASTER_FLAGS = ("size", "tolerance", "crt")

# The file types of a folder sequence (SequenceOptions.format).
SEQUENCE_FORMATS = ("png", "svg", "hpgl", "gcode")


@dataclass(frozen=True)
class Writer:
    """A registered output.

    ``formats`` maps each suffix the writer accepts to the format it then writes, fixed
    here: a writer is given its format and never reads the output's suffix again.
    ``picked_by`` are the suffixes that choose it when no writer is named. ``options`` is
    its options' class and ``build`` makes them from the command line's ``flags``;
    ``write`` and ``check`` (refusals made before any work) take a ``WriteJob``. ``label``
    is what the studio's export panel shows (None: not offered there)."""

    name: str
    formats: Mapping[str, str]
    options: str
    write: str
    build: str
    picked_by: tuple[str, ...] = ()
    flags: tuple[str, ...] = ()
    holds: Literal["frames", "one frame", "folder"] = "frames"
    description: str = ""
    label: str | None = None
    check: str | None = None

    @property
    def suffixes(self) -> tuple[str, ...]:
        """The suffixes it accepts, the one the studio gives first."""
        return tuple(self.formats)

    def format_of(self, suffix: str) -> str:
        """The format written to a file of ``suffix``; another suffix is refused, naming both."""
        if self.holds == "folder":
            return next(iter(self.formats.values()))
        fmt = self.formats.get(suffix.lower())
        if fmt is None:
            given = f"a {suffix!r} file" if suffix else "a name without suffix"
            raise OptionError(
                f"the {self.name} writer writes {' or '.join(self.formats)}, not {given}; "
                "name the output for it, or choose the writer of that type"
            )
        return fmt


_W = "inbetweener.render.writers:"


def _film(name: str, suffix: str, label: str) -> Writer:
    return Writer(
        name,
        {suffix: name},
        _W + "FilmOptions",
        _W + "write_film",
        _W + "film_options",
        check=_W + "check_film",
        picked_by=(suffix,),
        flags=(*RASTER_FLAGS, "crf"),
        description=f"film, {'H.264' if name == 'mp4' else 'VP9'}",
        label=label,
    )


def _animation(name: str, description: str, label: str | None = None) -> Writer:
    return Writer(
        name,
        {f".{name}": name},
        _W + "AnimationOptions",
        _W + "write_animation",
        _W + "animation_options",
        picked_by=(f".{name}",),
        flags=RASTER_FLAGS,
        description=description,
        label=label,
        check=_W + "check_animation",
    )


def _image(name: str, description: str) -> Writer:
    return Writer(
        name,
        {f".{name}": name},
        _W + "ImageOptions",
        _W + "write_image",
        _W + "image_options",
        picked_by=(f".{name}",),
        flags=RASTER_FLAGS,
        holds="one frame",
        description=description,
    )


def _plotter(name: str, formats: Mapping[str, str], description: str, label: str) -> Writer:
    return Writer(
        name,
        formats,
        _W + "PlotterOptions",
        _W + "write_plotter",
        _W + "plotter_options",
        picked_by=() if name == "plotter-svg" else tuple(formats),
        flags=(*PLOTTER_FLAGS, "plotter_layers") if name == "plotter-svg" else PLOTTER_FLAGS,
        description=description,
        label=label,
    )


def _sheet(name: str, description: str, label: str) -> Writer:
    return Writer(
        name,
        {".png": "png", ".svg": "svg"},
        _W + "SheetOptions",
        _W + "write_sheet",
        _W + "sheet_options",
        flags=("size", "tolerance"),
        description=description,
        label=label,
        check=_W + "check_sheet",
    )


WRITERS: dict[str, Writer] = {
    w.name: w
    for w in (
        _film("mp4", ".mp4", "Film (MP4, H.264)"),
        _film("webm", ".webm", "Film (WebM, VP9)"),
        _animation("gif", "animated GIF", "Animated GIF"),
        _animation("apng", "animated PNG"),
        _animation("webp", "animated WebP"),
        _image("png", "one frame, pixels"),
        _image("svg", "one frame, vector"),
        _plotter("hpgl", {".hpgl": "hpgl", ".plt": "hpgl"}, "HPGL", "Plotter, HPGL"),
        _plotter("gcode", {".gcode": "gcode", ".nc": "gcode"}, "G-code", "Plotter, G-code"),
        _plotter("plotter-svg", {".svg": "svg"}, "plotter SVG, mm", "Plotter SVG (mm)"),
        _sheet("contact", "contact sheet", "Contact sheet (PNG)"),
        _sheet("onion", "onion-skin sheet", "Onion-skin sheet (PNG)"),
        Writer(
            "lottie",
            {".lottie": "dotlottie", ".json": "json"},
            "inbetweener.render.lottie:LottieOptions",  # imported only for Lottie
            _W + "write_lottie",
            _W + "lottie_options",
            picked_by=(".lottie",),
            flags=("size", "tolerance"),
            description="Lottie animation",
            check=_W + "check_lottie",
        ),
        Writer(
            "sequence",
            {"": "folder"},
            _W + "SequenceOptions",
            _W + "write_sequence",
            _W + "sequence_options",
            flags=(*RASTER_FLAGS, *PLOTTER_FLAGS),
            holds="folder",
            description="one file per frame",
            check=_W + "check_sequence",
        ),
    )
}


# -- shot kinds --------------------------------------------------------------------------


@dataclass(frozen=True)
class ShotKind:
    """A kind of shot: its pydantic model and its compiler (references), its label, and
    what the studio needs to edit it: the least ``frames``, whether a shot may be switched
    to and from it (``switchable``), and the ``template`` of a new shot of the kind (None:
    not offered by "Add a shot"; ``"$drawing"`` and ``"$other"`` stand for the drawing
    selected and another one)."""

    name: str
    label: str
    model: str
    compiler: str
    min_frames: int = 1
    switchable: bool = False
    template: Mapping[str, Any] | None = field(default=None, hash=False)


_M = "inbetweener.scene.model:"

SHOT_KINDS: dict[str, ShotKind] = {
    k.name: k
    for k in (
        ShotKind(
            "type1",
            "Type I",
            _M + "Type1Shot",
            "inbetweener.scene.shots_keys:compile_type1",
            min_frames=2,
            switchable=True,
            template={
                "kind": "type1",
                "keys": ["$drawing", "$other"],
                "frames": 13,
                "timing": {"ease": "in_out", "family": "sine"},
            },
        ),
        ShotKind(
            "type2",
            "Type II",
            _M + "Type2Shot",
            "inbetweener.scene.shots_keys:compile_type2",
            min_frames=2,
            switchable=True,
            template={"kind": "type2", "drawing": "$drawing", "frames": 13, "parts": []},
        ),
        ShotKind(
            "hold",
            "Hold",
            _M + "HoldShot",
            "inbetweener.scene.shots_keys:compile_hold",
            switchable=True,
            template={"kind": "hold", "drawing": "$drawing", "frames": 6},
        ),
        ShotKind(
            "analog",
            "Analog figure",
            _M + "AnalogShot",
            "inbetweener.scene.shots_figures:compile_analog",
            template={
                "kind": "analog",
                "figure": "obaq",
                "frames": 24,
                "place": {"x": 320, "y": 250, "scale": 90},
            },
        ),
        ShotKind(
            "turn",
            "Turning head",
            _M + "TurnShot",
            "inbetweener.scene.shots_figures:compile_turn",
        ),
    )
}


# -- curve generators --------------------------------------------------------------------


@dataclass(frozen=True)
class CurveGenerator:
    """A way to draw each segment P1 -> P2 of a stroke on its tangent control Q (SPEC 2, 3).

    ``rows`` names the function that lays out its samples, ``(segments, triangles,
    tolerance) -> rows`` in :mod:`inbetweener.core.smooth` (None: no curve, the points joined
    by straight lines). ``shares_tangents``: drawn on the triangles of
    :func:`inbetweener.core.joints.shared_triangles`, one tangent direction at each smooth
    joint, whose tangent lines must meet ``front`` segment lengths in front of each end (a
    reference; None: joints.py's own). ``fades`` says what it blends so that the curve moves
    continuously as a point is dragged through one of its rules. ``offered``: among the
    choices of the command line, the studio and the scene files' styles (``polyline`` is for
    drawings that are already dense samples of a curve, analog figures and turned heads).
    ``summary`` is the line the command line's help and the studio show, ``spec`` where the
    method is written down."""

    name: str
    summary: str
    rows: str | None
    spec: str
    shares_tangents: bool = False
    front: str | None = None
    fades: str = ""
    offered: bool = True


_S = "inbetweener.core.smooth:"

CURVES: dict[str, CurveGenerator] = {
    c.name: c
    for c in (
        CurveGenerator(
            "analog",
            "the paper's analog circuit response",
            "inbetweener.core.smooth_analog:rows_analog",
            "SPEC 3; core/curves.py analog_curve",
        ),
        CurveGenerator(
            "analog_smooth",
            "the analog response with one tangent shared at every smooth point",
            "inbetweener.core.smooth_analog:rows_analog",
            "SPEC 3 (beyond the paper); core/joints.py shared_triangles",
            shares_tangents=True,
            fades="a segment between one control triangle and two (drawn both ways, blended)",
        ),
        CurveGenerator(
            "analog_landed",
            "analog_smooth, landing on each point by a parabola instead of the response's hook",
            "inbetweener.core.smooth_landed:rows_landed",
            "SPEC 3 (beyond the paper); core/curves.py landed_weights",
            shares_tangents=True,
            front="inbetweener.core.joints:LANDED_FRONT",
            fades="a segment between one control triangle and two (drawn both ways, blended)",
        ),
        CurveGenerator(
            "quadratic",
            "the parabola on Q, a quadratic Bezier P1 Q P2",
            "inbetweener.core.smooth_cubic:rows_quadratic",
            "SPEC 2-3 (beyond the paper)",
        ),
        CurveGenerator(
            "cubic",
            "a cubic Hermite curve on Q, tangent-continuous at smooth points",
            "inbetweener.core.smooth_cubic:rows_cubic",
            "SPEC 3 (beyond the paper)",
            fades="the shared tangent at a hairpin joint, into each segment's own",
        ),
        CurveGenerator(
            "catmull_rom",
            "a uniform Catmull-Rom spline through each smooth run",
            "inbetweener.core.smooth_cubic:rows_catmull_rom",
            "SPEC 3 (beyond the paper)",
        ),
        CurveGenerator(
            "polyline",
            "straight lines between the points",
            None,
            "none (drawings that are dense samples already)",
            offered=False,
        ),
    )
}
# The generators offered wherever one is chosen (the command line, the studio, scene styles).
CURVE_NAMES: tuple[str, ...] = tuple(c.name for c in CURVES.values() if c.offered)
# The generator used where none is named: the paper's analog response with one tangent
# shared at every smooth point, landing on each point without the response's hook (no turn
# where the animator marked a point smooth, at the scale a person sees); the paper's own is
# one word away, "analog".
DEFAULT_CURVE = "analog_landed"


def curve_generator(name: str) -> CurveGenerator:
    """The record of the generator ``name``; another name is refused, naming the choices."""
    generator = CURVES.get(name) if isinstance(name, str) else None
    if generator is None:
        raise OptionError(
            f"method: unknown method {name!r}; expected one of {', '.join(CURVE_NAMES)}"
        )
    return generator
