"""Command-line argument types: sizes, frame ranges, papers and rates, parsed once, here.

Each is a click parameter type (as vpype's length and page-size types are): a bad value is
a usage error naming the option, with exit code 2, before any work starts.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, TypeVar

import click

from ..limits import MAX_SCENE_FRAMES, MAX_SIDE
from ..records import FLAGS, Flag

__all__ = [
    "FPS",
    "FRAMES",
    "PAPER",
    "SIZE",
    "TOLERANCE",
    "FrameRange",
    "flag_option",
    "frame_indices",
    "tolerance_type",
    "turn_option",
]


class SizeType(click.ParamType):  # type: ignore[type-arg]
    """WIDTHxHEIGHT in pixels, e.g. 1280x720."""

    name = "WIDTHxHEIGHT"

    def convert(self, value: Any, param: Any, ctx: Any) -> tuple[int, int]:
        if isinstance(value, tuple):
            return value
        try:
            w_text, h_text = str(value).lower().replace("×", "x").split("x")
            w, h = int(w_text), int(h_text)
        except ValueError:
            self.fail(f"expected WIDTHxHEIGHT such as 1280x720, got {value!r}", param, ctx)
        if w < 1 or h < 1:
            self.fail(f"width and height must be at least 1 pixel, got {value}", param, ctx)
        if w > MAX_SIDE or h > MAX_SIDE:
            self.fail(f"{value} is too large; each side may be at most {MAX_SIDE}", param, ctx)
        return w, h


FrameRange = tuple[int, int]  # frames A-B, 1-based and inclusive, as render farms count them


def frame_indices(frames: FrameRange, count: int) -> range:
    """The 0-based indices of a range of 1-based frames, within ``count`` frames.

    A range that ends past the last frame is cut there, with a warning naming what is taken
    (a render farm's last chunk may be shorter); one that starts past it is refused."""
    a, b = frames
    if a > count:
        raise click.BadParameter(
            f"{a}-{b} starts past the end; the scene has {count} frames", param_hint="'--frames'"
        )
    if b > count:
        click.echo(
            f"warning: --frames {a}-{b}: the scene has {count} frames; taking {a}-{count}",
            err=True,
        )
    return range(a - 1, min(b, count))


class FrameRangeType(click.ParamType):  # type: ignore[type-arg]
    name = "A-B"

    def convert(self, value: Any, param: Any, ctx: Any) -> FrameRange:
        if isinstance(value, tuple):
            return value
        text = str(value).strip()
        try:
            if "-" in text[1:]:
                a_text, b_text = text.split("-", 1)
                a, b = int(a_text), int(b_text)
            else:
                a = b = int(text)
        except ValueError:
            self.fail(f"expected A-B such as 1-120, or one frame N, got {value!r}", param, ctx)
        if a < 1:
            self.fail(f"{text}: {a} is before the first frame; frames count from 1", param, ctx)
        if b < a:
            self.fail(f"{text} is an empty range (it ends before it starts)", param, ctx)
        if b > MAX_SCENE_FRAMES:
            self.fail(
                f"{text} goes past {MAX_SCENE_FRAMES:,} frames, the most a scene has", param, ctx
            )
        return (a, b)


class PaperType(click.ParamType):  # type: ignore[type-arg]
    """A paper size by name (the plotters' data file lists them)."""

    name = "PAPER"

    def convert(self, value: Any, param: Any, ctx: Any) -> str:
        # Read from the data file itself: the plotter backend is imported only to plot (and
        # importlib.resources costs more start-up time than this plain path).
        import json
        import os

        data = os.path.join(os.path.dirname(os.path.dirname(__file__)), "data", "plotters.json")
        with open(data, encoding="utf-8") as f:
            papers = json.load(f)["papers"]
        if str(value).lower() not in papers:
            self.fail(f"unknown paper {value!r}; expected one of {', '.join(papers)}", param, ctx)
        return str(value).lower()


class RateType(click.ParamType):  # type: ignore[type-arg]
    """A finite rate, within the records' MIN_FPS and MAX_FPS (as everywhere a rate is given)."""

    name = "FPS"

    def convert(self, value: Any, param: Any, ctx: Any) -> float:
        from ..records import MAX_FPS, MIN_FPS

        try:
            v = float(value)
        except (TypeError, ValueError):
            self.fail(f"expected a number, got {value!r}", param, ctx)
        if not (math.isfinite(v) and MIN_FPS <= v <= MAX_FPS):
            self.fail(f"expected a rate from {MIN_FPS:g} to {MAX_FPS:g}, got {value}", param, ctx)
        return v


class FiniteRange(click.FloatRange):
    """A float in [low, high]; NaN is refused too (it compares false with both ends)."""

    def convert(self, value: Any, param: Any, ctx: Any) -> Any:
        v = super().convert(value, param, ctx)
        if isinstance(v, float) and math.isnan(v):
            self.fail(f"expected a number from {self.min:g} to {self.max:g}, got nan", param, ctx)
        return v


def tolerance_type(low: float, high: float) -> FiniteRange:
    """A finite float in [low, high]."""
    return FiniteRange(min=low, max=high)


SIZE = SizeType()
FRAMES = FrameRangeType()
PAPER = PaperType()
FPS = RateType()


F = TypeVar("F", bound=Callable[..., Any])


def flag_option(flag: Flag, *, help: str | None = None, also: str = "") -> Callable[[F], F]:
    """The click option a flag's record declares (its help may be said for the command, or
    followed by ``also``: which writers read it)."""
    kinds: dict[str, Any] = {"size": SIZE, "paper": PAPER, "text": click.STRING}
    extra: dict[str, Any] = {}
    if flag.type == "flag":
        extra.update(is_flag=True, default=bool(flag.default))
    elif flag.type == "choice":
        extra["type"] = click.Choice(list(flag.choices))
    elif flag.type == "float":
        assert flag.range is not None
        extra["type"] = tolerance_type(*flag.range)
    elif flag.type == "int":
        assert flag.range is not None
        extra["type"] = click.IntRange(int(flag.range[0]), int(flag.range[1]))
    else:
        extra["type"] = kinds[flag.type]
    if flag.default is not None and flag.type != "flag":
        extra.update(default=flag.default, show_default=True)
    text = (help or flag.help) + (f" {also}" if also else "")
    option: Callable[[F], F] = click.option(*flag.decls, help=text, **extra)
    return option


TOLERANCE = flag_option(FLAGS["tolerance"])


def turn_option(*, needs: str, first: str) -> Callable[[F], F]:
    """``--turn DEGREES``, of the keys matched up to a similarity (``align --auto``,
    ``import --scene``): ``needs`` is the flag it goes with, ``first`` the drawing the turn
    is measured from."""
    option: Callable[[F], F] = click.option(
        "--turn", type=click.FloatRange(-360, 360), default=None, metavar="DEGREES",
        help=f"With {needs}: of the matches that fit about as well (a symmetric figure "
        f"turned), take the one nearest this turn from {first} (default: the smallest).",
    )  # fmt: skip
    return option
