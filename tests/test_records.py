"""One record per kind (issue 21): writers, shot kinds and curve generators, and what is
derived from them.

Each fact has one owner: a writer is given the format its record fixes (it never reads the
output's suffix), a suffix that is not its own is refused naming both, and the command
line, the studio and the scene model take their lists and limits from the records.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import click
import pytest
from PIL import Image

from inbetweener import records
from inbetweener.errors import InbetweenerError, OptionError
from inbetweener.records import MAX_FPS, MIN_FPS, SHOT_KINDS, TOLERANCE_PX, WRITERS, resolve
from inbetweener.render import AnimationOptions, RasterOptions, render
from inbetweener.scene import load_scene, scene_from_json

from helpers import run_cli

EXAMPLES = Path(__file__).parent.parent / "examples"
SRC = Path(__file__).parent.parent / "src" / "inbetweener"
SMALL = RasterOptions(size=(64, 48))


@pytest.fixture(scope="module")
def wave():  # type: ignore[no-untyped-def]
    return load_scene(EXAMPLES / "wave.json")


# -- writers: the format is the record's -------------------------------------------------


@pytest.mark.parametrize(
    ("name", "out"), [("webm", "b.mp4"), ("mp4", "b.webm"), ("gif", "b.png"), ("apng", "b.gif")]
)
def test_a_writer_refuses_a_suffix_not_its_own_naming_both(
    wave: Any, tmp_path: Path, name: str, out: str
) -> None:
    with pytest.raises(OptionError) as caught:
        render(wave, tmp_path / out, writer=name, frames=[0, 1])
    message = str(caught.value)
    assert f"the {name} writer" in message and repr(Path(out).suffix) in message
    assert message.startswith(str(tmp_path / out))
    assert list(tmp_path.iterdir()) == []


def test_the_command_line_refuses_a_sheet_named_for_another_format(tmp_path: Path) -> None:
    scene = str(EXAMPLES / "wave.json")
    result = run_cli("render", scene, "-o", "x.gif", "--sheet", "contact", cwd=tmp_path)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert "x.gif: the contact writer writes .png or .svg, not a '.gif' file" in result.stderr
    assert list(tmp_path.iterdir()) == []


def test_each_writer_writes_its_own_format_whatever_picked_it(wave: Any, tmp_path: Path) -> None:
    import av

    film = render(wave, tmp_path / "b.webm", writer="webm", frames=[0, 1, 2])
    assert film.writer == "webm"
    with av.open(str(tmp_path / "b.webm")) as c:
        assert c.streams.video[0].codec_context.name == "vp9"
        assert "webm" in c.format.name
    render(wave, tmp_path / "c.apng", options=AnimationOptions(SMALL), frames=[0, 20])
    with Image.open(tmp_path / "c.apng") as im:
        assert im.format == "PNG" and getattr(im, "n_frames", 1) == 2  # animated PNG, not GIF
    render(wave, tmp_path / "s.svg", writer="contact", frames=[0, 1])
    assert (tmp_path / "s.svg").read_text().lstrip().startswith(("<?xml", "<svg"))


def test_no_writer_reads_the_output_suffix_again() -> None:
    # The registry chose the writer and its format once (render's _format); what writes
    # never looks at the suffix again.
    for path in ("render/writers.py", "render/lottie.py", "render/sheets.py"):
        text = (SRC / path).read_text()
        assert ".suffix" not in text.split("def writer_for")[0], path
    assert "suffix" not in (SRC / "backends" / "animated.py").read_text()


def test_every_writer_record_names_functions_and_options_that_exist() -> None:
    for w in WRITERS.values():
        for ref in (w.write, w.build, w.options, *((w.check,) if w.check else ())):
            assert callable(resolve(ref)), (w.name, ref)
        assert isinstance(resolve(w.build)({}), resolve(w.options)), w.name
        assert set(w.flags) <= set(records.FLAGS), w.name
        assert set(w.picked_by) <= set(w.formats), w.name
    picked = [s for w in WRITERS.values() for s in w.picked_by]
    assert len(picked) == len(set(picked))  # a suffix picks one writer


def test_the_records_import_no_numpy_and_nothing_above_the_ground() -> None:
    probe = "import sys, inbetweener.records; print(' '.join(sorted(sys.modules)))"
    mods = set(subprocess.run([sys.executable, "-c", probe], check=True, capture_output=True,
                              text=True).stdout.split())  # fmt: skip
    assert "numpy" not in mods
    ours = {m for m in mods if m.startswith("inbetweener.")}
    assert ours <= {"inbetweener._lazy", "inbetweener.records", "inbetweener.errors"}, ours


# -- the command line's choices, help and flags come from the records ---------------------


def _render_params() -> dict[str, click.Parameter]:
    from inbetweener.cli.render_commands import render_command

    return {p.name: p for p in render_command.params if p.name}


def test_the_render_commands_flags_and_choices_are_the_records() -> None:
    params = _render_params()
    for flag in records.FLAGS.values():
        assert flag.name in params, flag.name
        if flag.default is not None:
            assert params[flag.name].default == flag.default, flag.name
    sheet = params["sheet"].type
    assert isinstance(sheet, click.Choice)
    assert set(sheet.choices) == {"contact", "onion"}
    fmt = params["sequence_format"].type
    assert isinstance(fmt, click.Choice)
    assert set(fmt.choices) == {*records.SEQUENCE_FORMATS, "lottie"}
    crf = params["crf"]
    assert isinstance(crf, click.Option) and "(For mp4, webm.)" in str(crf.help)
    help_text = str(params["output"].help)
    for w in WRITERS.values():
        for suffix in w.picked_by:
            assert suffix in help_text


def test_tolerance_is_declared_once_with_one_default() -> None:
    from inbetweener.cli.drawing_commands import smooth_command
    from inbetweener.cli.scene_commands import frames_command

    commands: list[click.Command] = [smooth_command, frames_command]
    commands.append(click.Command("render", params=list(_render_params().values())))
    try:
        from inbetweener.vpype_plugin import inbetweener as vpype_command

        commands.append(vpype_command)
    except ImportError:  # vpype is in the test extras; without it three commands are checked
        pass
    for command in commands:
        (tol,) = [p for p in command.params if p.name == "tolerance"]
        assert tol.default == TOLERANCE_PX, command.name
        assert isinstance(tol.type, click.FloatRange)
        assert (tol.type.min, tol.type.max) == records.TOLERANCE_RANGE, command.name
    assert RasterOptions().tolerance_px == TOLERANCE_PX
    declared = {p for p in SRC.rglob("*.py") if '"--tolerance"' in p.read_text()}
    # (import's --tolerance is another quantity: how closely a fit redraws the clip art.)
    assert declared == {SRC / "records.py", SRC / "cli" / "import_commands.py"}


# -- one frame-rate limit ------------------------------------------------------------------


def _scene_at(fps: float) -> dict[str, Any]:
    doc: dict[str, Any] = json.loads((EXAMPLES / "wave.json").read_text())
    doc["canvas"]["fps"] = fps
    return doc


@pytest.mark.parametrize("fps", [MIN_FPS / 2, MAX_FPS * 1.01])
def test_a_rate_outside_the_limits_is_refused_everywhere(
    wave: Any, tmp_path: Path, fps: float
) -> None:
    with pytest.raises(OptionError, match="fps: expected a rate"):
        render(wave, tmp_path / "x.gif", fps=fps)
    with pytest.raises(InbetweenerError, match="fps"):
        scene_from_json(_scene_at(fps), source="s.json")
    result = run_cli("render", str(EXAMPLES / "wave.json"), "-o", "x.mp4", "--fps", str(fps),
                     cwd=tmp_path)  # fmt: skip
    assert result.returncode == 2 and f"{MAX_FPS:g}" in result.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("fps", [MIN_FPS, MAX_FPS])
def test_a_rate_at_the_limits_is_taken_everywhere(wave: Any, fps: float) -> None:
    from inbetweener.cli.types import FPS
    from inbetweener.records import check_fps

    check_fps(fps)
    assert FPS.convert(str(fps), None, None) == fps
    assert scene_from_json(_scene_at(fps), source="s.json").fps == fps


def test_the_scenes_own_rate_is_what_none_means(wave: Any) -> None:
    assert wave.rate(None) == wave.fps and wave.rate(24) == 24.0
    from inbetweener.render.frames_json import frames_document

    assert frames_document(wave, indices=[0])["canvas"]["fps"] == wave.fps


# -- shot kinds ----------------------------------------------------------------------------


def test_the_shot_kinds_are_the_records() -> None:
    import typing

    from inbetweener.scene import compile as compile_module
    from inbetweener.scene import model

    assert tuple(SHOT_KINDS) == model.SHOT_KINDS
    union = typing.get_args(typing.get_args(model.Shot)[0])
    assert union == tuple(resolve(k.model) for k in SHOT_KINDS.values())
    assert {n: resolve(k.compiler) for n, k in SHOT_KINDS.items()} == compile_module.SHOT_COMPILERS
    for kind in SHOT_KINDS.values():
        assert resolve(kind.model).model_fields["kind"].annotation == typing.Literal[kind.name]


def test_an_unknown_shot_kind_names_every_kind_of_the_records() -> None:
    doc = json.loads((EXAMPLES / "wave.json").read_text())
    doc["layers"][0]["shots"][0]["kind"] = "dance"
    with pytest.raises(InbetweenerError) as caught:
        scene_from_json(doc, source="s.json")
    assert f"expected one of {', '.join(SHOT_KINDS)}" in str(caught.value)


# -- curve generators: one record each, the dispatch and the choices read them ------------


def test_the_curve_generators_are_the_records() -> None:
    import typing

    from inbetweener.core import smooth as smooth_module
    from inbetweener.scene import fields

    assert typing.get_args(smooth_module.Method) == tuple(records.CURVES)
    assert smooth_module.METHODS == records.CURVE_NAMES
    assert smooth_module.DEFAULT_METHOD == records.DEFAULT_CURVE in records.CURVE_NAMES
    assert set(typing.get_args(fields.CurveName)) == set(records.CURVES)
    for generator in records.CURVES.values():
        if generator.rows is not None:
            assert callable(resolve(generator.rows)), generator.name
        if generator.front is not None:
            assert isinstance(resolve(generator.front), float), generator.name
        assert generator.shares_tangents or generator.front is None, generator.name
    # core/smooth.py branches on no generator's name: it reads the records.
    source = (SRC / "core" / "smooth.py").read_text()
    for name in records.CURVES:
        assert f'== "{name}"' not in source and f'("{name}"' not in source, name


def test_the_smooth_and_import_commands_choices_and_help_are_the_records() -> None:
    from inbetweener.cli.drawing_commands import smooth_command
    from inbetweener.cli.import_commands import import_command

    for command in (smooth_command, import_command):
        (method,) = (p for p in command.params if p.name == "method")
        assert isinstance(method.type, click.Choice)
        assert tuple(method.type.choices) == records.CURVE_NAMES
        assert method.default == records.DEFAULT_CURVE
    (method,) = (p for p in smooth_command.params if p.name == "method")
    assert isinstance(method, click.Option)
    for generator in records.CURVES.values():
        assert (generator.summary in str(method.help)) == generator.offered, generator.name
    # No more parsing of core/smooth.py's source to learn the names.
    assert "ast" not in (SRC / "cli" / "drawing_commands.py").read_text().split()


def test_an_unknown_curve_generator_is_refused_naming_the_records() -> None:
    from inbetweener import Drawing, smooth

    d = Drawing.from_rows([(0, 0, "start"), (5, 3, "smooth"), (10, 0, "end")])
    with pytest.raises(OptionError, match=f"expected one of {', '.join(records.CURVE_NAMES)}"):
        smooth(d, method="bezier")  # type: ignore[arg-type]


def test_a_new_curve_generator_is_one_record(monkeypatch: pytest.MonkeyPatch) -> None:
    import numpy as np

    from inbetweener import Drawing, smooth

    # A record naming an existing rows function draws what that generator draws, through
    # the same dispatch: adding a generator is its record (and its rows function).
    twin = records.CurveGenerator("quadratic_twin", "a test", records.CURVES["quadratic"].rows, "")
    monkeypatch.setitem(records.CURVES, twin.name, twin)
    d = Drawing.from_rows([(0, 0, "start"), (5, 3, "smooth"), (10, 0, "smooth"), (12, 4, "end")])
    got = smooth(d, method="quadratic_twin", tolerance=0.01)  # type: ignore[arg-type]
    want = smooth(d, method="quadratic", tolerance=0.01)
    assert len(got) == len(want) and all(map(np.array_equal, got, want))
    # Sharing tangents is the record's: the same rows on shared triangles differ.
    shared = records.CurveGenerator(
        "quadratic_shared", "a test", twin.rows, "", shares_tangents=True
    )
    monkeypatch.setitem(records.CURVES, shared.name, shared)
    other = smooth(d, method="quadratic_shared", tolerance=0.01)  # type: ignore[arg-type]
    assert not np.array_equal(other[0], want[0])
    assert np.allclose(other[0][[0, -1]], want[0][[0, -1]])  # on the points still


def test_a_scene_naming_an_unknown_curve_is_refused_naming_the_records() -> None:
    doc = json.loads((EXAMPLES / "wave.json").read_text())
    doc["curve"] = "bezier"
    with pytest.raises(InbetweenerError) as caught:
        scene_from_json(doc, source="s.json")
    message = str(caught.value)
    assert message.startswith("s.json: curve:") and '"bezier"' in message
    for name in records.CURVES:  # "polyline" too: scenes of figures name it
        assert f"'{name}'" in message, name
