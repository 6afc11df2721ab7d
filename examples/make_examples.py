"""Writes the bundled example scenes (run: python examples/make_examples.py).

The scenes are plain JSON files in this folder; this script is how their points were
laid out (a drawing tablet would give the same kind of data). Coordinates are pixels,
y pointing down. Files are written one point per line, so they read and diff well.
"""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path
from typing import Any

from inbetweener.formats.jsonio import dumps_readable

HERE = Path(__file__).parent
Row = list[Any]


def ring(cx: float, cy: float, rx: float, ry: float, n: int, *, start: float = -90.0) -> list[Row]:
    """A closed stroke of n points on an ellipse, starting at angle ``start`` (degrees)."""
    rows: list[Row] = []
    for i in range(n):
        a = math.radians(start + 360.0 * i / n)
        kind = "start" if i == 0 else "end" if i == n - 1 else "smooth"
        rows.append([round(cx + rx * math.cos(a), 2), round(cy + ry * math.sin(a), 2), kind])
    return rows


def stroke(points: list[tuple[float, float]], kinds: str = "") -> list[Row]:
    """An open stroke; ``kinds`` gives c for corner at inner points (s for smooth)."""
    rows: list[Row] = []
    for i, (x, y) in enumerate(points):
        if i == 0:
            kind = "start"
        elif i == len(points) - 1:
            kind = "end"
        else:
            kind = "corner" if i - 1 < len(kinds) and kinds[i - 1] == "c" else "smooth"
        rows.append([round(x, 2), round(y, 2), kind])
    return rows


def arm(shoulder: tuple[float, float], upper: float, fore: float) -> list[Row]:
    """A bent arm (5 points) ending at the wrist, then a round hand (8 points, closed)."""
    sx, sy = shoulder
    a1, a2 = math.radians(upper), math.radians(fore)
    ex, ey = sx + 34 * math.cos(a1), sy + 34 * math.sin(a1)
    wx, wy = ex + 30 * math.cos(a2), ey + 30 * math.sin(a2)
    pts = [
        (sx, sy),
        (sx + 17 * math.cos(a1) - 2 * math.sin(a1), sy + 17 * math.sin(a1) + 2 * math.cos(a1)),
        (ex, ey),
        (ex + 15 * math.cos(a2), ey + 15 * math.sin(a2)),
        (wx, wy),
    ]
    hx, hy = wx + 9 * math.cos(a2), wy + 9 * math.sin(a2)
    return stroke(pts) + ring(hx, hy, 10, 10, 8, start=math.degrees(a2) + 180)


def character(x0: float, pose: tuple[float, float]) -> tuple[list[Row], dict[str, str], dict]:
    """Pip: head, eyes, mouth, body, legs, a still arm, and the waving arm last."""
    rows: list[Row] = []
    strokes: dict[str, str] = {}
    marks: dict[str, int] = {}

    def add(name: str, part: list[Row], style: str | None = None) -> None:
        marks[name] = len(rows)
        if style:
            strokes[str(sum(1 for r in rows if r[2] == "start"))] = style
        rows.extend(part)

    add("head", ring(x0, 196, 52, 48, 12), "skin")
    add("eye_l", ring(x0 - 18, 188, 6, 9, 8), "pupil")
    add("eye_r", ring(x0 + 18, 188, 6, 9, 8), "pupil")
    add("mouth", stroke([(x0 - 20, 214), (x0 - 8, 225), (x0 + 8, 225), (x0 + 20, 214)]))
    body = [
        (x0, 246),
        (x0 + 24, 258),
        (x0 + 36, 296),
        (x0 + 30, 332),
        (x0, 342),
        (x0 - 30, 332),
        (x0 - 36, 296),
        (x0 - 24, 258),
    ]
    add(
        "body",
        [
            [
                round(x, 2),
                round(y, 2),
                "start" if i == 0 else "end" if i == len(body) - 1 else "smooth",
            ]
            for i, (x, y) in enumerate(body)
        ],
        "shirt",
    )
    add("leg_l", stroke([(x0 - 14, 338), (x0 - 17, 370), (x0 - 19, 400), (x0 - 44, 402)], "sc"))
    add("leg_r", stroke([(x0 + 14, 338), (x0 + 17, 370), (x0 + 19, 400), (x0 + 44, 402)], "sc"))
    add("arm_l", stroke([(x0 - 30, 268), (x0 - 52, 296), (x0 - 60, 326)]))
    add("arm_r", arm((x0 + 30, 268), *pose))
    return rows, strokes, marks


def closed_indices(rows: list[Row]) -> list[int]:
    """Which strokes are loops: the rings (they have 6+ points and no corner)."""
    out, s, first = [], -1, 0
    for i, (_, _, kind) in enumerate(rows):
        if kind == "start":
            s, first = s + 1, i
        if kind == "end":
            n = i - first + 1
            xs = rows[first][:2], rows[i][:2]
            span = math.dist(*xs)
            if n >= 6 and span < 40 and all(r[2] != "corner" for r in rows[first : i + 1]):
                out.append(s)
    return out


def hop(a: tuple[float, float], b: tuple[float, float], height: float) -> list[Row]:
    mx, my = (a[0] + b[0]) / 2, min(a[1], b[1]) - height
    return stroke([a, (mx, my), b])


def wave_scene() -> dict[str, Any]:
    poses = {"down": (50.0, 78.0), "up_left": (0.0, -100.0), "up_right": (-10.0, -55.0)}
    xs = {"down": 150.0, "up_left": 310.0, "up_right": 470.0}
    drawings: dict[str, Any] = {}
    marks: dict[str, dict[str, int]] = {}
    rows_of: dict[str, list[Row]] = {}
    for name in ("down", "up_left", "up_right"):
        rows, stroke_styles, mk = character(xs[name], poses[name])
        rows_of[name], marks[name] = rows, mk
        drawings[name] = {
            "points": rows,
            "closed": closed_indices(rows),
            "style": "ink",
            "stroke_styles": stroke_styles,
        }
    order = ["down", "up_left", "up_right"]
    n = len(rows_of["down"])
    top, foot = 0, marks["down"]["leg_l"] + 3
    shoulder, wrist = marks["down"]["arm_r"], marks["down"]["arm_r"] + 4
    paths: dict[str, Any] = {}
    for t in range(2):
        a, b = rows_of[order[t]], rows_of[order[t + 1]]
        paths[f"head_{t}"] = {"points": hop(tuple(a[top][:2]), tuple(b[top][:2]), 60)}
        paths[f"feet_{t}"] = {"points": hop(tuple(a[foot][:2]), tuple(b[foot][:2]), 60)}
        # The arm's paths are drawn relative to the body, where it stands in the first key.
        dx = b[top][0] - a[top][0]
        sx, sy = a[shoulder][:2]
        w0 = (a[wrist][0] - sx, a[wrist][1] - sy)
        w1 = (b[wrist][0] - dx - sx, b[wrist][1] - sy)
        r0, r1 = math.hypot(*w0), math.hypot(*w1)
        t0, t1 = math.atan2(w0[1], w0[0]), math.atan2(w1[1], w1[0])
        if t1 - t0 > math.pi:
            t1 -= 2 * math.pi
        arc = [
            (
                sx + (r0 + (r1 - r0) * k / 4) * math.cos(t0 + (t1 - t0) * k / 4),
                sy + (r0 + (r1 - r0) * k / 4) * math.sin(t0 + (t1 - t0) * k / 4),
            )
            for k in range(5)
        ]
        paths[f"wrist_{t}"] = {"points": stroke(arc)}
        paths[f"shoulder_{t}"] = {"points": stroke([(sx, sy), (sx, sy)])}
    return {
        "format": "inbetweener/scene",
        "version": 2,
        "canvas": {"width": 640, "height": 480, "fps": 12, "background": "#fdf6e3"},
        "styles": {
            "ink": {"width": 4, "color": "#2b2118"},
            "skin": {"width": 4, "color": "#2b2118", "fill": "#ffe0bd"},
            "shirt": {"width": 4, "color": "#2b2118", "fill": "#e4572e"},
            "pupil": {"width": 2, "color": "#2b2118", "fill": "#2b2118"},
        },
        "drawings": drawings,
        "paths": paths,
        "layers": [
            {
                "name": "pip",
                "shots": [
                    {"kind": "hold", "drawing": "down", "frames": 4},
                    {
                        "kind": "type1",
                        "keys": order,
                        "frames": 13,
                        "timing": {"ease": "in_out", "family": "sine"},
                        "parts": [
                            {
                                "first": 0,
                                "last": n - 1,
                                "tip": top,
                                "base": foot,
                                "tip_path": ["head_0", "head_1"],
                                "base_path": ["feet_0", "feet_1"],
                            },
                            {
                                "first": shoulder,
                                "last": n - 1,
                                "tip": wrist,
                                "base": shoulder,
                                "tip_path": ["wrist_0", "wrist_1"],
                                "base_path": ["shoulder_0", "shoulder_1"],
                                "parent": 0,
                            },
                        ],
                    },
                    {"kind": "hold", "drawing": "up_right", "frames": 6},
                ],
            }
        ],
    }


def bird(cx: float, cy: float) -> tuple[list[Row], dict[str, str]]:
    body = stroke(
        [
            (cx - 40, cy),
            (cx - 20, cy - 16),
            (cx + 12, cy - 18),
            (cx + 34, cy - 6),
            (cx + 30, cy + 8),
            (cx + 4, cy + 16),
            (cx - 26, cy + 10),
        ]
    )
    body[-1][2] = "end"
    wing = stroke(
        [
            (cx - 12, cy - 12),
            (cx - 16, cy - 34),
            (cx - 4, cy - 50),
            (cx + 8, cy - 40),
            (cx + 12, cy - 16),
        ],
        "csss",
    )
    eye = ring(cx + 20, cy - 6, 3.5, 3.5, 8)
    beak = stroke([(cx + 33, cy - 9), (cx + 50, cy - 1), (cx + 31, cy + 5)], "c")
    tail = stroke(
        [
            (cx - 38, cy - 2),
            (cx - 58, cy - 14),
            (cx - 52, cy + 1),
            (cx - 58, cy + 14),
            (cx - 36, cy + 6),
        ],
        "ccc",
    )
    rows = body + wing + eye + beak + tail
    return rows, {"0": "feathers", "1": "wing", "2": "pupil", "3": "beak", "4": "feathers"}


def glide_scene() -> dict[str, Any]:
    rows, stroke_styles = bird(0.0, 0.0)

    def curve(u: float) -> tuple[float, float]:
        return (-60 + 760 * u, 260 - 130 * math.sin(2 * math.pi * u) * (1 - 0.3 * u))

    # Arc-length samples of the flight curve: the bird keeps its size along the way.
    fine = [curve(k / 4000) for k in range(4001)]
    arc = [0.0]
    for p, q in itertools.pairwise(fine):
        arc.append(arc[-1] + math.dist(p, q))

    def at(s: float) -> tuple[float, float]:
        s = min(max(s, 0.0), arc[-1])
        k = min(range(len(arc) - 1), key=lambda i: abs(arc[i] - s))
        return fine[k]

    frames, length = 48, 60.0
    total = arc[-1] - length
    base = [at(total * j / (frames - 1)) for j in range(frames)]
    tip = [at(total * j / (frames - 1) + length) for j in range(frames)]
    return {
        "format": "inbetweener/scene",
        "version": 2,
        "canvas": {"width": 640, "height": 480, "fps": 24, "background": "#e8f4fa"},
        "styles": {
            "ink": {"width": 3, "color": "#1d3557"},
            "feathers": {"width": 3, "color": "#1d3557", "fill": "#a8dadc"},
            "wing": {"width": 3, "color": "#1d3557", "fill": "#457b9d"},
            "pupil": {"width": 1.5, "color": "#1d3557", "fill": "#1d3557"},
            "beak": {"width": 3, "color": "#1d3557", "fill": "#f4a261"},
        },
        "drawings": {
            "bird": {
                "points": rows,
                "closed": [0, 1, 2, 4],
                "style": "ink",
                "stroke_styles": stroke_styles,
            }
        },
        "paths": {"tail": {"points": stroke(base)}, "beak": {"points": stroke(tip)}},
        "layers": [
            {
                "name": "bird",
                "shots": [
                    {
                        "kind": "type2",
                        "drawing": "bird",
                        "frames": frames,
                        "timing": "read_points",
                        "parts": [
                            {
                                "first": 0,
                                "last": len(rows) - 1,
                                "tip": [length / 2, 0.0],
                                "base": [-length / 2, 0.0],
                                "tip_path": "beak",
                                "base_path": "tail",
                            }
                        ],
                    }
                ],
            }
        ],
    }


def figure10_scene() -> dict[str, Any]:
    """The paper's Figure 10 as the paper has it: one analog segment from P1 to P2 changing
    its shape inside its tangent triangle as the tangents T1 and T2 change. The segment is
    the circuit's response (the ``response`` curve of the analog computer); the tangent
    angles at P1 and P2 are two pots, turned from frame to frame."""
    # Q is where the tangent at P1 = (-1, 0), leaving at ``leave`` degrees above the chord,
    # meets the tangent at P2 = (1, 0), arriving at ``arrive`` degrees.
    u = "2 * sin(radians(arrive)) / sin(radians(leave + arrive))"
    qx, qy = f"-1 + {u} * cos(radians(leave))", f"{u} * sin(radians(leave))"
    dot = {"kind": "circle", "params": {"r": 0.035}, "style": "point"}
    figure = {
        "name": "figure10",
        "description": (
            "The paper's Figure 10: one analog segment from P1 to P2 inside its tangent "
            "triangle; the pots leave and arrive are the tangents' angles at P1 and P2. The "
            "segment is the response curve, its samples spread by flatness as a drawing's "
            "analog curves are, and its last one exactly on P2."
        ),
        "pots": {
            "leave": {"range": [5, 85], "default": 45},
            "arrive": {"range": [5, 85], "default": 45},
        },
        "styles": {
            "curve": {"width": 3.5, "color": "#c0392b"},
            "tangent": {"width": 1.5, "color": "#5d6d7e"},
            "chord": {"width": 1, "color": "#aab7b8"},
            "point": {"width": 1.5, "color": "#1b2631", "fill": "#1b2631"},
            "q": {"width": 1.5, "color": "#1b2631", "fill": "#ffffff"},
        },
        "curves": [
            {
                "name": "chord",
                "kind": "line",
                "params": {"x0": -1, "y0": 0, "x1": 1, "y1": 0},
                "style": "chord",
            },
            {
                "name": "T1",
                "kind": "line",
                "params": {"x0": -1, "y0": 0, "x1": qx, "y1": qy},
                "style": "tangent",
            },
            {
                "name": "T2",
                "kind": "line",
                "params": {"x0": qx, "y0": qy, "x1": 1, "y1": 0},
                "style": "tangent",
            },
            {
                "name": "segment",
                "kind": "response",
                "samples": 400,
                "style": "curve",
                "params": {"x1": -1, "y1": 0, "qx": qx, "qy": qy, "x2": 1, "y2": 0},
            },
            {**dot, "name": "P1", "transforms": [["move", -1, 0]]},
            {**dot, "name": "P2", "transforms": [["move", 1, 0]]},
            {**dot, "name": "Q", "style": "q", "transforms": [["move", qx, qy]]},
        ],
    }
    leave = [20, 35, 50, 65, 30, 52]
    arrive = [70, 55, 40, 25, 30, 52]
    return {
        "format": "inbetweener/scene",
        "version": 2,
        "canvas": {"width": 640, "height": 400, "fps": 2, "background": "#ffffff"},
        "figures": {"figure10": figure},
        "layers": [
            {
                "name": "segment",
                "shots": [
                    {
                        "kind": "analog",
                        "figure": "figure10",
                        "frames": len(leave),
                        "place": {"x": 320, "y": 340, "scale": 230},
                        "tracks": {
                            "leave": {"keys": [[k, v] for k, v in enumerate(leave)]},
                            "arrive": {"keys": [[k, v] for k, v in enumerate(arrive)]},
                        },
                    }
                ],
            }
        ],
    }


def figure3_scene() -> dict[str, Any]:
    """The paper's Figure 3: how the coordinate transformations of Figure 2 change a grid,
    (a) movement, (b) rotation, (c) expansion and contraction, and the distortions of the
    axes (d) bending and (e) tapering; a pot ``k`` turns each from nothing to full."""
    lines = []
    for v in (-1.0, -2 / 3, -1 / 3, 0.0, 1 / 3, 2 / 3, 1.0):
        v = round(v, 4)
        lines.append(
            {"kind": "line", "samples": 60, "params": {"x0": -1, "y0": v, "x1": 1, "y1": v}}
        )
        lines.append(
            {"kind": "line", "samples": 60, "params": {"x0": v, "y0": -1, "x1": v, "y1": 1}}
        )
    steps = {
        "original": [],
        "movement": [["move", "0.35*k", "0.25*k"]],
        "rotation": [["rotate", "30*k"]],
        "expansion": [["scale", "1 + 0.35*k", "1 - 0.35*k"]],
        "bending": [["bend_x", "0.45*k"]],
        "tapering": [["taper_x", "0.45*k"]],
    }
    figures = {}
    for name, transforms in steps.items():
        figures[f"grid_{name}"] = {
            "name": f"grid_{name}",
            "pots": {"k": {"range": [0, 1], "default": 0}},
            "styles": {"grid": {"width": 2, "color": "#1d3557"}},
            "curves": [
                {**c, "name": f"line {i}", "style": "grid", "transforms": transforms}
                for i, c in enumerate(lines)
            ],
        }
    layers = []
    for i, name in enumerate(steps):
        x, y = 160 + 300 * (i % 3), 160 + 300 * (i // 3)
        layers.append(
            {
                "name": name,
                "shots": [
                    {
                        "kind": "analog",
                        "figure": f"grid_{name}",
                        "frames": 25,
                        "place": {"x": x, "y": y, "scale": 95},
                        "tracks": {
                            "k": {
                                "keys": [[0, 0], [12, 1], [24, 1]],
                                "timing": {"ease": "in_out", "family": "sine"},
                            }
                        },
                    }
                ],
            }
        )
    return {
        "format": "inbetweener/scene",
        "version": 2,
        "canvas": {"width": 920, "height": 620, "fps": 12, "background": "#ffffff"},
        "figures": figures,
        "layers": layers,
    }


def spirals_scene() -> dict[str, Any]:
    """The damped oscillator on its phase plane is a logarithmic spiral (SPEC section 5): with
    a small decrement and many turns it blacks out a disk (Oba-Q's eyeballs); stopped early,
    it draws a thick ring. The pot ``run`` is how long the oscillator has run."""

    def figure(name: str, turns: float) -> dict[str, Any]:
        return {
            "name": name,
            "pots": {"run": {"range": [0, 1], "default": 1}},
            "styles": {"beam": {"width": 2.2, "color": "#111111"}},
            "curves": [
                {
                    "name": "spiral",
                    "kind": "spiral",
                    "samples": 40000,
                    "style": "beam",
                    "params": {"r": 1, "zeta": 0.0025, "turns": f"0.001 + {turns} * run"},
                }
            ],
        }

    shot = {"kind": "analog", "frames": 25, "tracks": {"run": {"keys": [[0, 0], [20, 1]]}}}
    return {
        "format": "inbetweener/scene",
        "version": 2,
        "canvas": {"width": 640, "height": 320, "fps": 12, "background": "#ffffff"},
        "figures": {"disk": figure("disk", 260.0), "ring": figure("ring", 50.0)},
        "layers": [
            {
                "name": "disk",
                "shots": [{**shot, "figure": "disk", "place": {"x": 170, "y": 160, "scale": 120}}],
            },
            {
                "name": "ring",
                "shots": [{**shot, "figure": "ring", "place": {"x": 470, "y": 160, "scale": 120}}],
            },
        ],
    }


def generators_scene() -> dict[str, Any]:
    """The same read points through each curve generator, side by side (beyond the paper)."""
    base = [(0, 60), (40, 0), (90, 40), (120, 100), (170, 60)]
    kinds = "ssc"
    rows: list[Row] = []
    styles = {}
    names = ["analog", "quadratic", "cubic", "catmull_rom"]
    colours = ["#d62828", "#1d70b8", "#2a9d55", "#7b2cbf"]
    for k, name in enumerate(names):
        ox, oy = 40 + (k % 2) * 300, 60 + (k // 2) * 200
        rows += stroke([(ox + x * 1.4, oy + y * 1.2) for x, y in base], kinds)
        styles[name] = {"width": 3, "color": colours[k], "curve": name, "marks": True}
    return {
        "format": "inbetweener/scene",
        "version": 2,
        "canvas": {"width": 640, "height": 480, "fps": 12, "background": "#ffffff"},
        "styles": styles,
        "drawings": {
            "figure10": {
                "points": rows,
                "style": "analog",
                "stroke_styles": {str(k): n for k, n in enumerate(names)},
            }
        },
        "layers": [
            {"name": "curves", "shots": [{"kind": "hold", "drawing": "figure10", "frames": 12}]}
        ],
    }


# -- A walk: a hand-drawn walker with a turning clay-model head, Oba-Q, a still background ----

HIP_Y, THIGH, SHIN, FOOT = 318.0, 46.0, 46.0, 14.0
STEP = 34.0  # how far the walker goes from one key to the next
POSES = [  # (left thigh, left knee bend, right thigh, right knee bend), degrees from down
    (24.0, 4.0, -24.0, 20.0),  # contact: left leg forward
    (0.0, 2.0, -6.0, 55.0),  # passing: right leg swings through, bent
    (-24.0, 20.0, 24.0, 4.0),  # contact: right leg forward
    (-6.0, 55.0, 0.0, 2.0),  # passing: left leg swings through
]


def leg(hip: tuple[float, float], thigh: float, bend: float) -> list[tuple[float, float]]:
    """Hip, knee, ankle and toe of a leg whose thigh leans ``thigh`` degrees forward."""
    a = math.radians(thigh)
    knee = (hip[0] + THIGH * math.sin(a), hip[1] + THIGH * math.cos(a))
    b = math.radians(thigh - bend)
    ankle = (knee[0] + SHIN * math.sin(b), knee[1] + SHIN * math.cos(b))
    return [hip, knee, ankle, (ankle[0] + FOOT, ankle[1])]


def limb(
    root: tuple[float, float], angle: float, lengths: tuple[float, float]
) -> list[tuple[float, float]]:
    a = math.radians(angle)
    mid = (root[0] + lengths[0] * math.sin(a), root[1] + lengths[0] * math.cos(a))
    b = math.radians(angle + 25.0)
    return [root, mid, (mid[0] + lengths[1] * math.sin(b), mid[1] + lengths[1] * math.cos(b))]


def walker(x: float, pose: tuple[float, float, float, float]) -> tuple[list[Row], dict[str, int]]:
    """Torso (closed), neck, two legs, two arms, with the indices the parts need."""
    lt, lb, rt, rb = pose
    rows: list[Row] = []
    at: dict[str, int] = {}
    at["torso"] = len(rows)
    rows += ring(x, HIP_Y - 38, 20, 42, 10)
    at["neck_bottom"] = len(rows)
    rows += stroke([(x, HIP_Y - 78), (x, HIP_Y - 96)])
    at["neck_top"] = len(rows) - 1
    for side, thigh, bend in (("leg_l", lt, lb), ("leg_r", rt, rb)):
        at[side] = len(rows)
        rows += stroke(leg((x, HIP_Y), thigh, bend), "cc")
    for side, swing in (("arm_l", -0.8 * lt), ("arm_r", -0.8 * rt)):
        at[side] = len(rows)
        rows += stroke(limb((x, HIP_Y - 66), swing, (30.0, 28.0)))
    return rows, at


def walk_scene() -> dict[str, Any]:
    keys = 9  # four steps of the cycle, twice, back to its first pose
    frames = 7
    x0 = 110.0
    drawings: dict[str, Any] = {}
    at: dict[str, int] = {}
    rows_of = []
    for k in range(keys):
        rows, at = walker(x0 + STEP * k, POSES[k % 4])
        rows_of.append(rows)
        drawings[f"walk_{k}"] = {
            "points": rows,
            "closed": [0],
            "style": "ink",
            "stroke_styles": {"0": "coat"},
        }
    paths: dict[str, Any] = {}
    top, bottom = at["torso"], at["torso"] + 5
    for t in range(keys - 1):
        a, b = rows_of[t], rows_of[t + 1]
        bob = -5.0 if t % 2 == 0 else 5.0  # up through the passing pose, down to contact
        for name, i in (("top", top), ("bottom", bottom)):
            (ax, ay), (bx, by) = a[i][:2], b[i][:2]
            paths[f"{name}_{t}"] = {
                "points": stroke([(ax, ay), ((ax + bx) / 2, (ay + by) / 2 + bob), (bx, by)])
            }
        # Each foot's path is drawn relative to the body where it stands in key t.
        for side in ("leg_l", "leg_r"):
            toe = at[side] + 3
            (ax, ay), (bx, by) = a[toe][:2], b[toe][:2]
            bx -= STEP
            lift = -14.0 if bx > ax + 1 else 0.0  # a foot swinging forward leaves the ground
            paths[f"{side}_{t}"] = {
                "points": stroke([(ax, ay), ((ax + bx) / 2, max(ay, by) + lift), (bx, by)])
            }
    per = lambda name: [f"{name}_{t}" for t in range(keys - 1)]  # noqa: E731
    n = len(rows_of[0])
    parts = [
        {
            "name": "body",
            "first": 0,
            "last": n - 1,
            "tip": top,
            "base": bottom,
            "tip_path": per("top"),
            "base_path": per("bottom"),
        },
        {
            "name": "neck",
            "first": at["neck_bottom"],
            "last": at["neck_top"],
            "tip": at["neck_top"],
            "base": at["neck_bottom"],
            "parent": "body",
        },
    ]
    for side in ("leg_l", "leg_r"):
        parts.append(
            {
                "name": side,
                "first": at[side],
                "last": at[side] + 3,
                "tip": at[side] + 3,
                "base": at[side],
                "tip_path": per(side),
                "parent": "body",
            }
        )
    # The face, drawn frontally where the head sits on the first key's neck.
    face_src = json.loads((HERE / "head_turn.json").read_text())["drawings"]["face"]
    hx, hy = x0, HIP_Y - 96 - 30
    k = 30.0 / 160.0
    face = [
        [round(hx + (x - 320) * k, 2), round(hy + (y - 250) * k, 2), kind]
        for x, y, kind in face_src["points"]
    ]
    background = (
        stroke([(0, 412), (800, 412)])
        + ring(690, 90, 34, 34, 12)
        + stroke([(0, 412), (120, 366), (260, 390), (380, 354), (520, 398), (640, 374), (800, 404)])
    )
    return {
        "format": "inbetweener/scene",
        "version": 2,
        "canvas": {"width": 800, "height": 450, "fps": 12, "background": "#f6f1e4"},
        "styles": {
            "ink": {"width": 3.5, "color": "#2b2118"},
            "coat": {"width": 3.5, "color": "#2b2118", "fill": "#3d7fb8"},
            "ground": {"width": 3, "color": "#7a6a50"},
            "sun": {"width": 2, "color": "#d08a1a", "fill": "#f6c344"},
            "hills": {"width": 2.5, "color": "#6f8f55"},
            "head": {"width": 3.5, "color": "#2b2118", "fill": "#ffe0bd"},
            "eye": {"width": 2, "color": "#2b2118", "fill": "#ffffff"},
            "pupil": {"width": 1.5, "color": "#2b2118", "fill": "#2b2118"},
            "lips": {"width": 2, "color": "#2b2118", "fill": "#e23d28"},
        },
        "drawings": {
            **drawings,
            "face": {
                "points": face,
                "closed": face_src["closed"],
                "style": "ink",
                "stroke_styles": face_src["stroke_styles"],
            },
            "landscape": {
                "points": background,
                "closed": [1],
                "style": "ground",
                "stroke_styles": {"1": "sun", "2": "hills"},
            },
        },
        "paths": paths,
        "layers": [
            {
                "name": "background",
                "shots": [{"kind": "hold", "drawing": "landscape", "frames": 1}],
            },
            {
                "name": "walker",
                "shots": [
                    {
                        "kind": "type1",
                        "keys": [f"walk_{k}" for k in range(keys)],
                        "frames": frames,
                        "parts": parts,
                    }
                ],
            },
            {
                "name": "head",
                "carried_by": {"layer": "walker", "part": "neck"},
                "shots": [
                    {
                        "kind": "turn",
                        "surface": "head",
                        "features": "face",
                        "frames": 1 + (keys - 1) * (frames - 1),
                        "view": {"x": hx, "y": hy, "scale": 30.0},
                        "tracks": {
                            "yaw": {
                                "keys": [[0, -30], [16, 50], [34, 50], [48, 0]],
                                "timing": {"ease": "in_out", "family": "sine"},
                            },
                            "pitch": {
                                "keys": [[0, 0], [24, 10], [48, 0]],
                                "timing": {"ease": "in_out", "family": "sine"},
                            },
                        },
                        "outline_style": "head",
                    }
                ],
            },
            {
                "name": "obaq",
                "shots": [
                    {
                        "kind": "analog",
                        "figure": "obaq",
                        "frames": 49,
                        "place": {"x": 640, "y": 290, "scale": 62},
                        "tracks": {
                            "wave": {
                                "keys": [[0, 0], [8, 1], [16, -1], [24, 1], [32, -1], [40, 0]],
                                "timing": {"ease": "in_out", "family": "sine"},
                            },
                            "blink": {"keys": [[0, 0], [20, 0], [22, 1], [24, 0]]},
                            "look": {
                                "keys": [[0, 0], [12, -1], [36, -1], [48, 0]],
                                "timing": {"ease": "in_out", "family": "sine"},
                            },
                        },
                    }
                ],
            },
        ],
    }


def main() -> None:
    for name, scene in (
        ("wave", wave_scene()),
        ("glide", glide_scene()),
        ("figure10", figure10_scene()),
        ("generators", generators_scene()),
        ("figure3", figure3_scene()),
        ("spirals", spirals_scene()),
        ("walk", walk_scene()),
    ):
        path = HERE / f"{name}.json"
        path.write_text(dumps_readable(scene))
        print(f"wrote {path}")
    # The demo scene ships inside the package too (inbetweener demo renders it).
    bundled = HERE.parent / "src" / "inbetweener" / "data" / "examples" / "wave.json"
    bundled.parent.mkdir(exist_ok=True)
    bundled.write_text((HERE / "wave.json").read_text())


if __name__ == "__main__":
    main()
