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


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(sorted(BASES)), st.data(), json_values)
def test_a_scene_with_any_value_anywhere_loads_or_is_refused(
    name: str, data: Any, value: Any
) -> None:
    doc = copy.deepcopy(BASES[name])
    place = data.draw(st.sampled_from(PLACES[name]))
    if not place:
        doc = value
    else:
        target = doc
        for key in place[:-1]:
            target = target[key]
        target[place[-1]] = value
    loads_or_refuses(doc)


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
