"""The fast paths of issue 15 give exactly what the plain ones give.

PNG files (ISA-L or zlib, the drawn rows only) decode to the very pixels; a canvas that
clears only the rows it drew on draws what a fresh canvas draws; the command line starts
without the modules its command does not use.
"""

from __future__ import annotations

import io
import json
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import inbetweener.render.png as png
from inbetweener.backends.raster import RasterCanvas
from inbetweener.render.png import encode_png, png_from_rows, png_rows
from inbetweener.scene import load_scene

EXAMPLES = Path(__file__).parent.parent / "examples"


def decoded(data: bytes) -> np.ndarray:
    with Image.open(io.BytesIO(data)) as im:
        im.load()
        return np.asarray(im)


@pytest.mark.parametrize("deflater", ["isal", "zlib"])
@pytest.mark.parametrize("shape", [(1, 1, 4), (7, 5, 3), (50, 31, 4), (64, 9, 4)])
def test_png_rows_of_any_band_decode_to_the_pixels(
    deflater: str, shape: tuple[int, int, int], monkeypatch: pytest.MonkeyPatch
) -> None:
    if deflater == "zlib":
        monkeypatch.setattr(png, "_deflater", lambda: zlib)
    rng = np.random.default_rng(sum(shape))
    h = shape[0]
    background = rng.integers(0, 256, shape[2], dtype=np.uint8)
    bands = {(0, h), (0, 0), (3, 3), (0, 1), (h - 1, h), (2, h), (0, h - 2), (h // 3, h // 2)}
    for top, bottom in bands:
        top, bottom = min(max(top, 0), h), min(max(bottom, 0), h)
        pixels = np.broadcast_to(background, shape).copy()
        if bottom > top:
            pixels[top:bottom] = rng.integers(0, 256, (bottom - top, *shape[1:]), dtype=np.uint8)
        for level in (0, 1, 6):
            data = png_from_rows(png_rows(pixels, rows=(top, bottom)), level=level)
            assert np.array_equal(decoded(data), pixels), (top, bottom, level)
        assert np.array_equal(decoded(encode_png(pixels)), pixels)


def test_adler32_of_pieces_combines_as_zlib_computes_it_whole() -> None:
    rng = np.random.default_rng(3)
    a, b = rng.bytes(1000), rng.bytes(70_000)
    assert png._adler32_combine(zlib.adler32(a), zlib.adler32(b), len(b)) == zlib.adler32(a + b)
    assert png._adler32_combine(1, zlib.adler32(b), len(b)) == zlib.adler32(b)


@pytest.mark.parametrize("name", ["wave", "obaq", "head_turn", "figure10"])
def test_canvas_clearing_only_drawn_rows_draws_what_a_fresh_canvas_draws(name: str) -> None:
    scene = load_scene(EXAMPLES / f"{name}.json")
    size = (320, 240)
    reused = RasterCanvas((scene.width, scene.height), size, background=scene.background)
    blank = RasterCanvas((scene.width, scene.height), size, background=scene.background)
    blank.clear()
    blank.surface.flushAndSubmit()
    background = blank.pixels[0, 0]
    step = max(1, scene.frame_count // 12)
    for j in [*range(0, scene.frame_count, step), 0, scene.frame_count - 1]:
        frame = scene.frame(j)
        fresh = RasterCanvas((scene.width, scene.height), size, background=scene.background)
        expected = fresh.render(frame).copy()
        got = reused.render(frame)
        assert np.array_equal(got, expected), f"{name} frame {j}"
        top, bottom = reused.rows
        assert np.all(got[:top] == background) and np.all(got[bottom:] == background)
        data = png_from_rows(png_rows(got, rows=reused.rows))
        assert np.array_equal(decoded(data), expected)


def test_a_sequence_of_pngs_holds_the_canvas_pixels(tmp_path: Path) -> None:
    from inbetweener.render import RasterOptions, SequenceOptions, render

    scene = load_scene(EXAMPLES / "wave.json")
    out = tmp_path / "seq"
    render(scene, out, options=SequenceOptions(raster=RasterOptions(size=(160, 120))))
    canvas = RasterCanvas((scene.width, scene.height), (160, 120), background=scene.background)
    files = sorted(out.glob("*.png"))
    assert len(files) == scene.frame_count
    for j in (0, 7, scene.frame_count - 1):
        assert np.array_equal(decoded(files[j].read_bytes()), canvas.render(scene.frame(j)))


def imported_by(args: list[str]) -> set[str]:
    """The top-level modules and inbetweener modules a command line run imports."""
    probe = (
        "import sys\n"
        "from inbetweener.cli import main\n"
        "try:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
        "print(' '.join(sorted(sys.modules)))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe, *args], check=True, capture_output=True, text=True
    )
    return set(done.stdout.strip().splitlines()[-1].split())


def test_version_imports_no_numpy_and_no_command() -> None:
    mods = imported_by(["--version"])
    assert "numpy" not in mods
    assert not {m for m in mods if m.startswith("inbetweener.cli.") and m != "inbetweener.cli"}


def test_quiet_render_of_one_png_imports_only_what_it_draws_with(tmp_path: Path) -> None:
    out = tmp_path / "a.png"
    mods = imported_by(
        ["render", str(EXAMPLES / "wave.json"), "-o", str(out), "--frames", "3-3", "-q"]
    )
    assert out.exists()
    assert {"numpy", "skia", "inbetweener.scene"} <= mods
    unused = {
        "rich",
        "av",
        "PIL",
        "scipy",
        "multiprocessing",
        "xml.sax.saxutils",
        "inbetweener.backends.plotter",
        "inbetweener.backends.svg",
        "inbetweener.cli.scene_commands",
        "inbetweener.cli.drawing_commands",
        "inbetweener.analog.model",  # built only for a scene with figures of its own
        "pydantic",  # a valid scene is checked against the shipped schema (quick_check)
        "inbetweener.scene.model",
        "inbetweener.scene.fields",
        "inbetweener.render.lottie",  # Lottie's writer, and the worker pools
        "inbetweener.render.parallel",
        "inbetweener.core.align",  # only for keys drawn separately
        "concurrent.futures",
        "numpy.ma",  # np.unique's first call imports it
    }
    assert not (unused & mods)


def test_a_scene_with_figures_of_its_own_builds_their_model_and_checks_them(
    tmp_path: Path,
) -> None:
    """The figures' model is imported lazily (``LazyModel``), and still validates."""
    mods = imported_by(["check", str(EXAMPLES / "spirals.json")])
    assert "inbetweener.analog.model" in mods
    doc = json.loads((EXAMPLES / "spirals.json").read_text())
    name = next(iter(doc["figures"]))
    doc["figures"][name]["curves"][0]["kind"] = "blob"
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc))
    done = subprocess.run(
        [sys.executable, "-m", "inbetweener", "check", str(bad)], capture_output=True, text=True
    )
    assert done.returncode == 2
    assert f"figures.{name}.curves[0]: unknown curve kind 'blob'" in done.stderr
    assert "Traceback" not in done.stderr


def test_every_command_is_found_where_the_command_line_looks() -> None:
    import importlib

    from inbetweener.cli import COMMAND_MODULES

    for module in set(COMMAND_MODULES.values()):
        commands = importlib.import_module(f"inbetweener.cli.{module}").COMMANDS
        names = {c.name for c in commands}
        assert names == {n for n, m in COMMAND_MODULES.items() if m == module}


def test_the_plotter_flags_defaults_are_the_setups() -> None:
    import dataclasses

    from inbetweener.backends.plotter import PlotterSetup
    from inbetweener.records import FLAGS, PLOTTER_FLAGS

    defaults = {f.name: f.default for f in dataclasses.fields(PlotterSetup)}
    assert {k: defaults[k] for k in PLOTTER_FLAGS} == {k: FLAGS[k].default for k in PLOTTER_FLAGS}


def test_workers_send_only_drawn_rows_and_the_parent_has_the_whole_frames() -> None:
    from inbetweener.render import RasterOptions
    from inbetweener.render.parallel import picture_stream, scene_source

    path = EXAMPLES / "wave.json"
    scene = load_scene(path)
    raster = RasterOptions(size=(160, 120))
    indices = list(range(0, scene.frame_count, 3))

    def pictures(workers: int) -> list[tuple[np.ndarray, tuple[int, int] | None]]:
        stream = picture_stream(
            scene, scene_source(scene, path), raster, indices, fps=None, workers=workers, dask=None
        )
        return [(px.copy(), rows) for px, rows in stream]

    here, there = pictures(1), pictures(2)
    assert len(here) == len(there) == len(indices)
    for (a, rows_a), (b, rows_b) in zip(here, there, strict=True):
        assert rows_a == rows_b
        assert np.array_equal(a, b)


def test_frames_made_a_batch_at_a_time_are_the_frames_made_one_by_one() -> None:
    from inbetweener.render import FrameRenderer, RasterOptions

    scene = load_scene(EXAMPLES / "wave.json")
    r = FrameRenderer(scene, RasterOptions(size=(160, 120)))
    order = [*range(5, scene.frame_count), 0, 1, 2]
    r.expect(order)
    for j in [*order, 3]:  # and one frame outside the plan
        batched, alone = r.frame(j), scene.frame(j)
        assert (batched.index, batched.time, batched.is_key) == (
            alone.index,
            alone.time,
            alone.is_key,
        )
        for a, b in zip(batched.layers, alone.layers, strict=True):
            assert a.styles == b.styles and a.opacity == b.opacity
            np.testing.assert_allclose(a.drawing.points, b.drawing.points, atol=1e-9, rtol=0)


@pytest.mark.parametrize("name", ["wave", "glide", "walk", "generators", "obaq"])
def test_frames_smoothed_a_batch_at_a_time_draw_the_pixels_of_frames_smoothed_alone(
    name: str,
) -> None:
    """The renderer smooths the curves of a batch of frames in one go; each frame's pixels
    are those its own smoothing draws (the order asked jumps, leaves the plan, comes back)."""
    from inbetweener.render import FrameRenderer, RasterOptions

    scene = load_scene(EXAMPLES / f"{name}.json")
    r = FrameRenderer(scene, RasterOptions(size=(320, 240)))
    n = scene.frame_count
    order = [*range(n // 3, n), *range(n // 3)]
    r.expect(order)
    alone = RasterCanvas((scene.width, scene.height), (320, 240), background=scene.background)
    for j in [*order[::3], order[1], n // 2]:
        expected = alone.render(scene.frame(j)).copy()
        assert np.array_equal(r.pixels(j), expected), f"{name} frame {j}"


def test_the_crt_look_draws_over_the_whole_buffer_and_its_files_hold_it(tmp_path: Path) -> None:
    # The glow and the fading trace cover rows the frame did not draw on: the canvas must
    # clear all of it, and its PNG files must hold every row.
    from inbetweener.render import FrameRenderer, RasterOptions, SequenceOptions, render

    scene = load_scene(EXAMPLES / "wave.json")
    raster = RasterOptions(size=(160, 120), crt=True)
    render(scene, tmp_path / "seq", options=SequenceOptions(raster=raster), frames=range(12))
    r = FrameRenderer(scene, raster)
    assert r.drawn_rows is None
    for j in range(12):
        got = decoded((tmp_path / "seq" / f"frame_{j + 1:05d}.png").read_bytes())
        assert np.array_equal(got, r.pixels(j)), j
