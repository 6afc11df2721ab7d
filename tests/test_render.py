"""Output backends, verified by reading back what was written (issue 4)."""

from __future__ import annotations

import itertools
import re
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import av
import numpy as np
import pytest
from PIL import Image

from inbetweener.backends.pen import RecordingPen, draw_frame
from inbetweener.backends.plotter import PlotterSetup, gcode, hpgl, paper_size
from inbetweener.errors import OptionError
from inbetweener.render import (
    AnimationOptions,
    FilmOptions,
    PlotterOptions,
    RasterOptions,
    SequenceOptions,
    SheetOptions,
    render,
)
from inbetweener.scene import load_scene

from helpers import run_cli

EXAMPLES = Path(__file__).parent.parent / "examples"
GOLDENS = Path(__file__).parent / "goldens"
FAILURES = Path(__file__).parent / "_failures"


@pytest.fixture(scope="module")
def wave():  # type: ignore[no-untyped-def]
    return load_scene(EXAMPLES / "wave.json")


SMALL = RasterOptions(size=(320, 240))


def decode(path: Path) -> list[np.ndarray]:
    with av.open(str(path)) as container:
        return [f.to_ndarray(format="rgb24") for f in container.decode(video=0)]


@pytest.mark.parametrize("suffix", [".mp4", ".webm"])
def test_films_decode_with_the_right_frames(wave, tmp_path: Path, suffix: str) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / f"wave{suffix}"
    render(wave, out, options=FilmOptions(SMALL))
    frames = decode(out)
    assert len(frames) == wave.frame_count
    assert frames[0].shape == (240, 320, 3)
    with av.open(str(out)) as c:
        stream = c.streams.video[0]
        assert stream.codec_context.name == ("h264" if suffix == ".mp4" else "vp9")
        if suffix == ".mp4":
            assert stream.codec_context.pix_fmt == "yuv420p"
    diff = [
        float(np.abs(a.astype(int) - b.astype(int)).mean()) for a, b in itertools.pairwise(frames)
    ]
    # The held frames are still; the hop and the wave move.
    assert max(diff[:3]) < 0.5
    assert min(diff[5:15]) > 0.5


@pytest.mark.parametrize("suffix", [".gif", ".apng", ".webp"])
def test_animations_reopen_with_pillow(wave, tmp_path: Path, suffix: str) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / f"wave{suffix}"
    render(wave, out, options=AnimationOptions(SMALL))
    with Image.open(out) as im:
        assert im.size == (320, 240)
        # Pillow merges identical neighbours (the held frames) into one longer frame, so
        # count time: the whole film lasts frame_count frames.
        durations = []
        for k in range(getattr(im, "n_frames", 1)):
            im.seek(k)
            durations.append(im.info.get("duration", 0))
        if suffix == ".gif":  # GIF counts time in hundredths of a second
            expected = wave.frame_count * 1000 / wave.fps
            assert sum(durations) == pytest.approx(expected, abs=10 * getattr(im, "n_frames", 1))
        assert getattr(im, "n_frames", 1) >= wave.frame_count - 10
        im.seek(10)
        tenth = np.asarray(im.convert("RGB")).astype(int)
        im.seek(20)
        twentieth = np.asarray(im.convert("RGB")).astype(int)
    assert np.abs(tenth - twentieth).mean() > 0.5


def test_svg_frames_are_valid_xml_with_one_path_per_stroke(wave, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "seq"
    render(wave, out, options=SequenceOptions("svg"), frames=range(0, 3))
    files = sorted(out.glob("*.svg"))
    assert [f.name for f in files] == ["frame_00001.svg", "frame_00002.svg", "frame_00003.svg"]
    root = ET.parse(files[0]).getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    paths = root.findall("{http://www.w3.org/2000/svg}path")
    assert len(paths) == len(wave.frame(0).layers[0].drawing.strokes)
    assert all(p.get("d", "").startswith("M") for p in paths)


def parse_hpgl(text: str) -> list[np.ndarray]:
    """Pen-down runs of an HPGL file, in device units."""
    strokes, pos, down = [], None, False
    for cmd in re.findall(r"([A-Z]{2})([^;]*);", text):
        op, args = cmd
        if op not in ("PU", "PD"):
            continue
        nums = [int(v) for v in args.split(",") if v]
        pts = np.array(nums, dtype=float).reshape(-1, 2) if nums else np.zeros((0, 2))
        if op == "PU":
            down = False
            if len(pts):
                pos = pts[-1]
        elif op == "PD":
            if not down:
                strokes.append([pos])
            down = True
            strokes[-1].extend(pts)
    return [np.array(s) for s in strokes]


def test_hpgl_pen_follows_the_point_kinds(wave) -> None:  # type: ignore[no-untyped-def]
    frame = wave.frame(0)
    setup = PlotterSetup(paper="a4", margin=10.0)
    text = hpgl([frame], canvas=(wave.width, wave.height), setup=setup)
    assert text.startswith("IN;\nSP1;")
    strokes = parse_hpgl(text)
    d = frame.layers[0].drawing
    assert len(strokes) == len(d.strokes)
    tr = setup.transform((wave.width, wave.height), flip_y=True)
    for s, stroke in enumerate(d.strokes):
        start = tr.apply(d.points[[stroke.start]])[0] * 40
        np.testing.assert_allclose(strokes[s][0], np.rint(start), atol=0.5)  # pen down at start
        end = d.points[stroke.start if d.closed[s] else stroke[-1]]
        np.testing.assert_allclose(strokes[s][-1], np.rint(tr.apply(end[None])[0] * 40), atol=0.5)
    # Everything fits the paper within the margins (40 units per mm).
    allpts = np.concatenate(strokes) / 40
    w, h = paper_size("a4")
    assert allpts.min() >= 10 - 0.05 and allpts[:, 0].max() <= w - 10 + 0.05
    assert allpts[:, 1].max() <= h - 10 + 0.05


def test_gcode_pen_lift_by_z_and_by_servo(wave) -> None:  # type: ignore[no-untyped-def]
    frame = wave.frame(0)
    n_strokes = len(frame.layers[0].drawing.strokes)
    z = gcode([frame], canvas=(wave.width, wave.height), setup=PlotterSetup(device="gcode-z"))
    assert z.count("G1 Z0 F1200") == n_strokes  # one pen-down per stroke
    assert "G21" in z and "G90" in z
    servo = gcode(
        [frame], canvas=(wave.width, wave.height), setup=PlotterSetup(device="gcode-servo")
    )
    assert servo.count("M3 S90") == n_strokes
    # The drawn moves retrace the smoothed strokes: first G1 after each pen-down.
    moves = re.findall(r"G0 X([\d.]+) Y([\d.]+)", z)
    assert len(moves) == n_strokes + 1  # plus the return home


def test_plotter_svg_has_one_layer_per_frame(wave, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "plot.svg"
    render(wave, out, writer="plotter-svg", frames=range(4, 8))
    root = ET.parse(out).getroot()
    assert root.get("width") == "297mm"
    layers = root.findall("{http://www.w3.org/2000/svg}g")
    assert len(layers) == 4
    assert layers[0].get("{http://www.inkscape.org/namespaces/inkscape}groupmode") == "layer"
    by_pen = tmp_path / "pens.svg"
    render(
        wave, by_pen, writer="plotter-svg", options=PlotterOptions(layers="pen"), frames=range(4, 8)
    )
    pens = ET.parse(by_pen).getroot().findall("{http://www.w3.org/2000/svg}g")
    colours = {p.get("stroke") for g in pens for p in g}
    assert len(pens) == len(colours) == 1  # Pip is inked with one pen


def rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((a.astype(float) - b.astype(float)) ** 2)))


def compare_golden(name: str, pixels: np.ndarray, update: bool, tol: float = 6.0) -> None:
    path = GOLDENS / f"{name}.png"
    img = np.ascontiguousarray(pixels[:, :, :3])
    if update or not path.exists():
        if not update:
            pytest.fail(f"no golden image {path.name}; run pytest --update-goldens")
        Image.fromarray(img).save(path, optimize=True)
        return
    golden = np.asarray(Image.open(path).convert("RGB"))
    err = rms(img, golden)
    if err > tol:
        FAILURES.mkdir(exist_ok=True)
        Image.fromarray(img).save(FAILURES / f"{name}.test.png")
        Image.fromarray(golden).save(FAILURES / f"{name}.golden.png")
        diff = np.clip(np.abs(img.astype(int) - golden.astype(int)) * 4, 0, 255).astype(np.uint8)
        Image.fromarray(diff).save(FAILURES / f"{name}.diff.png")
        pytest.fail(f"{name}: RMS {err:.2f} > {tol}; see {FAILURES}")


V1 = Path(__file__).parent / "data" / "v1"


@pytest.mark.parametrize(
    ("scene", "frame"),
    [("wave", 0), ("wave", 10), ("wave", 22), ("glide", 20), ("figure10", 0), ("obaq", 0),
     ("obaq", 11), ("obaq", 24), ("rabbit_car", 20), ("head_turn", 0), ("head_turn", 18),
     ("head_turn", 44)],
)  # fmt: skip
def test_version_1_scenes_render_as_before(scene: str, frame: int, update_goldens: bool) -> None:
    """The examples as they were written in version 1 still match their golden images."""
    from inbetweener.backends.raster import RasterCanvas

    s = load_scene(V1 / f"{scene}.json")
    canvas = RasterCanvas((s.width, s.height), (320, 240), background=s.background)
    compare_golden(f"{scene}_{frame}", canvas.render(s.frame(frame)), update_goldens)


def test_recording_pen_sees_every_stroke_begin_and_end(wave) -> None:  # type: ignore[no-untyped-def]
    pen = RecordingPen()
    draw_frame(wave.frame(0), pen, tolerance=0.5)
    d = wave.frame(0).layers[0].drawing
    ops = [op for op, _ in pen.value]
    assert ops.count("begin") == len(d.strokes)
    assert ops.count("close_path") == sum(d.closed)
    assert ops.count("end_path") == len(d.strokes) - sum(d.closed)


def test_sheets_png_and_svg(wave, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    for sheet in ("contact", "onion"):
        png, svg = tmp_path / f"{sheet}.png", tmp_path / f"{sheet}.svg"
        render(wave, png, writer=sheet)
        render(wave, svg, writer=sheet)
        assert Image.open(png).size[0] > 300
        ET.parse(svg)
    # The contact sheet has one label per frame: count the thumbnails' borders.
    root = ET.parse(tmp_path / "contact.svg").getroot()
    borders = [
        p for p in root.iter("{http://www.w3.org/2000/svg}path") if p.get("stroke") == "#bfbfc7"
    ]
    assert len(borders) == wave.frame_count


def test_interrupted_render_leaves_nothing_under_the_final_name(wave, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "wave.mp4"

    def stop(done: int, total: int) -> None:
        if done == 5:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        render(wave, out, options=FilmOptions(SMALL), progress=stop)
    assert list(tmp_path.iterdir()) == []


def test_sequence_resumes_where_it_stopped(wave, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "seq"
    small = SequenceOptions(raster=SMALL)
    first = render(wave, out, options=small, frames=range(0, 6))
    assert first.skipped == 0
    (out / "frame_00003.png").unlink()
    before = {p.name: p.stat().st_mtime_ns for p in out.iterdir()}
    again = render(wave, out, options=small, frames=range(0, 6))
    assert again.skipped == 5
    after = {p.name: p.stat().st_mtime_ns for p in out.iterdir()}
    assert "frame_00003.png" in after
    assert all(after[k] == v for k, v in before.items())


def test_workers_give_the_same_frames(wave, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    one, two = tmp_path / "one", tmp_path / "two"
    small = SequenceOptions(raster=SMALL)
    render(wave, one, options=small, frames=range(0, 8))
    render(
        wave, two, options=small, frames=range(0, 8), workers=2, scene_path=EXAMPLES / "wave.json"
    )
    assert sorted(p.name for p in one.iterdir()) == sorted(p.name for p in two.iterdir())
    for f in sorted(one.glob("*.png")):  # the same pictures (the PNG bytes are not promised)
        with Image.open(f) as a, Image.open(two / f.name) as b:
            np.testing.assert_array_equal(np.asarray(a), np.asarray(b))


@pytest.mark.slow
def test_dask_local_cluster_renders_a_sequence_and_a_film(wave, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    pytest.importorskip("distributed")
    serial, dask = tmp_path / "serial", tmp_path / "dask"
    small = SequenceOptions(raster=SMALL)
    render(wave, serial, options=small, frames=range(0, 10))
    render(wave, dask, options=small, frames=range(0, 10), dask="local")
    for f in sorted(serial.glob("*.png")):
        assert np.array_equal(np.asarray(Image.open(f)), np.asarray(Image.open(dask / f.name)))
    film = tmp_path / "d.mp4"
    render(wave, film, options=FilmOptions(SMALL), dask="local")
    assert len(decode(film)) == wave.frame_count


def test_render_refuses_bad_options_naming_them(wave, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    for kwargs, msg in (
        ({"fps": float("nan")}, "fps: expected a rate"),
        ({"fps": 0.0}, "fps: expected a rate"),
        ({"workers": 0}, "workers: expected 1 to 256"),
        ({"frames": []}, "frames: the selection holds no frame"),
        ({"frames": [99]}, "frames: frame 100 does not exist"),
        ({"options": SheetOptions()}, "takes FilmOptions, not SheetOptions"),
    ):
        with pytest.raises(OptionError, match=msg):
            render(wave, tmp_path / "x.mp4", **kwargs)
    assert list(tmp_path.iterdir()) == []


def cli(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return run_cli(*args, cwd=cwd)


@pytest.mark.parametrize(
    ("out", "extra", "message"),
    [
        ("nofolder/x.mp4", [], "the folder nofolder does not exist"),
        ("x.avi", [], "unknown output type '.avi'"),
        ("x.mp4", ["--frames", "9-3"], "empty range"),
        ("x.mp4", ["--size", "0x0"], "at least 1 pixel"),
        ("x.mp4", ["--size", "100000x100000"], "too large"),
        ("x.png", [], "holds one frame and 35 are selected"),
        ("x.mp4", ["--fps", "nan"], "expected a rate"),
        ("x.mp4", ["--frames", "40-50"], "starts past the end; the scene has 35 frames"),
        ("x.hpgl", ["--margin", "105"], "leaves nothing to draw on a4"),
        ("x.mp4", ["--tolerance", "nan"], "got nan"),
    ],
)
def test_cli_bad_output_exits_2_and_writes_nothing(
    tmp_path: Path, out: str, extra: list[str], message: str
) -> None:
    result = cli("render", str(EXAMPLES / "wave.json"), "-o", out, "-q", *extra, cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    assert message in result.stderr
    assert "Traceback" not in result.stderr
    assert list(tmp_path.iterdir()) == []


def test_demo_writes_a_playable_film_and_gif(tmp_path: Path) -> None:
    result = cli("demo", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "demo.mp4" in result.stderr and "demo.gif" in result.stderr  # stdout is for data
    assert len(decode(tmp_path / "demo.mp4")) == 35
    with Image.open(tmp_path / "demo.gif") as im:
        assert getattr(im, "n_frames", 1) > 20


def test_render_help_names_every_output_type(tmp_path: Path) -> None:
    result = cli("render", "--help", cwd=tmp_path)
    for word in (
        ".mp4",
        ".webm",
        ".gif",
        ".apng",
        ".webp",
        ".png",
        ".svg",
        ".hpgl",
        ".gcode",
        "--frames",
        "--workers",
        "--dask",
        "--sheet",
        "--quiet",
    ):
        assert word in result.stdout


def test_vpype_reads_the_plotter_svg_as_one_layer_per_frame(wave, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    vpype = pytest.importorskip("vpype")
    out = tmp_path / "plot.svg"
    render(wave, out, writer="plotter-svg", frames=range(4, 8))
    doc = vpype.read_multilayer_svg(str(out), quantization=0.1)
    assert sorted(doc.layers) == [5, 6, 7, 8]  # frames 5-8, numbered from 1
    strokes = len(wave.frame(4).layers[0].drawing.strokes)
    assert all(len(layer) == strokes for layer in doc.layers.values())
    w, h = doc.page_size
    assert w == pytest.approx(297 / 25.4 * 96, rel=1e-6)  # A4 landscape, in CSS pixels
    assert h == pytest.approx(210 / 25.4 * 96, rel=1e-6)


def test_contact_sheet_cells_clip_what_leaves_the_canvas(tmp_path: Path) -> None:
    glide = load_scene(EXAMPLES / "glide.json")  # the bird flies in from outside the canvas
    out = tmp_path / "sheet.png"
    render(glide, out, writer="contact")
    px = np.asarray(Image.open(out).convert("RGB")).astype(int)
    background = np.array([0xE8, 0xF4, 0xFA])
    # The gutter between the first two cells of the first row stays empty.
    gutter = px[15:160, 233:247]
    assert np.abs(gutter - background).max() <= 2


@pytest.mark.parametrize("closed", [False, True])
def test_a_path_read_in_one_call_is_the_one_line_calls_make(closed: bool) -> None:
    """The raster pen's path from arrays (issue 23) against moveTo/lineTo/close point by
    point: the same verbs, points (float32-rounded), bounds and serialised bytes, lone
    points and coordinates beyond float32 included."""
    import skia

    from inbetweener.backends.raster import _lines_path

    rng = np.random.default_rng(3)
    for _ in range(300):
        lines = [
            rng.normal(0, 10.0 ** rng.integers(-3, 8), (int(rng.integers(1, 7)), 2))
            for _ in range(int(rng.integers(1, 4)))
        ]
        if rng.random() < 0.1:
            lines[0][0, 0] = 1e300
        want = skia.Path()
        for line in lines:
            want.moveTo(*line[0])
            for x, y in line[1:]:
                want.lineTo(x, y)
            if closed:
                want.close()
        got = _lines_path(lines, closed=closed)
        assert bytes(got.serialize()) == bytes(want.serialize())
        assert got.getBounds() == want.getBounds()
        assert got.getSegmentMasks() == want.getSegmentMasks()
