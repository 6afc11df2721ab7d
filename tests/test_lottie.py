"""Lottie export, checked by structure and by a real player: lottie-web in Chromium (issue 11)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from inbetweener.backends.raster import RasterCanvas
from inbetweener.records import TOLERANCE_PX
from inbetweener.render import render
from inbetweener.render.lottie import LottieOptions
from inbetweener.scene import load_scene

EXAMPLES = Path(__file__).parent.parent / "examples"
CACHE = Path(os.environ.get("INBETWEENER_TEST_CACHE", Path.home() / ".cache" / "inbetweener-tests"))
LOTTIE_WEB = "lottie-web@5.12.2"
CHROMIUM = Path("/usr/bin/chromium")


def shapes(doc: dict[str, Any]) -> list[dict[str, Any]]:
    return [g for layer in doc["layers"] for g in layer.get("shapes", [])]


def test_every_stroke_is_a_path_keyframed_per_frame_with_equal_vertex_counts(
    tmp_path: Path,
) -> None:
    scene = load_scene(EXAMPLES / "wave.json")
    out = tmp_path / "wave.json"
    render(scene, out, writer="lottie")
    doc = json.loads(out.read_text())
    assert (doc["w"], doc["h"], doc["fr"], doc["op"]) == (640, 480, 12, scene.frame_count)
    groups = shapes(doc)
    # every stroke a path (a stroke that is the one before it moved: a repeater's copy)
    drawn = sum(
        len([i for i in g["it"] if i["ty"] == "sh"])
        * next((i["c"]["k"] for i in g["it"] if i["ty"] == "rp"), 1)
        for g in groups
    )
    assert drawn == len(scene.frame(0).layers[0].drawing.strokes)
    for g in groups:
        path = g["it"][0]["ks"]
        if path["a"] == 0:
            continue
        times = [k["t"] for k in path["k"]]
        # a keyframe where the motion needs one (the frames between come from interpolation)
        assert times[0] == 0 and times == sorted(set(times)) and times[-1] < scene.frame_count
        counts = {len(k["s"][0]["v"]) for k in path["k"]}
        assert len(counts) == 1
        # frames of the same structure glide (linear), the others hold
        assert all(k.get("h") == 1 or k["i"] == {"x": 1, "y": 1} for k in path["k"])
    stroke = groups[-1]["it"][1]  # the first stroke (Lottie lists the top one first)
    # shape layers draw in units of 0.05 px, scaled back by the layer
    assert doc["layers"][0]["ks"]["s"]["k"] == [5, 5, 100]
    assert stroke["w"]["k"] == 80 and stroke["c"]["k"] == [
        round(0x2B / 255, 4),
        round(0x21 / 255, 4),
        round(0x18 / 255, 4),
        1,
    ]


def test_a_dotlottie_archive_holds_the_animation(tmp_path: Path) -> None:
    out = tmp_path / "glide.lottie"
    render(load_scene(EXAMPLES / "glide.json"), out)
    with zipfile.ZipFile(out) as z:
        manifest = json.loads(z.read("manifest.json"))
        doc = json.loads(z.read(f"animations/{manifest['animations'][0]['id']}.json"))
    assert doc["op"] == 48


def lottie_web() -> Path:
    player = CACHE / "lottie" / "node_modules" / "lottie-web" / "build" / "player" / "lottie.min.js"
    if player.exists():
        return player
    if shutil.which("npm") is None:
        pytest.skip("npm is not installed: the Lottie player test needs lottie-web from npm")
    (CACHE / "lottie").mkdir(parents=True, exist_ok=True)
    done = subprocess.run(["npm", "install", "--no-audit", "--no-fund", "--prefix",
                           str(CACHE / "lottie"), LOTTIE_WEB], capture_output=True, text=True,
                          timeout=300)  # fmt: skip
    if done.returncode != 0 or not player.exists():
        pytest.skip(f"cannot install {LOTTIE_WEB}: {done.stderr.strip()[:200]}")
    return player


@pytest.mark.parametrize(("name", "frames"), [("wave", (0, 10, 22)), ("walk", (0, 20))])
def test_lottie_web_plays_what_we_draw(tmp_path: Path, name: str, frames: tuple[int, ...]) -> None:
    plays_as_ours(tmp_path, EXAMPLES / f"{name}.json", frames)


def test_lottie_web_plays_line_weights_as_ours(tmp_path: Path) -> None:
    """Issue 20: a stroke's width profile (points' width factors blended between keys,
    tapered ends) is its outline filled in the Lottie, as our raster draws it."""
    wave = [(20 + 16 * i, 60 + 25 * np.sin(i / 1.5), "smooth") for i in range(11)]
    rows = [[x, y, "start" if i == 0 else "end" if i == 10 else k]
            for i, (x, y, k) in enumerate(wave)]  # fmt: skip
    loop = [
        [
            100 + 40 * np.cos(t),
            150 + 30 * np.sin(t),
            "start" if j == 0 else "end" if j == 7 else "smooth",
        ]
        for j, t in enumerate(np.linspace(0, 2 * np.pi, 8, endpoint=False))
    ]
    doc = {
        "format": "inbetweener/scene", "version": 2,
        "canvas": {"width": 240, "height": 200, "fps": 12, "background": "#ffffff"},
        "styles": {"brush": {"width": 9, "taper_start": 0.25, "taper_end": 0.2,
                             "color": "#203080"}},
        "drawings": {
            "a": {"points": [[*r, 0.5] for r in rows] + [[*r, 1.5] for r in loop],
                  "closed": [1], "style": "brush"},
            "b": {"points": [[x, y + 8, k, 1.8] for x, y, k in rows]
                  + [[x + 20, y, k, 0.6] for x, y, k in loop], "closed": [1], "style": "brush"},
        },
        "layers": [{"name": "ink", "shots": [{"kind": "type1", "keys": ["a", "b"], "frames": 5}]}],
    }  # fmt: skip
    path = tmp_path / "weight.json"
    path.write_text(json.dumps(doc))
    plays_as_ours(tmp_path, path, (0, 2, 4))
    out = tmp_path / "weight.json.lottie.json"
    assert out.exists() and '"weight 0"' in out.read_text()


def plays_as_ours(tmp_path: Path, scene_path: Path, frames: tuple[int, ...]) -> None:
    """lottie-web in chromium plays the scene's Lottie within RMS 10 of our frames, on the
    ink alone."""
    sync_api = pytest.importorskip("playwright.sync_api")
    if not CHROMIUM.exists():
        pytest.skip("Debian's chromium is not installed")
    player = lottie_web()
    name = scene_path.stem
    scene = load_scene(scene_path)
    size = (scene.width, scene.height)  # full size: the measure (issue 19)
    out = tmp_path / f"{name}.json.lottie.json"
    # The film up to the last frame looked at, at the command's default tolerance (where
    # the target is measured).
    render(scene, out, writer="lottie", options=LottieOptions(size=size, tolerance_px=TOLERANCE_PX),
           frames=range(max(frames) + 1))  # fmt: skip
    page_html = tmp_path / "play.html"
    page_html.write_text(
        "<!doctype html><html><body style='margin:0;background:#"
        f"{scene.model.canvas.background[1:]}'>"
        f"<div id='c' style='width:{size[0]}px;height:{size[1]}px'></div>"
        f"<script src='file://{player}'></script><script>"
        f"window.anim = lottie.loadAnimation({{container: document.getElementById('c'), "
        f"renderer: 'svg', loop: false, autoplay: false, animationData: {out.read_text()}}});"
        "</script></body></html>"
    )
    canvas = RasterCanvas((scene.width, scene.height), size, background=scene.background)
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=str(CHROMIUM),
            args=["--no-sandbox", "--disable-gpu", "--disable-background-networking",
                  "--no-first-run", "--allow-file-access-from-files"],
        )  # fmt: skip
        page = browser.new_page(viewport={"width": size[0], "height": size[1]})
        page.goto(f"file://{page_html}")
        page.wait_for_function("window.anim && window.anim.isLoaded")
        for j in frames:
            page.evaluate(f"window.anim.goToAndStop({j}, true)")
            shot = tmp_path / f"{name}_{j}.png"
            page.locator("#c").screenshot(path=str(shot))
            theirs = np.asarray(Image.open(shot).convert("RGB")).astype(float)
            ours = canvas.render(scene.frame(j))[:, :, :3].astype(float)
            # on the ink alone (where either is not the paper): the background hides errors
            paper = np.array([round(c * 255) for c in scene.background[:3]], dtype=float)
            ink = (np.abs(theirs - paper).max(axis=2) > 16) | (
                np.abs(ours - paper).max(axis=2) > 16
            )
            rms = float(np.sqrt(np.mean((theirs - ours)[ink] ** 2)))
            assert rms < 10.0, f"{name} frame {j}: RMS {rms:.1f} on the ink, lottie-web to ours"
        browser.close()


def test_the_command_line_writes_lottie(tmp_path: Path) -> None:
    from helpers import run_cli

    done = run_cli("render", str(EXAMPLES / "wave.json"), "-o", str(tmp_path / "o.json"),
                   "--format", "lottie", "-q")  # fmt: skip
    assert done.returncode == 0, done.stderr
    frames = load_scene(EXAMPLES / "wave.json").frame_count
    assert json.loads((tmp_path / "o.json").read_text())["op"] == frames
    bare = run_cli("render", str(EXAMPLES / "obaq.json"), "-o", str(tmp_path / "x.json"))
    assert bare.returncode == 2 and "--format lottie" in bare.stderr


def test_a_stroke_that_only_moves_is_one_path_carried_by_its_group() -> None:
    """Keyframes only where a shape changes: a stroke translated from frame to frame is its
    first shape, static, under a group position keyframed per frame (issue 19: Oba-Q's
    spiral eyes and the walker were a full path per frame); one that changes shape is not."""
    from inbetweener.core.drawing import Drawing
    from inbetweener.frame import Frame, Layer
    from inbetweener.render.lottie import lottie_document
    from inbetweener.style import Style

    both = Drawing.from_rows(
        [(0, 0, "start"), (40, 10, "smooth"), (50, 50, "smooth"), (10, 40, "end"),
         (0, 80, "start"), (30, 60, "smooth"), (60, 80, "end")],
        closed=[0],
    )  # fmt: skip
    frames = []
    for k in range(6):
        move = np.zeros((7, 2))
        move[:4] = [7.25 * k, 3.5 * k]  # the loop moves
        move[5] = [0, 4 * k]  # the wave bends
        layer = Layer(both.with_points(both.points + move), (Style(width=3),) * 2)
        frames.append(Frame(k, (layer,)))
    doc = lottie_document(frames, canvas=(200, 150), fps=12, options=LottieOptions())
    bent_group, loop_group = doc["layers"][0]["shapes"]  # the top stroke first
    path = loop_group["it"][0]["ks"]
    assert path["a"] == 0  # one shape for all frames
    position = loop_group["it"][-1]["p"]
    assert position["a"] == 1
    assert [k["s"] for k in position["k"]] == [[145 * k, 70 * k] for k in range(6)]  # 0.05 px
    # where the shape is drawn: its first vertex, carried, is the moved drawing's point 0
    assert path["k"]["v"][0] == [0, 0]
    assert bent_group["it"][0]["ks"]["a"] == 1  # the bending stroke changes: keyframed
    assert bent_group["it"][-1]["p"] == {"a": 0, "k": [0, 0]}


def test_the_canvas_background_is_the_bottom_layer(tmp_path: Path) -> None:
    """A solid layer of the canvas's colour and size under the drawing (issue 19)."""
    scene = load_scene(EXAMPLES / "glide.json")
    out = tmp_path / "glide.json"
    render(scene, out, writer="lottie", frames=range(2))
    doc = json.loads(out.read_text())
    bottom = doc["layers"][-1]  # Lottie lists the top layer first
    assert bottom["ty"] == 1 and bottom["nm"] == "background"
    assert (bottom["sw"], bottom["sh"]) == (doc["w"], doc["h"])
    assert bottom["sc"] == scene.model.canvas.background.lower()
    assert all(layer["ty"] == 4 for layer in doc["layers"][:-1])
