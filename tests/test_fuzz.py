"""Property tests: whatever JSON or text comes in, the result is a scene or the project's own
error, never another exception (issue 13)."""

from __future__ import annotations

import contextlib
import copy
import json
from pathlib import Path
from typing import Any

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from inbetweener.errors import InbetweenerError
from inbetweener.expr import compile_expr
from inbetweener.scene import scene_from_json

EXAMPLES = Path(__file__).parent.parent / "examples"
BASES = {name: json.loads((EXAMPLES / f"{name}.json").read_text())
         for name in ("wave", "glide", "obaq", "head_turn", "walk")}  # fmt: skip

json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(min_value=-(10**20), max_value=10**20)
    | st.floats(allow_nan=False, allow_infinity=False)
    | st.text(max_size=12),
    lambda children: (
        st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=8), children, max_size=4)
    ),
    max_leaves=12,
)


def paths(doc: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every place in a document (so a mutation can hit any of them)."""
    out = [prefix]
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc[:6]):
            out += paths(v, (*prefix, i))
    return out


PLACES = {name: paths(doc) for name, doc in BASES.items()}


def loads_or_refuses(doc: Any) -> None:
    try:
        scene = scene_from_json(doc, source="fuzz.json")
    except InbetweenerError as exc:
        assert str(exc).startswith("fuzz.json"), str(exc)
        return
    # A scene that loads gives finite frames.
    for j in {0, scene.frame_count - 1}:
        try:
            frame = scene.frame(j)
        except InbetweenerError:
            continue  # found while drawing: still the project's own, located error
        for layer in frame.layers:
            assert np.isfinite(layer.drawing.points).all()


def with_value(name: str, data: Any, value: Any) -> Any:
    """The bundled scene ``name`` with ``value`` put at a place drawn from its places (the
    whole document where the place is empty)."""
    doc = copy.deepcopy(BASES[name])
    place = data.draw(st.sampled_from(PLACES[name]))
    if not place:
        return value
    target = doc
    for key in place[:-1]:
        target = target[key]
    target[place[-1]] = value
    return doc


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(sorted(BASES)), st.data(), json_values)
def test_a_scene_with_any_value_anywhere_loads_or_is_refused(
    name: str, data: Any, value: Any
) -> None:
    loads_or_refuses(with_value(name, data, value))


@settings(max_examples=100, deadline=None)
@given(json_values)
def test_any_json_at_all_loads_or_is_refused(value: Any) -> None:
    loads_or_refuses(value)


@settings(max_examples=300, deadline=None)
@given(
    st.text(alphabet=st.sampled_from(list("0123456789.+-*/%()e xyt_,abcdfgsinoqr**")), max_size=60)
)
def test_any_expression_compiles_or_is_refused(text: str) -> None:
    try:
        expr = compile_expr(text, names={"x", "y", "t"})
    except InbetweenerError:
        return
    try:
        value = expr({"x": np.linspace(-2, 2, 5), "y": np.ones(5), "t": np.zeros(5)})
    except InbetweenerError:
        return
    assert np.all(np.isfinite(value))


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=80))
def test_any_text_compiles_or_is_refused(text: str) -> None:
    with contextlib.suppress(InbetweenerError):
        compile_expr(text, names={"x"})


# -- the command line itself (issue 23): hostile files in, exit 0 or one line out ----------

finite = st.floats(min_value=-1e7, max_value=1e7, allow_nan=False)
hostile_number = (
    finite
    | st.sampled_from([float("nan"), float("inf"), -float("inf"), 1e308, -0.0, 5e-324])
    | st.integers(min_value=-(10**400), max_value=10**400)
)
kind = st.sampled_from(["start", "smooth", "corner", "end", "START", "", "pen up"]) | st.text(
    max_size=4
)
point = st.lists(hostile_number | kind | st.none(), min_size=0, max_size=4) | st.tuples(
    finite, finite, kind
).map(list)


def _stroke(xs: list[tuple[Any, Any, str]]) -> list[list[Any]]:
    rows = [[x, y, k] for x, y, k in xs]
    rows[0][2], rows[-1][2] = "start", "end"
    return rows


# Drawings that are nearly right: strokes of typed points, at any place and scale, repeated
# points, corners anywhere.
near_drawings = st.lists(
    st.lists(st.tuples(hostile_number, hostile_number, st.sampled_from(["smooth", "corner"])),
             min_size=1, max_size=6).map(_stroke),
    min_size=1, max_size=4,
).map(lambda strokes: {"points": [row for stroke in strokes for row in stroke]})  # fmt: skip
drawing_docs = (
    near_drawings
    | st.fixed_dictionaries(
        {"points": st.lists(point, max_size=12) | json_values},
        optional={
            "closed": st.lists(st.integers(-2, 5) | st.booleans(), max_size=4) | json_values,
            "format": st.sampled_from(["inbetweener/drawing", "x"]) | json_values,
            "version": st.integers(-1, 3) | json_values,
            "style": json_values,
        },
    )
    | json_values
)


def run_cli(args: list[str], name: str) -> None:
    """Run the real command line in this process: exit 0, or exit 2 with one line naming
    the file; never a traceback (an exception other than the exit)."""
    import traceback

    from click.testing import CliRunner

    from inbetweener.cli import main

    result = CliRunner().invoke(main, args, catch_exceptions=True)
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        assert result.exc_info is not None
        raise AssertionError("".join(traceback.format_exception(*result.exc_info)))
    if result.exit_code == 0:
        return
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert result.exit_code == 2, result.stderr
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("error: ") and name in lines[0], lines[0]


def in_folder(text: str, name: str) -> Any:
    """A temporary folder holding ``name`` with ``text``, made the working folder."""
    import os
    import tempfile

    @contextlib.contextmanager
    def folder() -> Any:
        old = os.getcwd()
        with tempfile.TemporaryDirectory() as tmp:
            Path(tmp, name).write_text(text, encoding="utf-8")
            os.chdir(tmp)
            try:
                yield Path(tmp)
            finally:
                os.chdir(old)

    return folder()


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(drawing_docs)
def test_a_drawing_file_aligned_with_its_copy_or_refused_in_one_line(doc: Any) -> None:
    """(``smooth`` prints to standard output, which click's runner does not give a file
    to: it runs as a child process below.)"""
    text = json.dumps(doc, allow_nan=True)
    with in_folder(text, "d.json") as tmp:
        (tmp / "copy.json").write_text(text)
        run_cli(["align", "d.json", "copy.json", "-o", "a.json", "b.json"], ".json")


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(drawing_docs, drawing_docs)
def test_align_takes_any_two_drawing_files_or_refuses_them_in_one_line(a: Any, b: Any) -> None:
    with in_folder(json.dumps(a, allow_nan=True), "a.json") as tmp:
        (tmp / "b.json").write_text(json.dumps(b, allow_nan=True))
        run_cli(["align", "a.json", "b.json", "-o", "a2.json", "b2.json"], "json")


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(["wave", "glide"]), st.data(), json_values)
def test_frames_takes_any_scene_file_or_refuses_it_in_one_line(
    name: str, data: Any, value: Any
) -> None:
    """(``check`` prints to standard output: it runs as a child process below.)"""
    doc = with_value(name, data, value)
    with in_folder(json.dumps(doc, allow_nan=True), "s.json"):
        run_cli(["frames", "s.json", "--frames", "1", "-o", "f.json"], "s.json")


svg_number = st.sampled_from(["0", "1", "-3.5", "1e308", "1e309", "nan", "inf", "", "10%", "5px"])
svg_number |= finite.map(lambda v: f"{v:g}")
path_data = st.lists(
    st.sampled_from(list("MmLlHhVvCcSsQqTtAaZz") + [",", " ", "-", "."]) | svg_number,
    max_size=24,
).map(" ".join)
svg_attrs = st.dictionaries(
    st.sampled_from(
        ["d", "x", "y", "width", "height", "r", "rx", "cx", "cy", "points", "transform",
         "stroke", "fill", "stroke-width", "style", "id", "href", "viewBox", "opacity"]
    ),
    path_data | svg_number | st.sampled_from(
        ["rotate(30)", "scale(0)", "matrix(1 0 0 1 0 0)", "skewX(90)", "#a", "url(#a)",
         "red", "none", "fill:url(#g)", "0 0 0 0"]
    ),
    max_size=4,
)  # fmt: skip
SVG_SHAPES = ["path", "rect", "circle", "ellipse", "line", "polyline", "polygon", "text",
              "use", "image"]  # fmt: skip
svg_element: st.SearchStrategy[Any] = st.recursive(
    st.tuples(st.sampled_from(SVG_SHAPES), svg_attrs, st.just([])),
    lambda kids: st.tuples(
        st.sampled_from(["g", "defs", "symbol", "svg", "a", "clipPath"]),
        svg_attrs,
        st.lists(kids, max_size=3),
    ),
    max_leaves=8,
)


def svg_text(elem: Any) -> str:
    from xml.sax.saxutils import quoteattr

    tag, attrs, kids = elem
    attr = "".join(f" {k}={quoteattr(v)}" for k, v in attrs.items())
    inner = "".join(svg_text(k) for k in kids) if kids else ("A" if tag == "text" else "")
    return f"<{tag}{attr}>{inner}</{tag}>"


svg_documents = st.tuples(svg_attrs, st.lists(svg_element, max_size=4)).map(
    lambda doc: svg_text(("svg", {"xmlns": "http://www.w3.org/2000/svg", **doc[0]}, doc[1]))
) | st.text(max_size=40)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(svg_documents)
def test_import_takes_any_small_svg_or_refuses_it_in_one_line(text: str) -> None:
    with in_folder(text, "f.svg"):
        run_cli(["import", "f.svg", "-o", "f.json"], "f.svg")


@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(["smooth", "import", "check"]), drawing_docs, svg_documents)
def test_the_installed_command_line_in_a_process_of_its_own(
    command: str, doc: Any, svg: str
) -> None:
    """A few of the same, as a user runs them: a child process, its stderr and exit code
    (``smooth`` and ``check`` print to standard output)."""
    import subprocess
    import sys

    name = {"smooth": "d.json", "import": "f.svg", "check": "s.json"}[command]
    text = svg if command == "import" else json.dumps(doc, allow_nan=True)
    args = ["f.svg", "-o", "f.json"] if command == "import" else [name]
    with in_folder(text, name) as tmp:
        result = subprocess.run(
            [sys.executable, "-m", "inbetweener", command, *args],
            cwd=tmp, capture_output=True, text=True, timeout=60,
        )  # fmt: skip
    assert "Traceback" not in result.stderr, result.stderr
    if result.returncode != 0:
        lines = [line for line in result.stderr.splitlines() if line.strip()]
        assert result.returncode == 2 and len(lines) == 1, result.stderr
        assert lines[0].startswith("error: ") and name in lines[0], lines[0]
