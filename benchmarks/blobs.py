"""The output benchmarks' shot, written for inbetweener, Synfig and manim alike.

Seven closed outlines of 20 points each, filled and inked 6 pixels wide on a white ground,
turn and travel across a 1920x1080 picture. inbetweener gets a Type I scene (two keys,
curved paths); Synfig gets a .sif file whose vertices and tangents are animated linearly
between the same two keys (a region and an outline layer per shape over a solid white
layer); manim gets a scene of the same outlines as smooth closed VMobjects, filled and
stroked, moved by ``Transform`` to the second key. Linear vertex motion shrinks a turning
shape midway, so Synfig's and manim's shapes cover somewhat less of the picture than ours
mid-shot: if anything this favours them.
"""

from __future__ import annotations

import math
from typing import Any

W, H = 1920, 1080
POINTS = 20
SHAPES = 7
FILL = "#e4572e"
INK = "#1a1a1a"
INK_WIDTH = 6

Point = tuple[float, float]


def blob(cx: float, cy: float, r: float, k: int) -> list[Point]:
    return [(cx + r * (1 + 0.18 * math.sin(3 * a + k)) * math.cos(a),
             cy + r * (1 + 0.18 * math.sin(3 * a + k)) * math.sin(a))
            for a in (2 * math.pi * i / POINTS for i in range(POINTS))]  # fmt: skip


def outlines(moved: bool) -> list[list[Point]]:
    """The seven shapes at the first key, or turned and moved at the second."""
    out = []
    for k in range(SHAPES):
        pts = blob(180 + 260 * k, 420, 95, k)
        if moved:
            turn = 0.9 + 0.1 * k
            c, s = math.cos(turn), math.sin(turn)
            ox, oy = 180 + 260 * k, 420
            pts = [
                (ox + 40 + c * (x - ox) - s * (y - oy), oy + 260 + s * (x - ox) + c * (y - oy))
                for x, y in pts
            ]
        out.append(pts)
    return out


def scene_doc(frames: int, fps: float = 24) -> dict[str, Any]:
    """The inbetweener scene: ``frames`` frames from the first key to the second."""

    def rows(shapes: list[list[Point]]) -> list[list[Any]]:
        out: list[list[Any]] = []
        for pts in shapes:
            for i, (x, y) in enumerate(pts):
                kind = "start" if i == 0 else "end" if i == POINTS - 1 else "smooth"
                out.append([x, y, kind])
        return out

    a, b = outlines(False), outlines(True)
    parts = []
    paths = {}
    for k in range(SHAPES):
        first = POINTS * k
        parts.append(
            {
                "first": first,
                "last": first + POINTS - 1,
                "tip": first + POINTS // 2,
                "base": first,
                "tip_path": f"t{k}",
                "base_path": f"b{k}",
            }
        )
        for name, i in ((f"t{k}", POINTS // 2), (f"b{k}", 0)):
            p0, p1 = a[k][i], b[k][i]
            mid = ((p0[0] + p1[0]) / 2 + 60, (p0[1] + p1[1]) / 2 - 80)
            paths[name] = {"points": [[*p0, "start"], [*mid, "smooth"], [*p1, "end"]]}
    return {
        "canvas": {"width": W, "height": H, "fps": fps, "background": "#ffffff"},
        "styles": {"blob": {"width": INK_WIDTH, "color": INK, "fill": FILL}},
        "drawings": {
            "a": {"points": rows(a), "closed": list(range(SHAPES)), "style": "blob"},
            "b": {"points": rows(b), "closed": list(range(SHAPES)), "style": "blob"},
        },
        "paths": paths,
        "shots": [{"kind": "type1", "keys": ["a", "b"], "frames": frames, "parts": parts}],
    }


def _rgb(hex_colour: str) -> tuple[float, float, float]:
    h = hex_colour.lstrip("#")
    r, g, b = (int(h[i : i + 2], 16) / 255 for i in (0, 2, 4))
    return r, g, b


def synfig_doc(frames: int) -> str:
    """The same shot for Synfig 1.4+: vertices and tangents animated from frame 0 to the
    last, a region and an outline layer per shape over a solid white layer.

    Synfig units here are 120 pixels, origin at the centre, y up. A Synfig tangent is three
    times the Bézier handle; Catmull-Rom handles ((next - previous) / 6) make smooth
    closed curves through the points. The file's gamma is 1, so colours are as written.
    """
    last = frames - 1

    def unit(p: Point) -> Point:
        return (p[0] - W / 2) / 120.0, (H / 2 - p[1]) / 120.0

    def vec(p: Point) -> str:
        return f"<vector><x>{p[0]:.6f}</x><y>{p[1]:.6f}</y></vector>"

    def animated(p0: Point, p1: Point) -> str:
        return (
            '<animated type="vector">'
            f'<waypoint time="0f" before="linear" after="linear">{vec(p0)}</waypoint>'
            f'<waypoint time="{last}f" before="linear" after="linear">{vec(p1)}</waypoint>'
            "</animated>"
        )

    def tangent(pts: list[Point], i: int) -> Point:
        (px, py), (nx, ny) = unit(pts[i - 1]), unit(pts[(i + 1) % POINTS])
        return (nx - px) / 2, (ny - py) / 2

    def colour(hex_colour: str) -> str:
        r, g, b = _rgb(hex_colour)
        return f"<color><r>{r:.6f}</r><g>{g:.6f}</g><b>{b:.6f}</b><a>1</a></color>"

    layers = [
        '<layer type="SolidColor" active="true" version="0.1">'
        f'<param name="color">{colour("#ffffff")}</param></layer>'
    ]
    for a, b in zip(outlines(False), outlines(True), strict=True):
        entries = []
        for i in range(POINTS):
            t = animated(tangent(a, i), tangent(b, i))
            entries.append(
                '<entry><composite type="bline_point">'
                f"<point>{animated(unit(a[i]), unit(b[i]))}</point>"
                '<width><real value="1.0"/></width><origin><real value="0.5"/></origin>'
                '<split><bool value="false"/></split>'
                '<split_radius><bool value="true"/></split_radius>'
                '<split_angle><bool value="false"/></split_angle>'
                f"<t1>{t}</t1><t2>{t}</t2></composite></entry>"
            )
        bline = '<bline type="bline_point" loop="true">' + "".join(entries) + "</bline>"
        layers.append(
            '<layer type="region" active="true" version="0.1">'
            f'<param name="color">{colour(FILL)}</param>'
            f'<param name="bline">{bline}</param></layer>'
        )
        layers.append(
            '<layer type="outline" active="true" version="0.2">'
            f'<param name="color">{colour(INK)}</param>'
            f'<param name="width"><real value="{INK_WIDTH / 120:.6f}"/></param>'
            f'<param name="bline">{bline}</param></layer>'
        )
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<canvas version="1.2" width="{W}" height="{H}" xres="2834.645752" '
        'yres="2834.645752" gamma-r="1.000000" gamma-g="1.000000" gamma-b="1.000000" '
        f'view-box="{-W / 240} {H / 240} {W / 240} {-H / 240}" antialias="1" fps="24" '
        f'begin-time="0f" end-time="{last}f" bgcolor="1 1 1 1">\n'
        + "\n".join(layers)
        + "\n</canvas>\n"
    )


def manim_script(frames: int, fps: int = 24) -> str:
    """The same shot for manim (Cairo renderer): one smooth closed VMobject per shape,
    filled and stroked, transformed from the first key to the second over ``frames``
    frames. Run: manim render -qh --fps 24 --format mp4 script.py Blobs (-qh: 1920x1080)."""
    a = [[((x - W / 2) / (W / 2) * 7.111111, (H / 2 - y) / (H / 2) * 4.0) for x, y in s]
         for s in outlines(False)]  # fmt: skip
    b = [[((x - W / 2) / (W / 2) * 7.111111, (H / 2 - y) / (H / 2) * 4.0) for x, y in s]
         for s in outlines(True)]  # fmt: skip
    # manim's frame is 14.22 x 8 units at 16:9; its stroke width 1 is 1/100 of a unit
    # at the default frame, i.e. 1.35 pixels at 1080p: 6 pixels are about 4.44.
    return f'''from manim import *

A = {a!r}
B = {b!r}
config.background_color = "#ffffff"


def shape(points):
    m = VMobject(fill_color="{FILL}", fill_opacity=1, stroke_color="{INK}",
                 stroke_width={INK_WIDTH / 1.35:.3f})
    m.set_points_smoothly([[x, y, 0] for x, y in points + points[:1]])
    return m


class Blobs(Scene):
    def construct(self):
        shapes = [shape(p) for p in A]
        self.add(*shapes)
        self.play(*[Transform(s, shape(p)) for s, p in zip(shapes, B)],
                  run_time={frames / fps!r}, rate_func=linear)
'''
