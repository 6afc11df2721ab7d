"""Hostile, broken and extreme input against the real command line (issue 13).

Every case runs the installed command in a child process with a short timeout and must end
the same way: exit code 2, one line on standard error naming the file (or the option) and
the place, no traceback, and no output file left behind. Cases are grouped by the class of
fault, each fixed at its root.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from helpers import unprivileged

ROOT = Path(__file__).parent.parent
EXAMPLES = ROOT / "examples"


def cli(*args: str, cwd: Path, timeout: float = 60) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "inbetweener", *args],
        cwd=cwd, capture_output=True, text=True, timeout=timeout,
    )  # fmt: skip


def refused(result: subprocess.CompletedProcess[str], *words: str) -> None:
    """Exit code 2, one line naming what is wrong, no traceback."""
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr, result.stderr
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("error: ") or "Error: " in lines[0], lines[0]
    for w in words:
        assert w in lines[0], lines[0]


def only(folder: Path, *names: str) -> None:
    """Nothing but ``names`` in ``folder`` (no output, no temporary)."""
    assert sorted(p.name for p in folder.iterdir()) == sorted(names)


def write_scene(folder: Path, doc: dict[str, Any] | str, name: str = "s.json") -> Path:
    path = folder / name
    path.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    return path


def figure_scene(figure: dict[str, Any] | str) -> str:
    """A scene with one analog shot of an inline figure, as JSON text (so that a raw literal
    such as 1e400 can be put in)."""
    fig = figure if isinstance(figure, str) else json.dumps(figure)
    return (
        '{"version": 2, "layers": [{"name": "f", "shots": [{"kind": "analog", "frames": 3, '
        f'"figure": {fig}}}]}}]}}'
    )


CIRCLE = '{"kind": "circle", "params": {"r": 1}}'


# -- expressions in inline figures ---------------------------------------------------------


@pytest.mark.parametrize(
    ("expression", "words"),
    [
        ("bogus + 1", ["unknown name 'bogus'"]),
        ("r.__class__", ["Attribute is not allowed"]),
        ("(lambda: 1)()", ["unknown function"]),
        ("r(1)", ["unknown function"]),
        ("9**9**9", ["exponents must be numbers"]),
        ("10**10000", ["exponent 10000 is too large"]),
        ("1/0", ["not finite"]),
        ("1" * 310, ["too large"]),
        ("1+" * 300 + "1", ["params.r", "at most 400 characters"]),
        ("-(" * 60 + "1" + ")" * 60, ["nested too deeply"]),
    ],
)
def test_hostile_expressions_are_refused_in_one_line(
    tmp_path: Path, expression: str, words: list[str]
) -> None:
    curve = json.dumps({"kind": "circle", "params": {"r": expression}})
    path = write_scene(tmp_path, figure_scene(f'{{"curves": [{curve}]}}'))
    refused(cli("render", str(path), "-o", "x.mp4", cwd=tmp_path), "s.json", *words)
    only(tmp_path, "s.json")


# -- inline figures validated as data ------------------------------------------------------


@pytest.mark.parametrize(
    ("figure", "words"),
    [
        (f'{{"pots": [1, 2], "curves": [{CIRCLE}]}}', ["figure.pots", "dictionary"]),
        ('{"curves": {"a": 1}}', ["figure.curves", "list"]),
        ('{"curves": [{"kind": "circle", "samples": "many"}]}', ["samples", "integer"]),
        ('{"curves": [{"kind": "circle", "samples": 1e400}]}', ["too large"]),
        (f'{{"place": {{"x": "left", "y": 0, "scale": 1}}, "curves": [{CIRCLE}]}}', ["place.x"]),
        (f'{{"place": {{"x": 0, "y": 0, "scale": 0}}, "curves": [{CIRCLE}]}}', ["place.scale"]),
        (f'{{"place": {{"x": 0, "y": 0, "scale": -2}}, "curves": [{CIRCLE}]}}', ["place.scale"]),
        (f'{{"styles": {{"a": {{"width": 1e308}}}}, "curves": [{CIRCLE}]}}', ["styles.a.width"]),
        (f'{{"styles": {{"a": {{"width": -3}}}}, "curves": [{CIRCLE}]}}', ["styles.a.width"]),
        (f'{{"styles": {{"a": {{"width": true}}}}, "curves": [{CIRCLE}]}}', ["styles.a.width"]),
        (f'{{"pots": {{"t": {{}}}}, "curves": [{CIRCLE}]}}', ["pot name 't' is taken"]),
        (f'{{"pots": {{"a": {{"range": [1, 0]}}}}, "curves": [{CIRCLE}]}}', ["range"]),
        ('{"curves": [{"kind": "blob"}]}', ["curves[0]", "kind"]),
        ('{"curves": [{"kind": "circle", "transforms": [["spin", 1]]}]}', ["transforms[0]"]),
        ('{"curves": [{"kind": "circle", "style": "nope"}]}', ["style 'nope' does not exist"]),
    ],
)
def test_inline_figures_are_checked_as_data(tmp_path: Path, figure: str, words: list[str]) -> None:
    path = write_scene(tmp_path, figure_scene(figure))
    refused(cli("render", str(path), "-o", "x.mp4", cwd=tmp_path), "s.json", *words)
    only(tmp_path, "s.json")


# -- numbers at the edges ---------------------------------------------------------------------


def wave_text() -> str:
    return (EXAMPLES / "wave.json").read_text()


@pytest.mark.parametrize(
    ("old", "new", "words"),
    [
        ("[150.0, 148.0, \"start\"]", "[1e308, 148.0, \"start\"]", ["drawings.down.points[0][0]"]),
        ("[150.0, 148.0, \"start\"]", "[1e200, 148.0, \"start\"]", ["drawings.down.points[0][0]"]),
        ("[150.0, 148.0, \"start\"]", "[1e400, 148.0, \"start\"]", ["too large"]),
        ('"fps": 12', '"fps": 1e-300', ["canvas.fps"]),
        ('"width": 4,', '"width": true,', ["width"]),
        ('"frames": 13', '"frames": 1000000000', ["frames"]),
        ('"timing": {"ease": "in_out", "family": "sine"}', '"timing": {"spacing": [0, 1e308, 1]}',
         ["spacing"]),
    ],
)  # fmt: skip
def test_numbers_out_of_range_are_refused_naming_the_field(
    tmp_path: Path, old: str, new: str, words: list[str]
) -> None:
    text = wave_text()
    assert old in text
    path = write_scene(tmp_path, text.replace(old, new, 1))
    refused(cli("render", str(path), "-o", "x.mp4", cwd=tmp_path), "s.json", *words)
    only(tmp_path, "s.json")


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--fps", "nan"], ["--fps"]),
        (["--fps", "1e-300"], ["--fps"]),
        (["--fps", "1e400"], ["--fps"]),
        (["--tolerance", "inf"], ["--tolerance"]),
        (["--tolerance", "nan"], ["--tolerance"]),
        (["--tolerance", "1e-300"], ["--tolerance"]),
        (["--size", "0x10"], ["--size"]),
        (["--frames", "0-3"], ["--frames"]),
        (["--workers", "0"], ["--workers"]),
        (["--paper", "napkin"], ["--paper"]),
        (["--crf", "99"], ["--crf"]),
    ],
)
def test_options_out_of_range_are_refused_naming_the_option(
    tmp_path: Path, args: list[str], words: list[str]
) -> None:
    result = cli("render", str(EXAMPLES / "wave.json"), "-o", "x.mp4", *args, cwd=tmp_path)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    for w in words:
        assert w in result.stderr
    only(tmp_path)


def test_a_crf_beyond_h264s_range_is_refused_for_mp4_and_taken_for_webm(tmp_path: Path) -> None:
    """x264 would clamp a constant rate factor above 51 without a word: refused, naming the
    range; VP9 takes up to 63."""
    mp4 = cli("render", WAVE, "-o", "x.mp4", "--crf", "52", "--frames", "1-2", cwd=tmp_path)
    refused(mp4, "--crf", "0 to 51", "52")
    only(tmp_path)
    webm = cli("render", WAVE, "-o", "x.webm", "--crf", "63", "--frames", "1-2", cwd=tmp_path)
    assert webm.returncode == 0, webm.stderr
    only(tmp_path, "x.webm")


def test_the_crf_help_gives_the_encoders_defaults() -> None:
    from inbetweener.backends.video import VP9_CRF, X264_CRF, X264_CRF_SMALL, x264_crf
    from inbetweener.records import FLAGS

    text = FLAGS["crf"].help
    assert f"default {X264_CRF} at 1080 rows, down to {X264_CRF_SMALL} at 480" in text
    assert f"default {VP9_CRF})" in text
    assert (x264_crf(2160), x264_crf(1080), x264_crf(720), x264_crf(480), x264_crf(64)) == (
        X264_CRF,
        X264_CRF,
        30,
        X264_CRF_SMALL,
        X264_CRF_SMALL,
    )


def test_plotter_margin_that_leaves_no_paper(tmp_path: Path) -> None:
    result = cli("render", str(EXAMPLES / "wave.json"), "-o", "x.hpgl", "--margin", "105",
                 "--frames", "1", cwd=tmp_path)  # fmt: skip
    refused(result, "margin", "105", "a4")
    only(tmp_path)


@pytest.mark.parametrize(
    ("change", "words"),
    [
        ({"surface": {"ellipsoid": [0, 1, 1]}}, ["surface.ellipsoid[0]"]),
        ({"surface": {"expression": "1", "extent": [0, 0]}}, ["surface.extent[0]"]),
        ({"view": {"scale": 1e308}}, ["view.scale"]),
        ({"tracks": {"yaw": {"keys": [[0, 1e300]]}}}, ["tracks.yaw.keys[0][1]"]),
        ({"tracks": {"roll": {"keys": [[5, 1], [2, 3]]}}}, ["tracks.roll", "must increase"]),
    ],
)
def test_turn_shots_at_the_edges(tmp_path: Path, change: dict[str, Any], words: list[str]) -> None:
    doc = json.loads((EXAMPLES / "head_turn.json").read_text())
    doc["layers"][0]["shots"][0].update(change)
    path = write_scene(tmp_path, doc)
    refused(
        cli("render", str(path), "-o", "x.png", "--frames", "1", cwd=tmp_path), "s.json", *words
    )
    only(tmp_path, "s.json")


# -- runaway work from small input ------------------------------------------------------------


def test_long_shots_render_one_frame_quickly(tmp_path: Path) -> None:
    doc = json.loads((EXAMPLES / "head_turn.json").read_text())
    doc["layers"][0]["shots"] = doc["layers"][0]["shots"][:1]
    doc["layers"][0]["shots"][0]["frames"] = 100_000
    doc["layers"].append(
        {"name": "obaq", "shots": [{"kind": "analog", "figure": "obaq", "frames": 100_000}]}
    )
    path = write_scene(tmp_path, doc)
    result = cli(
        "render", str(path), "-o", "one.png", "--frames", "99999", cwd=tmp_path, timeout=30
    )
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "one.png").stat().st_size > 1000


@pytest.mark.parametrize("sheet", ["contact", "onion"])
def test_sheets_of_too_many_frames_are_refused_with_the_size(tmp_path: Path, sheet: str) -> None:
    shot = {"kind": "hold", "drawing": "a", "frames": 100000}
    doc = {"version": 2, "drawings": {"a": {"points": [[0, 0, "start"], [9, 9, "end"]]}},
           "layers": [{"name": "l", "shots": [shot]}]}  # fmt: skip
    path = write_scene(tmp_path, doc)
    result = cli("render", str(path), "-o", "sheet.png", "--sheet", sheet, cwd=tmp_path, timeout=30)
    refused(result, "sheet.png", "100000 frames")
    only(tmp_path, "s.json")


def test_smoothing_too_finely_is_refused_with_how_much_it_would_take(tmp_path: Path) -> None:
    d = tmp_path / "d.json"
    d.write_text(json.dumps({"points": [[0, 0, "start"], [500, 900, "smooth"], [1000, 0, "end"]]}))
    result = cli("smooth", str(d), "--tolerance", "1e-12", cwd=tmp_path, timeout=30)
    assert result.returncode == 2 and "--tolerance" in result.stderr


# -- files ----------------------------------------------------------------------------------------


def test_output_that_is_an_existing_file_without_suffix(tmp_path: Path) -> None:
    (tmp_path / "notes").write_text("mine")
    refused(cli("render", str(EXAMPLES / "wave.json"), "-o", "notes", cwd=tmp_path), "notes",
            "not a folder")  # fmt: skip
    assert (tmp_path / "notes").read_text() == "mine"


def test_output_to_dev_null_and_under_a_file(tmp_path: Path) -> None:
    refused(
        cli("render", str(EXAMPLES / "wave.json"), "-o", "/dev/null", cwd=tmp_path), "/dev/null"
    )
    (tmp_path / "afile").write_text("x")
    refused(cli("render", str(EXAMPLES / "wave.json"), "-o", "afile/sub/", cwd=tmp_path), "afile")
    only(tmp_path, "afile")


def test_read_only_folder(tmp_path: Path) -> None:
    """Run without root's power over permissions (CI runs as root): the folder is read-only."""
    ro = tmp_path / "ro"
    ro.mkdir(mode=0o555)
    result = subprocess.run(
        [*unprivileged(), sys.executable, "-m", "inbetweener", "render",
         str(EXAMPLES / "wave.json"), "-o", "ro/x.mp4"],
        cwd=tmp_path, capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    refused(result, "ro")
    assert list(ro.iterdir()) == []


def small_mount(folder: Path, options: str):  # type: ignore[no-untyped-def]
    """A 64 kB tmpfs mounted on ``folder`` with ``options`` for the test's length (mounting
    needs root; the test is skipped elsewhere, and fails in CI, where it must run)."""
    folder.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", f"{options}size=64k", "tmpfs",
                           str(folder)], capture_output=True)  # fmt: skip
    if done.returncode != 0:
        why = f"cannot mount a small file system here: {done.stderr.decode().strip()[:200]}"
        if os.environ.get("CI"):
            pytest.fail(why)
        pytest.skip(why)
    yield folder
    subprocess.run(["umount", str(folder)], check=False)


@pytest.fixture
def full_disk(tmp_path: Path):  # type: ignore[no-untyped-def]
    """A folder on a 64 kB file system."""
    yield from small_mount(tmp_path / "full", "")


@pytest.mark.parametrize(
    "out", ["x.mp4", "x.webm", "x.gif", "x.png", "x.svg", "x.hpgl", "seq/", "sheet.png"]
)
def test_a_full_disk_is_one_line_and_leaves_nothing(full_disk: Path, out: str) -> None:
    extra = ["--sheet", "contact"] if out == "sheet.png" else []
    extra += ["--frames", "3"] if out in ("x.png", "x.svg") else []
    extra += ["--frames", "1-24"] if out in ("x.gif", "x.hpgl") else []  # written at the end
    # 52 of the 64 kB taken: a frame of Bézier paths (about 23 kB) must not fit, and a film
    # fills the disk within its first frames.
    (full_disk / "filler.json").write_bytes(b" " * 52_000)
    result = cli("render", str(EXAMPLES / "walk.json"), "-o", str(full_disk / out), "-q", "--size",
                 "1280x720", *extra, cwd=full_disk.parent)  # fmt: skip
    refused(result, "No space left on device")
    leftovers = [p for p in full_disk.rglob("*") if p.is_file() and p.suffix != ".json"]
    assert leftovers == [], leftovers


def test_reading_a_device_or_a_huge_file(tmp_path: Path) -> None:
    refused(cli("render", "/dev/zero", "-o", "x.mp4", cwd=tmp_path, timeout=20), "/dev/zero",
            "not a regular file")  # fmt: skip
    big = tmp_path / "big.json"
    with big.open("wb") as f:
        f.truncate(200_000_000)  # sparse: takes no room
    refused(cli("render", str(big), "-o", "x.mp4", cwd=tmp_path, timeout=20), "big.json", "200 MB")
    only(tmp_path, "big.json")


def test_json_nested_a_thousand_deep(tmp_path: Path) -> None:
    path = write_scene(tmp_path, "[" * 1000 + "]" * 1000)
    refused(cli("render", str(path), "-o", "x.mp4", cwd=tmp_path), "s.json")
    path = write_scene(tmp_path, '{"version": 2, "layers": ' + "[" * 1000 + "]" * 1000 + "}")
    refused(cli("render", str(path), "-o", "x.mp4", cwd=tmp_path), "s.json")


def test_the_output_is_never_the_input(tmp_path: Path) -> None:
    scene = tmp_path / "scene.json"
    scene.write_text(wave_text())
    refused(cli("frames", "scene.json", "-o", "scene.json", cwd=tmp_path), "scene.json")
    svg = tmp_path / "scene.svg"
    svg.write_text(wave_text())
    refused(
        cli("render", "scene.svg", "-o", "scene.svg", "--frames", "1", cwd=tmp_path), "scene.svg"
    )
    assert scene.read_text() == svg.read_text() == wave_text()


def test_a_stroke_style_key_that_only_looks_like_a_number(tmp_path: Path) -> None:
    doc = json.loads(wave_text())
    doc["drawings"]["down"]["stroke_styles"]["²"] = "skin"
    path = write_scene(tmp_path, doc)
    refused(cli("render", str(path), "-o", "x.mp4", cwd=tmp_path), "s.json", "stroke_styles")


def test_drawing_errors_name_the_file_and_the_point(tmp_path: Path) -> None:
    d = tmp_path / "d.json"
    d.write_text(json.dumps({"points": [[0, 0, "start"], [5, 5, "smooth"], [9, 9, "start"]]}))
    refused(cli("smooth", str(d), cwd=tmp_path), "d.json", "point 2")
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    a.write_text(json.dumps({"points": [[0, 0, "start"], [9, 9, "end"]]}))
    b.write_text(json.dumps({"points": [[0, 0, "start"], [9, 9, "end"], [1, 1, "start"],
                                        [2, 2, "end"]]}))  # fmt: skip
    refused(cli("align", str(a), str(b), "-o", "a2.json", "b2.json", cwd=tmp_path), "a.json",
            "b.json")  # fmt: skip


# -- the command line's promises, to the letter (issue 23) ------------------------------------


WAVE = str(EXAMPLES / "wave.json")  # 35 frames at 12 fps, 640x480


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["render", WAVE, "-o", "x.mp4", "--fps", "nan"], ["error: --fps: ", "nan"]),
        (["render", WAVE, "-o", "x.mp4", "--workers", "0"], ["error: --workers: "]),
        (["render", WAVE, "-o", "x.mp4", "--sheet", "nope"], ["error: --sheet: ", "nope"]),
        (["render", WAVE, "-o", "x.mp4", "--bogus"], ["--bogus", "render --help"]),
        (["render", WAVE], ["--output"]),
        (["nosuch"], ["nosuch"]),
        (["--bogus"], ["--bogus"]),
    ],
)
def test_option_errors_are_one_line_in_the_project_form(
    tmp_path: Path, args: list[str], words: list[str]
) -> None:
    result = cli(*args, cwd=tmp_path)
    refused(result, *words)
    assert result.stderr.startswith("error: ") and "Usage:" not in result.stderr
    only(tmp_path)


@pytest.fixture
def read_only_mount(tmp_path: Path):  # type: ignore[no-untyped-def]
    """A read-only file system (as root, a read-only folder is no obstacle)."""
    yield from small_mount(tmp_path / "ro", "ro,")


@pytest.mark.parametrize(
    ("out", "extra", "words"),
    [
        ("missing/dir/x.mp4", [], ["missing/dir/x.mp4", "does not exist"]),
        ("x.mp4", ["--sheet", "contact"], ["x.mp4", ".png or .svg"]),
        ("/proc/x.mp4", [], ["/proc/x.mp4", "cannot be written"]),
        ("/proc/seq/", [], ["/proc/seq", "cannot be written"]),
        ("x.gif", ["--fps", "240"], ["x.gif", "at most 50 frames a second"]),
    ],
)
def test_outputs_are_checked_before_any_work(
    tmp_path: Path, out: str, extra: list[str], words: list[str]
) -> None:
    result = cli("render", WAVE, "-o", out, *extra, cwd=tmp_path)
    refused(result, *words)  # one line: no progress bar was drawn
    assert result.stdout == ""
    only(tmp_path)


def test_a_read_only_file_system_is_refused_before_any_work(read_only_mount: Path) -> None:
    result = cli("render", WAVE, "-o", "ro/x.mp4", cwd=read_only_mount.parent)
    refused(result, "ro/x.mp4", "Read-only file system")
    assert result.stdout == ""


def test_a_range_past_the_end_is_cut_with_a_warning(tmp_path: Path) -> None:
    result = cli("render", WAVE, "-o", "x.mp4", "--frames", "30-40", "-q", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("warning: --frames 30-40"), result.stderr
    assert "30-35" in lines[0] and "35 frames" in lines[0]


def test_an_odd_film_size_is_said(tmp_path: Path) -> None:
    result = cli("render", WAVE, "-o", "x.mp4", "--size", "641x481", "--frames", "1-2", "-q",
                 cwd=tmp_path)  # fmt: skip
    assert result.returncode == 0, result.stderr
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("warning: --size 641x481"), result.stderr
    assert "642x482" in lines[0]


def test_frame_zero_is_below_the_first_frame_not_an_empty_range(tmp_path: Path) -> None:
    result = cli("render", WAVE, "-o", "x.mp4", "--frames", "0-10", cwd=tmp_path)
    refused(result, "--frames", "0-10", "before the first frame", "count from 1")
    assert "empty" not in result.stderr


def test_a_resumed_render_says_what_it_wrote(tmp_path: Path) -> None:
    first = cli("render", WAVE, "-o", "seq/", "--frames", "1-3", cwd=tmp_path)
    assert first.returncode == 0, first.stderr
    again = cli("render", WAVE, "-o", "seq/", "--frames", "1-5", cwd=tmp_path)
    assert again.returncode == 0, again.stderr
    assert again.stderr.splitlines()[-1] == "wrote 2 frames to seq (3 already there)"


def gif_durations(path: Path) -> list[int]:
    from PIL import Image

    with Image.open(path) as im:
        out = []
        for k in range(getattr(im, "n_frames", 1)):
            im.seek(k)
            out.append(int(im.info["duration"]))
    return out


@pytest.mark.parametrize(("fps", "frames"), [(24, "1-48"), (12, "1-24"), (50, "1-100")])
def test_gif_delays_carry_their_remainder(tmp_path: Path, fps: int, frames: str) -> None:
    result = cli("render", WAVE, "-o", "x.gif", "--fps", str(fps), "--frames", frames, "-q",
                 "--size", "64x48", cwd=tmp_path)  # fmt: skip
    assert result.returncode == 0, result.stderr
    durations = gif_durations(tmp_path / "x.gif")
    assert sum(durations) == 2000  # 2 s (identical frames may be merged, their time kept)
    assert min(durations) >= 20


def test_gif_above_50_fps_is_refused(tmp_path: Path) -> None:
    result = cli("render", WAVE, "-o", "x.gif", "--fps", "240", "-q", cwd=tmp_path)
    refused(result, "x.gif", "at most 50 frames a second", "240")
    only(tmp_path)


@pytest.mark.parametrize(
    "args",
    [
        ["render", WAVE, "-o", "x.png", "--frames", "3"],
        ["render", WAVE, "-o", "seq/", "--frames", "1-2"],
        ["upgrade", str(ROOT / "tests/data/v1/wave.json"), "-o", "v2.json"],
        ["frames", WAVE, "-o", "f.json"],
        ["import", str(EXAMPLES / "keys.svg"), "--scene", "-o", "k.json"],
        ["align", str(EXAMPLES / "drawings/wing-up.json"),
         str(EXAMPLES / "drawings/wing-down.json"), "-o", "a.json", "b.json"],
    ],
)  # fmt: skip
def test_commands_that_write_files_say_so_on_stderr_only(tmp_path: Path, args: list[str]) -> None:
    result = cli(*args, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stdout == ""
    assert "wrote" in result.stderr


def test_sigterm_exits_143(tmp_path: Path) -> None:
    import signal
    import time

    proc = subprocess.Popen(
        [sys.executable, "-m", "inbetweener", "render", str(EXAMPLES / "walk.json"), "-o", "w.mp4",
         "--size", "1920x1080", "-q"], cwd=tmp_path, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    end = time.monotonic() + 60
    while not any(".part" in p.name for p in tmp_path.iterdir()):
        assert time.monotonic() < end and proc.poll() is None, "the render did not start"
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert "Traceback" not in err and "terminated" in err
    assert not (tmp_path / "w.mp4").exists()


def test_frames_takes_a_range_as_render_does(tmp_path: Path) -> None:
    result = cli("frames", WAVE, "--frames", "2-3", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    doc = json.loads(result.stdout)
    assert [f["index"] for f in doc["frames"]] == [1, 2]  # frames 2-3, indexed from 0
    refused(cli("frames", WAVE, "--frames", "0-3", cwd=tmp_path), "--frames", "count from 1")


@pytest.mark.parametrize("name", ["wave.json", "wave.svg"])
def test_importing_json_says_it_expects_svg(tmp_path: Path, name: str) -> None:
    (tmp_path / name).write_text(wave_text())
    result = cli("import", name, cwd=tmp_path)
    refused(result, name, "expects an SVG file", "JSON")
    assert "itself" not in result.stderr
    only(tmp_path, name)


def readme_section(title: str) -> str:
    text = (ROOT / "README.md").read_text()
    start = text.index(f"## {title}")
    return text[start : text.index("\n## ", start + 1)]


def test_an_existing_output_is_replaced_whole_as_the_readme_says(tmp_path: Path) -> None:
    promise = readme_section("What is guaranteed")
    assert "overwritten" not in promise and "replaced, and only by a complete file" in promise
    (tmp_path / "x.png").write_bytes(b"an older picture")
    result = cli("render", WAVE, "-o", "x.png", "--frames", "4", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "x.png").read_bytes().startswith(b"\x89PNG")
    only(tmp_path, "x.png")


def test_the_readme_says_where_frames_count_from_1_and_from_0() -> None:
    text = (ROOT / "README.md").read_text()
    first = next(p for p in text.split("\n\n") if "frame" in p.lower() and not p.startswith("#"))
    for surface in ("command line", "file names", "sheets", "Python API", "frames JSON"):
        assert surface in first, surface
    assert "count from 1" in first and "count from 0" in first


# -- held-out classes (issue 23): runaway work refused at once, with what it would cost -------


def hold_scene(
    frames: int = 3, *, shots: int = 1, fps: float = 12, size: tuple[int, int] = (64, 48),
    start: int | str = 0, points: int = 3,
) -> dict[str, Any]:  # fmt: skip
    rows = [[i % 50, i // 50, "smooth"] for i in range(points)]
    rows[0][2], rows[-1][2] = "start", "end"
    return {
        "version": 2,
        "canvas": {"width": size[0], "height": size[1], "fps": fps},
        "drawings": {"a": {"points": rows}},
        "layers": [{"name": "l", "start": start,
                    "shots": [{"kind": "hold", "drawing": "a", "frames": frames}] * shots}],
    }  # fmt: skip


@pytest.mark.parametrize(
    ("out", "words"),
    [
        ("x.mp4", ["16384x16384", "1.0 GiB", "8192x8192"]),
        ("x.png", ["16384x16384", "1.0 GiB", "8192x8192"]),
    ],
)
def test_a_huge_canvas_is_refused_with_the_memory_it_needs(
    tmp_path: Path, out: str, words: list[str]
) -> None:
    path = write_scene(tmp_path, hold_scene(size=(16384, 16384)))
    result = cli("render", str(path), "-o", out, "--frames", "1", cwd=tmp_path, timeout=30)
    refused(result, out, *words)
    only(tmp_path, "s.json")


@pytest.mark.parametrize(
    ("out", "words"),
    [("x.mp4", ["262,144 macroblocks", "H.264", "139,264"]), ("x.webm", ["VP9", "4096x4096"])],
)
def test_a_film_beyond_its_codec_is_refused(tmp_path: Path, out: str, words: list[str]) -> None:
    path = write_scene(tmp_path, hold_scene())
    result = cli("render", str(path), "-o", out, "--size", "8192x8192", cwd=tmp_path, timeout=30)
    refused(result, out, "--size 8192x8192", *words)
    only(tmp_path, "s.json")


@pytest.mark.parametrize(
    ("doc", "words"),
    [
        (hold_scene(start="100000000s"), ["layers[0].start", "1,200,000,000", "10,000,000"]),
        (hold_scene(start="9" * 400 + "s"), ["layers[0].start", "at most 10,000,000 frames"]),
        (hold_scene(100_000, shots=10_000), ["layers[0]:", "1,000,000,000", "10,000,000"]),
        (hold_scene(100_000, shots=101), ["layers[0]:", "10,100,000", "10,000,000"]),
    ],
)
@pytest.mark.parametrize("command", ["render", "check"])
def test_a_scene_too_long_is_refused_when_it_loads(
    tmp_path: Path, doc: dict[str, Any], words: list[str], command: str
) -> None:
    path = write_scene(tmp_path, doc)
    args = ["-o", "x.mp4", "--frames", "1"] if command == "render" else []
    refused(cli(command, str(path), *args, cwd=tmp_path, timeout=30), "s.json", *words)
    only(tmp_path, "s.json")


def test_a_thousand_keys_of_100000_frames_are_refused_at_once(tmp_path: Path) -> None:
    keys = {f"k{i}": {"points": [[0, 0, "start"], [10, 5 + i % 3, "smooth"], [20, 0, "end"]]}
            for i in range(1000)}  # fmt: skip
    doc = {"version": 2, "drawings": keys,
           "layers": [{"name": "l", "shots": [{"kind": "type1", "keys": list(keys),
                                               "frames": 100_000}]}]}  # fmt: skip
    path = write_scene(tmp_path, doc)
    result = cli("render", str(path), "-o", "x.mp4", cwd=tmp_path, timeout=30)
    refused(result, "s.json", "layers[0]", "99,899,002", "at most 10,000,000 frames")


def test_a_slow_scene_at_a_fast_rate_is_refused_with_its_frame_count(tmp_path: Path) -> None:
    path = write_scene(tmp_path, hold_scene(100_000, fps=0.01))
    result = cli("render", str(path), "-o", "x.mp4", "--fps", "240", "--frames", "1",
                 cwd=tmp_path, timeout=30)  # fmt: skip
    refused(result, "fps", "2,400,000,000 frames", "10,000,000")
    only(tmp_path, "s.json")


def test_the_last_frame_of_the_longest_scene_renders(tmp_path: Path) -> None:
    """One bound for scenes and for --frames: every frame of an allowed scene can be named."""
    path = write_scene(tmp_path, hold_scene(100_000, shots=100))
    result = cli("render", str(path), "-o", "x.png", "--frames", "10000000", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    refused(cli("render", str(path), "-o", "x.png", "--frames", "10000001", cwd=tmp_path),
            "--frames", "10,000,000")  # fmt: skip


# (A GIF frame stores 655.35 s, longer than the slowest rate, 0.01 fps, lasts: `--fps 0.001`
# is refused as a rate, before any writer.)
@pytest.mark.parametrize(
    ("out", "fps", "words"),
    [
        ("x.gif", "0.001", ["--fps", "0.01 to 240"]),
        ("x.apng", "0.01", ["x.apng", "100 s", "65.534 s"]),
    ],
)
def test_an_animation_frame_longer_than_its_format_stores(
    tmp_path: Path, out: str, fps: str, words: list[str]
) -> None:
    path = write_scene(tmp_path, hold_scene())
    result = cli("render", str(path), "-o", out, "--fps", fps, cwd=tmp_path, timeout=30)
    refused(result, *words)
    only(tmp_path, "s.json")


def test_an_animation_that_would_not_fit_in_memory_is_refused(tmp_path: Path) -> None:
    path = write_scene(tmp_path, hold_scene(100_000, shots=10))
    result = cli("render", str(path), "-o", "x.gif", cwd=tmp_path, timeout=30)
    refused(result, "x.gif", "1,000,000 frames of 64x48", "2.9 GiB")
    only(tmp_path, "s.json")


def test_frames_json_is_written_as_a_stream(tmp_path: Path) -> None:
    """The first frames come out at once, long before a million frames are made."""
    import selectors

    path = write_scene(tmp_path, hold_scene(100_000, shots=10))
    proc = subprocess.Popen(
        [sys.executable, "-m", "inbetweener", "frames", str(path)],
        cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
    )  # fmt: skip
    try:
        assert proc.stdout is not None
        with selectors.DefaultSelector() as sel:
            sel.register(proc.stdout, selectors.EVENT_READ)
            assert sel.select(timeout=60), "nothing written in 60 s"
        head = proc.stdout.read(4096)
    finally:
        proc.kill()
        proc.wait()
    assert head.startswith(b'{"format":"inbetweener/frames","version":2,')
    assert b'"frame_count":1000000,"frames":[{"index":0,' in head


def test_frames_json_too_large_is_refused_with_its_size(tmp_path: Path) -> None:
    path = write_scene(tmp_path, hold_scene(100_000, points=2000))
    result = cli("frames", str(path), "-o", "f.json", cwd=tmp_path, timeout=30)
    refused(result, "s.json", "100,000 frames of 2,000 points", "5.6 GiB", "--frames")
    only(tmp_path, "s.json")


# -- held-out classes (issue 23): --dask addresses, one line within seconds -------------------


@pytest.mark.parametrize(
    ("address", "words"),
    [
        ("", ["--dask", "empty address"]),
        ("localhost", ["--dask localhost", "no port", "tcp://localhost:8786"]),
        ("http://localhost:8787", ["dashboard", "tcp://HOST:8786"]),
        ("inproc://abc", ["inproc://", "same process"]),
        ("tls://localhost:8786", ["tls://", "certificates"]),
        ("ucx://localhost:8786", ["ucx://", "UCX"]),
        ("gopher://localhost:70", ["gopher://", "expected tcp://HOST:PORT"]),
        ("localhost:99999", ["localhost:99999", "out of range"]),
        ("tcp://nowhere.invalid:8786", ["unknown host 'nowhere.invalid'"]),
    ],
)
def test_bad_dask_addresses_are_one_line_at_once(
    tmp_path: Path, address: str, words: list[str]
) -> None:
    result = cli("render", WAVE, "-o", "x.mp4", "--frames", "1-2", "-q", "--dask", address,
                 cwd=tmp_path, timeout=30)  # fmt: skip
    refused(result, *words)
    only(tmp_path)


def free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def test_dask_to_a_closed_port_is_one_line_at_once(tmp_path: Path) -> None:
    address = f"tcp://127.0.0.1:{free_port()}"
    result = cli("render", WAVE, "-o", "x.mp4", "--frames", "1-2", "-q", "--dask", address,
                 cwd=tmp_path, timeout=30)  # fmt: skip
    refused(result, address, "cannot connect")
    only(tmp_path)


def test_dask_to_a_web_server_is_refused_within_seconds(tmp_path: Path) -> None:
    """An HTTP server's reply read as Dask's message length would be 3 EiB: the probe asks
    for the scheduler's handshake first, and an HTTP server sends nothing until asked."""
    import http.server
    import threading

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), http.server.SimpleHTTPRequestHandler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        address = f"tcp://127.0.0.1:{server.server_address[1]}"
        result = cli("render", WAVE, "-o", "x.mp4", "--frames", "1-2", "-q", "--dask", address,
                     cwd=tmp_path, timeout=30)  # fmt: skip
    finally:
        server.shutdown()
        server.server_close()
    refused(result, address, "no Dask scheduler answered within 5 s")
    only(tmp_path)


def test_dask_to_a_real_scheduler_renders(tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=":0",
        protocol="tcp://", host="127.0.0.1",
    ) as cluster:  # fmt: skip
        address = cluster.scheduler_address
        result = cli("render", WAVE, "-o", "seq/", "--frames", "1-2", "-q", "--size", "64x48",
                     "--dask", address, cwd=tmp_path, timeout=120)  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in (tmp_path / "seq").glob("*.png")) == [
        "frame_00001.png", "frame_00002.png"
    ]  # fmt: skip


# -- held-out classes (issue 23): outputs and special files -----------------------------------

V1_WAVE = str(ROOT / "tests/data/v1/wave.json")
WING_UP = str(EXAMPLES / "drawings/wing-up.json")
WING_DOWN = str(EXAMPLES / "drawings/wing-down.json")


def writing_commands(out: str) -> list[list[str]]:
    return [
        ["frames", WAVE, "--frames", "1", "-o", out],
        ["upgrade", V1_WAVE, "-o", out],
        ["import", str(EXAMPLES / "keys.svg"), "-o", out],
        ["align", WING_UP, WING_DOWN, "-o", out, "other.json"],
    ]


@pytest.mark.parametrize("command", range(4), ids=["frames", "upgrade", "import", "align"])
@pytest.mark.parametrize("special", ["fifo", "device"])
def test_outputs_that_are_a_fifo_or_a_device_are_refused(
    tmp_path: Path, command: int, special: str
) -> None:
    """Never aimed at /dev/null itself: code that replaced it would break the machine."""
    import stat

    out = tmp_path / "out.json"
    if special == "fifo":
        os.mkfifo(out)
    else:
        try:  # a node like /dev/null's (character device 1, 3)
            os.mknod(out, 0o666 | stat.S_IFCHR, os.makedev(1, 3))
        except PermissionError:
            pytest.skip("making a device node needs root")
    result = cli(*writing_commands(str(out))[command], cwd=tmp_path, timeout=30)
    refused(result, "out.json", "a FIFO" if special == "fifo" else "a device", "never replaced")
    assert out.is_fifo() if special == "fifo" else out.is_char_device()
    only(tmp_path, "out.json")


def test_importing_a_fifo_is_refused_without_opening_it(tmp_path: Path) -> None:
    os.mkfifo(tmp_path / "in.svg")
    result = cli("import", "in.svg", cwd=tmp_path, timeout=30)
    refused(result, "in.svg", "not a regular file")


@pytest.mark.parametrize("command", range(4), ids=["frames", "upgrade", "import", "align"])
def test_names_over_255_bytes_are_one_line(tmp_path: Path, command: int) -> None:
    out = "a" * 300 + ".json"
    refused(cli(*writing_commands(out)[command], cwd=tmp_path, timeout=30), "255")
    only(tmp_path)


def test_a_name_just_under_255_bytes_is_written(tmp_path: Path) -> None:
    """The temporary beside it keeps only the first 100 bytes of the name."""
    out = "b" * 250 + ".json"
    result = cli("frames", WAVE, "--frames", "1", "-o", out, cwd=tmp_path, timeout=30)
    assert result.returncode == 0, result.stderr
    only(tmp_path, out)


@pytest.mark.parametrize("what", ["manifest", "frame"])
def test_a_sequence_whose_manifest_or_frame_is_a_fifo_does_not_block(
    tmp_path: Path, what: str
) -> None:
    seq = tmp_path / "seq"
    first = cli("render", WAVE, "-o", "seq/", "--frames", "1-2", "--size", "64x48", cwd=tmp_path)
    assert first.returncode == 0, first.stderr
    name = ".inbetweener-sequence.json" if what == "manifest" else "frame_00002.png"
    (seq / name).unlink()
    os.mkfifo(seq / name)
    result = cli("render", WAVE, "-o", "seq/", "--frames", "1-2", "--size", "64x48",
                 cwd=tmp_path, timeout=30)  # fmt: skip
    refused(result, f"seq/{name}", "is a FIFO")


def test_a_frame_of_a_resumed_sequence_replaced_by_a_folder(tmp_path: Path) -> None:
    first = cli("render", WAVE, "-o", "seq/", "--frames", "1-2", "--size", "64x48", cwd=tmp_path)
    assert first.returncode == 0, first.stderr
    (tmp_path / "seq/frame_00002.png").unlink()
    (tmp_path / "seq/frame_00002.png").mkdir()
    result = cli("render", WAVE, "-o", "seq/", "--frames", "1-2", "--size", "64x48", cwd=tmp_path)
    refused(result, "seq/frame_00002.png", "is a folder")


def closed_stdout(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    """The command run with its standard output closed (a shell's ``>&-``)."""
    return subprocess.run(
        [sys.executable, "-m", "inbetweener", *args], cwd=cwd, stdout=None, stderr=subprocess.PIPE,
        stdin=subprocess.DEVNULL, text=True, timeout=60, pass_fds=(), close_fds=True,
        preexec_fn=lambda: os.close(1),
    )  # fmt: skip


@pytest.mark.parametrize(
    "args", [["frames", WAVE, "--frames", "1"], ["smooth", WING_UP], ["check", WAVE]]
)
def test_data_to_a_closed_standard_output_is_one_line(tmp_path: Path, args: list[str]) -> None:
    refused(closed_stdout(*args, cwd=tmp_path), "standard output is closed")


def test_frames_into_a_pipe_closed_early_stops_quietly(tmp_path: Path) -> None:
    proc = subprocess.Popen(
        [sys.executable, "-m", "inbetweener", "frames", str(EXAMPLES / "walk.json")],
        cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
    )  # fmt: skip
    assert proc.stdout is not None and proc.stderr is not None
    assert proc.stdout.read(10) == b'{"format":'
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == 1
    assert "Traceback" not in err and "Exception ignored" not in err, err


# -- held-out classes (issue 23): a resumed frame matches the render ---------------------------


@pytest.mark.parametrize("fmt", ["png", "svg"])
def test_frames_of_another_size_are_refused_without_a_manifest(tmp_path: Path, fmt: str) -> None:
    first = cli("render", WAVE, "-o", "seq/", "--frames", "1-2", "--size", "64x48",
                "--format", fmt, cwd=tmp_path)  # fmt: skip
    assert first.returncode == 0, first.stderr
    (tmp_path / "seq/.inbetweener-sequence.json").unlink()
    again = cli("render", WAVE, "-o", "seq/", "--frames", "1-3", "--size", "80x60",
                "--format", fmt, cwd=tmp_path)  # fmt: skip
    refused(again, f"seq/frame_00001.{fmt}", "64x48", "80x60")
    only(tmp_path / "seq", f"frame_00001.{fmt}", f"frame_00002.{fmt}")  # nothing claims 80x60


def test_a_users_own_frame_of_another_size_is_not_kept(tmp_path: Path) -> None:
    from PIL import Image

    (tmp_path / "seq").mkdir()
    Image.new("RGB", (33, 33)).save(tmp_path / "seq/frame_00001.png")
    result = cli("render", WAVE, "-o", "seq/", "--frames", "1-3", "--size", "64x48", cwd=tmp_path)
    refused(result, "seq/frame_00001.png", "33x33", "64x48")


def test_a_frame_in_another_format_under_a_frames_name_is_refused(tmp_path: Path) -> None:
    from PIL import Image

    (tmp_path / "seq").mkdir()
    Image.new("RGB", (64, 48)).save(tmp_path / "seq/frame_00001.png", format="JPEG")
    result = cli("render", WAVE, "-o", "seq/", "--frames", "1-2", "--size", "64x48", cwd=tmp_path)
    refused(result, "seq/frame_00001.png", "JPEG", "64x48 PNG")


# -- held-out classes (issue 23): written files load --------------------------------------------


def wide_svg(label: str, width: float) -> str:
    layer = (
        '<g inkscape:groupmode="layer" inkscape:label="{label}"><path d="M10,{y} C50,{y0} '
        '90,{y1} 120,{y2}" stroke="black" stroke-width="{width}" fill="none"/></g>'
    )
    return (
        '<svg xmlns="http://www.w3.org/2000/svg" '
        'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" width="200" height="200">'
        + "".join(
            layer.format(label=label + tail, y=10 + d, y0=d, y1=40 + d, y2=100 + d, width=width)
            for d, tail in ((0, ""), (10, "x"))
        )
        + "</svg>"
    )


@pytest.mark.parametrize("layers", [False, True])
def test_an_imported_scene_is_one_the_scene_model_loads(tmp_path: Path, layers: bool) -> None:
    (tmp_path / "in.svg").write_text(wide_svg("L" * 150, 5000))
    args = ["--layers"] if layers else []
    result = cli("import", "in.svg", "--scene", *args, "-o", "s.json", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "stroke width 5000 is more than a scene allows; written as 1000" in result.stderr
    assert "label of 150 characters" in result.stderr and "150" in result.stderr
    check = cli("check", "s.json", cwd=tmp_path)
    assert check.returncode == 0, check.stderr
    doc = json.loads((tmp_path / "s.json").read_text())
    assert all(len(name) <= 100 for name in doc["drawings"])
    assert len(doc["drawings"]) == 2


# -- held-out classes (issue 23): values refused well -------------------------------------------


@pytest.mark.parametrize(("text", "kind"), [("[1, 2]", "a list"), ('"x"', "a string"),
                                            ("null", "null"), ("3", "a number")])  # fmt: skip
def test_upgrading_a_top_level_that_is_not_an_object(tmp_path: Path, text: str, kind: str) -> None:
    (tmp_path / "old.json").write_text(text)
    result = cli("upgrade", "old.json", "-o", "new.json", cwd=tmp_path)
    refused(result, "old.json", "expected a JSON object", kind)
    only(tmp_path, "old.json")


@pytest.mark.parametrize("digits", [310, 400])
def test_integers_with_no_float_in_a_drawing_are_refused_at_their_place(
    tmp_path: Path, digits: int
) -> None:
    (tmp_path / "d.json").write_text(
        '{"points": [[0, 0, "start"], [' + "9" * digits + ', 5, "smooth"], [20, 0, "end"]]}'
    )
    refused(cli("smooth", "d.json", cwd=tmp_path), "d.json", "points[1][0]", f"({digits} digits)")


def test_a_thousand_carried_layers_load_and_render(tmp_path: Path) -> None:
    """A chain of carried layers is placed without recursion (and in linear time)."""
    doc = hold_scene()
    for k in range(1, 1000):
        doc["layers"].append({"name": f"l{k}", "shots": doc["layers"][0]["shots"],
                              "carried_by": {"layer": doc["layers"][-1]["name"], "tip": 0,
                                             "base": 2}})  # fmt: skip
    path = write_scene(tmp_path, doc)
    result = cli("render", str(path), "-o", "x.png", "--frames", "2", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    import numpy as np
    from PIL import Image

    with Image.open(tmp_path / "x.png") as im:  # a picture with the layers drawn on it
        px = np.asarray(im.convert("RGB"))
    assert (px != px[0, 0]).any(axis=-1).sum() > 20


def test_a_newline_in_a_file_name_stays_on_one_line(tmp_path: Path) -> None:
    write_scene(tmp_path, "{ not json", name="new\nline.json")
    result = cli("check", "new\nline.json", cwd=tmp_path)
    refused(result, "new\\nline.json", "not valid JSON")


# -- held-out classes (issue 23): the Python API's inbetween names its argument --------------


def api_keys(points: int = 3) -> tuple[Any, Any]:
    from inbetweener import Drawing

    def rows(dy: float) -> list[tuple[float, float, str]]:
        out = [(float(i), float(i % 7) + dy, "smooth") for i in range(points)]
        return [(out[0][0], out[0][1], "start"), *out[1:-1], (out[-1][0], out[-1][1], "end")]

    return Drawing.from_rows(rows(0)), Drawing.from_rows(rows(10))


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"frames": 10**9}, ["frames:", "1,000,000,000", "10,000,000"]),
        ({"frames": 10**30}, ["frames:", "1e+30"]),
        ({"frames": 2.5}, ["frames:", "whole number"]),
        ({"frames": "10"}, ["frames:", "whole number"]),
        ({"frames": True}, ["frames:", "whole number"]),
        ({"frames": 10, "at": "abc"}, ["at:", "frame positions"]),
        ({"frames": 10, "at": [[1, 2], [3]]}, ["at:", "frame positions"]),
        ({"frames": 10, "at": [object()]}, ["at:", "frame positions"]),
        ({"frames": 10, "at": [10**400]}, ["at:", "frame positions"]),
        ({"frames": 10, "at": [[1, 2], [3, 4]]}, ["at:", "flat list"]),
        ({"frames": 10, "at": [1, float("nan")]}, ["at:", "at[1] is nan"]),
        ({"frames": 10, "parts": [1]}, ["parts[0]:", "expected a Part"]),
    ],
)
def test_inbetween_refuses_bad_arguments_naming_them(
    kwargs: dict[str, Any], words: list[str]
) -> None:
    from inbetweener import DrawingError, inbetween

    a, b = api_keys()
    with pytest.raises(DrawingError) as info:
        inbetween(a, b, **{"parts": [], **kwargs})
    for w in words:
        assert w in str(info.value), str(info.value)


@pytest.mark.parametrize("which", ["start", "end"])
def test_inbetween_refuses_keys_that_are_not_drawings(which: str) -> None:
    from inbetweener import DrawingError, inbetween

    a, b = api_keys()
    args = ([[0, 0]], b) if which == "start" else (a, "b")
    with pytest.raises(DrawingError, match=f"^{which}: expected a Drawing"):
        inbetween(*args, parts=[], frames=10)


def test_inbetween_too_large_at_once_says_its_size_and_asks_for_at() -> None:
    from inbetweener import DrawingError, inbetween

    a, b = api_keys(10_000)
    with pytest.raises(DrawingError, match=r"frames: 100,000 frames of 10,000 points .* 14.9 GiB"):
        inbetween(a, b, parts=[], frames=100_000)
    few = inbetween(a, b, parts=[], frames=100_000, at=[0, 50_000, 99_999])
    assert len(few) == 3


# -- held-out classes (issue 23): kills and signals ---------------------------------------------


def test_a_worker_killed_by_sigkill_is_one_line(tmp_path: Path) -> None:
    """As the OOM killer would: the render stops with one line and leaves no film."""
    import signal
    import time

    proc = subprocess.Popen(
        [sys.executable, "-m", "inbetweener", "render", str(EXAMPLES / "walk.json"), "-o", "w.mp4",
         "--size", "1280x720", "--workers", "2", "-q"], cwd=tmp_path, stderr=subprocess.PIPE,
        text=True,
    )  # fmt: skip
    children = Path(f"/proc/{proc.pid}/task/{proc.pid}/children")
    end = time.monotonic() + 60
    workers: list[int] = []
    while len(workers) < 2 or not any(".part" in p.name for p in tmp_path.iterdir()):
        assert time.monotonic() < end and proc.poll() is None, "the render did not start"
        time.sleep(0.05)
        workers = [int(pid) for pid in children.read_text().split()]
    os.kill(workers[-1], signal.SIGKILL)
    _, err = proc.communicate(timeout=60)
    lines = [line for line in err.splitlines() if line.strip()]
    assert proc.returncode == 2, err
    assert len(lines) == 1 and "a worker process ended" in lines[0], err
    assert "Traceback" not in err
    assert not (tmp_path / "w.mp4").exists()


def process_state(pid: int) -> str | None:
    """A process's state letter from /proc (R, S, T stopped, Z ended), None when gone."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except (FileNotFoundError, ProcessLookupError):
        return None
    return stat[stat.rindex(")") + 2]


def ended(pid: int) -> bool:
    return process_state(pid) in (None, "Z")


def group_members(pgid: int) -> list[int]:
    """The live processes of a process group (a zombie has ended)."""
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except (FileNotFoundError, ProcessLookupError):
            continue
        if int(fields[2]) == pgid and fields[0] != "Z":
            out.append(int(stat.parent.name))
    return out


def wait_for(condition: Any, what: str, seconds: float = 60) -> None:
    """Poll ``condition`` (a process's state, a file) until it holds, or fail saying what
    was waited for."""
    import time

    end = time.monotonic() + seconds
    while not condition():
        assert time.monotonic() < end, f"waited {seconds} s for {what}"
        time.sleep(0.01)


def start_render(tmp_path: Path, *options: str) -> subprocess.Popen[str]:
    """A render long enough to be stopped in, in a process group of its own (as a shell
    starts a command: Ctrl-C reaches the whole group)."""
    return subprocess.Popen(
        [sys.executable, "-m", "inbetweener", "render", str(EXAMPLES / "walk.json"),
         "--size", "1280x720", "-q", *options], cwd=tmp_path, stderr=subprocess.PIPE,
        text=True, start_new_session=True,
    )  # fmt: skip


def workers_of(proc: subprocess.Popen[str]) -> list[int]:
    children = Path(f"/proc/{proc.pid}/task/{proc.pid}/children")
    try:
        return [int(pid) for pid in children.read_text().split()]
    except FileNotFoundError:
        return []


def started(pid: int) -> bool:
    """Whether a render worker has set itself up: it ignores SIGINT (the parent's to
    handle) once its parent-death signal is set."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except (FileNotFoundError, ProcessLookupError):
        return False
    ignored = next(line.split()[1] for line in status.splitlines() if line.startswith("SigIgn"))
    return bool(int(ignored, 16) & (1 << (2 - 1)))  # SIGINT is signal 2


def kill_group(proc: subprocess.Popen[str]) -> None:
    """After a test: whatever is left of a render's group is killed (only that group)."""
    import signal

    for pid in group_members(proc.pid):
        with __import__("contextlib").suppress(ProcessLookupError):
            os.kill(pid, signal.SIGKILL)
    if proc.poll() is None:
        proc.kill()
    proc.communicate()


@pytest.mark.parametrize(
    ("workers", "when"),
    [("2", "the workers start"), ("2", "frames are drawn"), ("1", "frames are drawn")],
)
def test_ctrl_c_to_the_process_group_is_one_line(tmp_path: Path, workers: str, when: str) -> None:
    """Ctrl-C in a terminal signals every process of the group, the workers too: the render
    ends with exit code 130 and one line, whenever it lands (in a worker's start, in
    Python's fork handlers, in an import), and leaves neither a film nor a process."""
    import signal

    proc = start_render(tmp_path, "-o", "w.mp4", "--workers", workers)
    try:
        if when == "the workers start":
            wait_for(lambda: len(workers_of(proc)) >= 1 or proc.poll() is not None, when)
        else:
            wait_for(lambda: any(".part" in p.name for p in tmp_path.iterdir()), "the film")
            if workers != "1":
                wait_for(lambda: len(workers_of(proc)) == int(workers), "the workers")
        assert proc.poll() is None, "the render ended before it was interrupted"
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=60)
        lines = [line for line in err.splitlines() if line.strip()]
        assert proc.returncode == 130, err
        assert lines == ["interrupted"], err
        wait_for(lambda: not group_members(proc.pid), "the workers to end", 30)
        assert not (tmp_path / "w.mp4").exists()
    finally:
        kill_group(proc)


@pytest.mark.parametrize("out", ["w.mp4", "seq/"])
def test_sigterm_with_a_stopped_worker_does_not_hang(tmp_path: Path, out: str) -> None:
    """A worker stopped by SIGSTOP acts on nothing but SIGKILL and SIGCONT: the parent
    stopped by SIGTERM continues it and ends it, and exits 143 within seconds."""
    import signal

    proc = start_render(tmp_path, "-o", out, "--workers", "2")
    try:
        wait_for(lambda: len(workers_of(proc)) == 2, "the workers")
        stopped = workers_of(proc)[0]
        os.kill(stopped, signal.SIGSTOP)
        wait_for(lambda: process_state(stopped) == "T", "the worker to stop")
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
        assert proc.returncode == 143, err
        assert [line for line in err.splitlines() if line.strip()] == ["terminated"], err
        wait_for(lambda: ended(stopped), "the stopped worker to end", 30)
    finally:
        kill_group(proc)


def test_a_stopped_worker_ends_when_its_parent_is_killed(tmp_path: Path) -> None:
    """kill -9 of the parent, a worker stopped: the worker's parent-death signal is SIGKILL,
    which a stopped process acts on (SIGTERM would wait for a SIGCONT forever)."""
    import signal

    proc = start_render(tmp_path, "-o", "seq/", "--workers", "2")
    try:
        wait_for(lambda: len(workers_of(proc)) == 2, "the workers")
        workers = workers_of(proc)
        # Stopped once started: a process stopped before it runs a line of its own can
        # ask for nothing when its parent dies.
        wait_for(lambda: all(started(pid) for pid in workers), "the workers to start")
        os.kill(workers[0], signal.SIGSTOP)
        wait_for(lambda: process_state(workers[0]) == "T", "the worker to stop")
        proc.kill()
        proc.wait(timeout=60)
        for pid in workers:
            wait_for(lambda pid=pid: ended(pid), f"worker {pid} to end", 30)
    finally:
        kill_group(proc)


# -- held-out classes (issue 23): scale ----------------------------------------------------------


def many_strokes(folder: Path, name: str, strokes: int, points: int, *, seed: int = 0) -> str:
    """A drawing file of ``strokes`` open arcs of ``points`` points each, with a corner."""
    import numpy as np

    from inbetweener import Drawing
    from inbetweener.formats.drawing_json import save_drawing

    rng = np.random.default_rng(seed)
    rows: list[tuple[float, float, str]] = []
    for _ in range(strokes):
        cx, cy = rng.uniform(0, 4000, 2)
        r = rng.uniform(5, 40)
        for k, t in enumerate(np.linspace(0, 3, points)):
            kind = "start" if k == 0 else "end" if k == points - 1 else "smooth"
            rows.append((cx + r * np.cos(t), cy + r * np.sin(t), "corner" if k == 2 else kind))
    save_drawing(Drawing.from_rows(rows), folder / name)
    return name


def test_align_of_many_strokes_takes_time_linear_in_points(tmp_path: Path) -> None:
    """Keys of 1,000 strokes (6,000 and 9,000 points) align by index at once: each
    drawing is smoothed once, not once a stroke (which took the square of the strokes)."""
    a = many_strokes(tmp_path, "a.json", 1000, 6)
    b = many_strokes(tmp_path, "b.json", 1000, 9)
    result = cli("align", a, b, "-o", "a2.json", "b2.json", cwd=tmp_path, timeout=60)
    assert result.returncode == 0, result.stderr
    assert "9000 corresponding points" in result.stderr, result.stderr


def test_align_auto_of_too_many_strokes_is_refused_before_any_work(tmp_path: Path) -> None:
    a = many_strokes(tmp_path, "a.json", 500, 6)
    b = many_strokes(tmp_path, "b.json", 500, 6, seed=1)
    result = cli("align", a, b, "-o", "a2.json", "b2.json", "--auto", cwd=tmp_path,
                 timeout=30)  # fmt: skip
    refused(result, "a.json and b.json", "500 and 500", "at most 50", "without auto")
    only(tmp_path, "a.json", "b.json")


def test_a_drawing_of_a_million_points_renders_one_png(tmp_path: Path) -> None:
    """1,000 spirals of 1,000 points (the size a drawing may have): one PNG well within the
    timeout (it took over a minute when the shared joints were blended segment by segment
    and the path was built one point a call), with ink on it."""
    import numpy as np
    from PIL import Image

    rng = np.random.default_rng(0)
    t = np.linspace(0, 6 * np.pi, 1000)
    centre = rng.uniform(100, 3900, (1000, 1, 2))
    r = (20 + 30 * t)[None, :, None] + rng.normal(0, 2, (1000, 1000, 1))
    xy = (centre + r * np.stack([np.cos(t), np.sin(t)], axis=-1)[None]).reshape(-1, 2)
    kinds = np.full((1000, 1000), "smooth", dtype=object)
    kinds[:, 5::37], kinds[:, 0], kinds[:, -1] = "corner", "start", "end"
    points = ",".join(
        f'[{x!r},{y!r},"{k}"]' for (x, y), k in zip(xy.tolist(), kinds.ravel(), strict=True)
    )
    write_scene(
        tmp_path,
        '{"version": 2, "canvas": {"width": 960, "height": 540, "fps": 12},'
        f' "drawings": {{"a": {{"points": [{points}]}}}},'
        ' "layers": [{"name": "l", "shots": [{"kind": "hold", "drawing": "a", "frames": 1}]}]}',
    )
    result = cli("render", "s.json", "-o", "one.png", "-q", cwd=tmp_path, timeout=90)
    assert result.returncode == 0, result.stderr
    with Image.open(tmp_path / "one.png") as im:
        pixels = np.asarray(im.convert("L"))
    assert pixels.shape == (540, 960)
    assert (pixels != pixels[0, 0]).sum() > 10_000  # the spirals' ink, not a blank page


SVG_HEAD = (
    '<svg xmlns="http://www.w3.org/2000/svg" '
    'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" width="1000" height="1000">'
)


def test_repeated_closes_read_in_time_linear_in_the_file(tmp_path: Path) -> None:
    """60,000 Z in a 120 kB file: svgelements took time growing with the path for each."""
    (tmp_path / "z.svg").write_text(
        SVG_HEAD + '<path d="M 10 10 L 20 20 ' + "Z " * 60_000 + '" stroke="black"/></svg>'
    )
    result = cli("import", "z.svg", "-o", "z.json", cwd=tmp_path, timeout=30)
    assert result.returncode == 0, result.stderr


@pytest.mark.parametrize(
    ("body", "words"),
    [
        ('<path d="M 0 0 ' + "L 1 2 " * 100_000 + '"/>', ["300,003 commands and numbers"]),
        ('<path d="' + "M 1 2 l 1 1 " * 100_000 + '"/>', ["600,000 commands and numbers"]),
        ('<path d="M 1 2 h 1"/>' * 150_000, ["150,000 shapes"]),
        (
            "".join(f'<g inkscape:groupmode="layer" id="l{i}"><path d="M {i} 0 h 1"/></g>'
                    for i in range(1500)),
            ["1,500 Inkscape layers", "up to 500"],
        ),
        (
            '<defs><g id="g">' + '<path d="M 1 2 h 1"/>' * 1000 + "</g></defs>"
            + '<use href="#g"/>' * 30,
            ["31,000 shapes", "<use> copies included"],
        ),
    ],
    ids=["commands", "subpaths", "elements", "layers", "uses"],
)  # fmt: skip
def test_svg_beyond_its_bounds_is_refused_before_svgelements_parses(
    tmp_path: Path, body: str, words: list[str]
) -> None:
    (tmp_path / "big.svg").write_text(SVG_HEAD + body + "</svg>")
    result = cli("import", "big.svg", "-o", "big.json", cwd=tmp_path, timeout=30)
    refused(result, "big.svg", *words)
    only(tmp_path, "big.svg")


def test_a_huge_sparse_manifest_is_not_read_whole(tmp_path: Path) -> None:
    first = cli("render", WAVE, "-o", "seq/", "--frames", "1", "--size", "64x48", cwd=tmp_path)
    assert first.returncode == 0, first.stderr
    with open(tmp_path / "seq/.inbetweener-sequence.json", "r+b") as f:
        f.truncate(3 << 30)  # 3 GB, sparse: nothing on disk
    result = cli("render", WAVE, "-o", "seq/", "--frames", "1-2", "--size", "64x48",
                 cwd=tmp_path, timeout=30)  # fmt: skip
    refused(result, ".inbetweener-sequence.json", "3,221,225,472 bytes")


def test_the_studio_prints_its_address_on_stderr(tmp_path: Path) -> None:
    """stdout is for data only: the studio's address and messages go to stderr."""
    import queue
    import threading

    proc = subprocess.Popen(
        [sys.executable, "-m", "inbetweener", "studio", "--port", "0"], cwd=tmp_path,
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    lines: queue.Queue[str] = queue.Queue()
    err = proc.stderr
    assert err is not None

    def read() -> None:
        for x in err:
            lines.put(x)

    threading.Thread(target=read, daemon=True).start()
    try:
        while True:  # the server's own lines, waited on (at most a minute each)
            line = lines.get(timeout=60)
            if "http://127.0.0.1:" in line:
                break
    finally:
        proc.terminate()
        out = proc.stdout.read() if proc.stdout is not None else ""
        proc.wait(timeout=30)
    assert out == ""
