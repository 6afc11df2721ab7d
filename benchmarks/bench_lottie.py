"""Lottie size, export time and fidelity (issue 19).

Run:  python benchmarks/bench_lottie.py [--scene examples/walk.json] [--old REF]
      [--tolerance 0.2] [--repeat 1]

The whole ``inbetweener render SCENE -o OUT.json --format lottie`` process at the command's
default tolerance (or ``--tolerance``), its bytes against the same film as MP4, and, with
``--old REF``, the same command from the tree at the git ref REF (``git archive``) timed
in the same run, one after the other; the ratio of the times is what is meaningful on a
shared machine. Then lottie-web (the test's copy, in Debian's chromium) plays the Lottie at
full size and each of a few frames is compared with our own raster: RMS over the ink
alone (pixels where either image is not the canvas's background), not the whole picture.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tarfile
import tempfile
import time
from io import BytesIO
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
CACHE = Path(os.environ.get("INBETWEENER_TEST_CACHE", Path.home() / ".cache" / "inbetweener-tests"))
PLAYER = CACHE / "lottie" / "node_modules" / "lottie-web" / "build" / "player" / "lottie.min.js"
CHROMIUM = Path("/usr/bin/chromium")


def run(src: Path, *args: str) -> float:
    """The wall time of one ``inbetweener`` process run from the tree ``src``."""
    env = dict(os.environ, PYTHONPATH=str(src))
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "inbetweener", *args], env=env, check=True)
    return time.perf_counter() - t0


def old_tree(ref: str, into: Path) -> Path:
    """The ``src`` folder of the tree at ``ref``."""
    blob = subprocess.run(["git", "-C", str(ROOT), "archive", ref, "src"], capture_output=True,
                          check=True).stdout  # fmt: skip
    with tarfile.open(fileobj=BytesIO(blob)) as tar:
        tar.extractall(into, filter="data")
    return into / "src"


def ink_rms(scene_path: Path, lottie: Path, frames: list[int], work: Path) -> list[float]:
    """lottie-web's frames against our raster, RMS over the ink alone."""
    from PIL import Image
    from playwright.sync_api import sync_playwright

    from inbetweener.backends.raster import RasterCanvas
    from inbetweener.scene import load_scene

    scene = load_scene(scene_path)
    size = (scene.width, scene.height)
    page_html = work / "play.html"
    page_html.write_text(
        "<!doctype html><html><body style='margin:0;background:#"
        f"{scene.model.canvas.background[1:]}'>"
        f"<div id='c' style='width:{size[0]}px;height:{size[1]}px'></div>"
        f"<script src='file://{PLAYER}'></script><script>"
        f"window.anim = lottie.loadAnimation({{container: document.getElementById('c'), "
        f"renderer: 'svg', loop: false, autoplay: false, animationData: {lottie.read_text()}}});"
        "</script></body></html>"
    )
    canvas = RasterCanvas(size, size, background=scene.background)
    paper = np.array([round(c * 255) for c in scene.background[:3]], dtype=float)
    out = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM),
                                    args=["--no-sandbox", "--disable-gpu",
                                          "--allow-file-access-from-files"])  # fmt: skip
        page = browser.new_page(viewport={"width": size[0], "height": size[1]})
        page.goto(f"file://{page_html}")
        page.wait_for_function("window.anim && window.anim.isLoaded")
        for j in frames:
            page.evaluate(f"window.anim.goToAndStop({j}, true)")
            shot = work / f"f{j}.png"
            page.locator("#c").screenshot(path=str(shot))
            theirs = np.asarray(Image.open(shot).convert("RGB")).astype(float)
            ours = canvas.render(scene.frame(j))[:, :, :3].astype(float)
            ink = (np.abs(theirs - paper).max(axis=2) > 16) | (
                np.abs(ours - paper).max(axis=2) > 16
            )
            out.append(float(np.sqrt(np.mean((theirs - ours)[ink] ** 2))))
        browser.close()
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--scene", type=Path, default=ROOT / "examples" / "walk.json")
    ap.add_argument("--old", help="a git ref whose export to time in the same run")
    ap.add_argument("--tolerance", type=float, help="the command's --tolerance (its default)")
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        extra = ["--tolerance", str(args.tolerance)] if args.tolerance else []
        run(ROOT / "src", "render", str(args.scene), "-o", str(work / "film.mp4"), "-q")
        mp4 = (work / "film.mp4").stat().st_size
        trees = [("this tree", ROOT / "src")]
        if args.old:
            trees.append((args.old, old_tree(args.old, work / "old")))
        times: dict[str, list[float]] = {name: [] for name, _ in trees}
        sizes: dict[str, int] = {}
        for _ in range(args.repeat):
            for k, (name, src) in enumerate(trees):  # one after the other, each repeat
                out = work / f"{k}.json"
                times[name].append(run(src, "render", str(args.scene), "-o", str(out),
                                       "--format", "lottie", "-q", *extra))  # fmt: skip
                sizes[name] = out.stat().st_size
        print(f"load average {os.getloadavg()[0]:.2f}; MP4 {mp4:,} bytes")
        for name, secs in times.items():
            print(f"{name}: {sizes[name]:,} bytes, {sizes[name] / mp4:.2f}x the MP4, "
                  f"{min(secs):.1f} s (best of {len(secs)})")  # fmt: skip
        if args.old:
            a, b = min(times["this tree"]), min(times[args.old])
            print(f"export {b / a:.1f}x faster than {args.old}")
        if PLAYER.exists() and CHROMIUM.exists():
            from inbetweener.scene import load_scene

            count = load_scene(args.scene).frame_count
            frames = sorted({0, count // 4, count // 2, 3 * count // 4, count - 1})
            for k, (name, _) in enumerate(trees):
                rms = ink_rms(args.scene, work / f"{k}.json", frames, work)
                shown = ", ".join(f"{j}: {r:.1f}" for j, r in zip(frames, rms, strict=True))
                print(f"{name}: lottie-web against our raster, RMS on the ink, frame {shown}")
        else:
            print("lottie-web or chromium missing: fidelity not measured")


if __name__ == "__main__":
    main()
