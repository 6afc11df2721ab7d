"""The quick check of scene documents (scene/quick_check.py) against the pydantic models.

Wherever the quick check vouches for a document, the models accept it too and make the same
values (types included: a float stays a float, a tuple a tuple); where it does not, the
models are asked (and word the error).
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydantic import BaseModel, ValidationError

from inbetweener.scene import load, quick_check
from inbetweener.scene.model import SceneModel
from inbetweener.scene.upgrade import is_v1, upgrade_v1

EXAMPLES = Path(__file__).parent.parent / "examples"
SCENES = {p.stem: json.loads(p.read_text()) for p in sorted(EXAMPLES.glob("*.json"))}
V1 = Path(__file__).parent / "data" / "v1"
SCENES.update({f"v1/{p.stem}": json.loads(p.read_text()) for p in sorted(V1.glob("*.json"))})


def v2(doc: Any) -> Any:
    return upgrade_v1(doc, source="t") if isinstance(doc, dict) and is_v1(doc) else doc


def plain(value: Any) -> Any:
    """A model or a record as nested plain values, each with its type (1 and 1.0 differ)."""
    if isinstance(value, BaseModel):
        fields = type(value).model_fields
        return (type(value).__name__, {k: plain(getattr(value, k)) for k in fields})
    if isinstance(value, quick_check.Record):
        return (type(value).__name__, {k: plain(getattr(value, k)) for k in value._fields})
    if isinstance(value, dict):
        return ("dict", {k: plain(v) for k, v in value.items()})
    if isinstance(value, (list, tuple)):
        return (type(value).__name__, [plain(v) for v in value])
    return (type(value).__name__, value)


def same_as_the_models(doc: Any) -> bool:
    """Whether the quick check vouched for ``doc``; if it did, the models agree."""
    quick = quick_check.quick_scene(doc)
    if quick is None:
        return False
    model = SceneModel.model_validate(doc)  # raises if the quick check was too lenient
    assert plain(quick) == plain(model)
    return True


@pytest.mark.parametrize("name", sorted(SCENES))
def test_every_bundled_scene_is_vouched_for_with_the_models_values(name: str) -> None:
    doc = v2(SCENES[name])
    has_figures = bool(doc.get("figures")) or any(
        isinstance(s.get("figure"), dict) for layer in doc["layers"] for s in layer["shots"]
    )
    # Figures of a scene's own are the models' alone (the compiler dumps their model).
    assert same_as_the_models(doc) is not has_figures


def test_the_models_validators_are_the_ones_the_quick_check_repeats() -> None:
    """The schema does not describe a model's own validators: the quick check repeats them
    by name, so a new one must be added there (or its model left to pydantic)."""
    found: set[str] = set()
    seen: set[type[BaseModel]] = set()

    def walk(model: type[BaseModel]) -> None:
        if model in seen or model.__name__ in quick_check._MODELS_ONLY:
            return
        seen.add(model)
        decorators = model.__pydantic_decorators__
        if decorators.model_validators:
            found.add(model.__name__)
        assert not decorators.field_validators, model
        for info in model.model_fields.values():
            for inner in _models_in(info.annotation):
                walk(inner)

    walk(SceneModel)
    assert found == set(quick_check._AFTER)
    assert {"Type1Shot", "TurnShot", "AnalogShot", "ViewModel", "EaseModel"} <= {
        m.__name__ for m in seen
    }


def _models_in(annotation: Any) -> list[type[BaseModel]]:
    import typing

    out: list[type[BaseModel]] = []
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    for arg in typing.get_args(annotation):
        out += _models_in(arg)
    return out


def test_a_carry_and_the_layers_names_are_checked_as_the_models_check_them() -> None:
    doc = copy.deepcopy(SCENES["walk"])
    assert same_as_the_models(doc)
    layers = doc["layers"]
    twin = copy.deepcopy(layers[0])
    assert quick_check.quick_scene({**doc, "layers": [*layers, twin]}) is None
    carried = copy.deepcopy(layers[-1])
    carried["name"] = "carried"
    carried["carried_by"] = {"layer": layers[0]["name"], "tip": 1}  # no base, no part
    assert quick_check.quick_scene({**doc, "layers": [*layers, carried]}) is None


def test_a_large_drawing_is_left_to_the_models() -> None:
    rows = [[float(i), 0.0, "smooth"] for i in range(quick_check.MAX_ROWS + 1)]
    rows[0][2], rows[-1][2] = "start", "end"
    shot = {"kind": "hold", "drawing": "a", "frames": 1}
    doc: dict[str, Any] = {"version": 2, "drawings": {"a": {"points": rows}},
           "layers": [{"name": "l", "shots": [shot]}]}  # fmt: skip
    assert quick_check.quick_scene(doc) is None
    doc["drawings"]["a"]["points"] = rows[: quick_check.MAX_ROWS - 1] + [rows[-1]]
    assert same_as_the_models(doc)


def test_the_constants_the_loader_keeps_are_the_models() -> None:
    from inbetweener.scene import model

    assert (load.SCENE_FORMAT, load.SCENE_VERSION) == (model.SCENE_FORMAT, model.SCENE_VERSION)


json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(min_value=-(10**20), max_value=10**20)
    | st.floats()
    | st.integers(min_value=0, max_value=20)
    | st.floats(min_value=0, max_value=20)
    | st.sampled_from(["", "a", "linear", "smooth", "#fff", "1.5s", "3", "in", "hold", "type1"])
    | st.text(max_size=6),
    lambda children: (
        st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=8), children, max_size=4)
    ),
    max_leaves=8,
)


def _places(doc: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix]
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += _places(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc[:4]):
            out += _places(v, (*prefix, i))
    return out


BASES = {n: v2(SCENES[n]) for n in ("wave", "glide", "head_turn", "walk", "rabbit_car")}
PLACES = {n: _places(d) for n, d in BASES.items()}


VOUCHED: list[bool] = []


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(sorted(BASES)), st.data(), json_values, st.booleans())
def test_a_changed_document_is_vouched_for_only_as_the_models_take_it(
    name: str, data: Any, value: Any, delete: bool
) -> None:
    doc = copy.deepcopy(BASES[name])
    place = data.draw(st.sampled_from(PLACES[name]))
    if not place:
        doc = value
    else:
        target = doc
        for key in place[:-1]:
            target = target[key]
        if delete and isinstance(target, dict):
            del target[place[-1]]
        else:
            target[place[-1]] = value
    try:
        VOUCHED.append(same_as_the_models(doc))
    except ValidationError as exc:
        raise AssertionError(f"the quick check took what the models refuse: {exc}") from None


def test_the_changed_documents_were_often_vouched_for() -> None:
    """The test above means something only if the quick check took many of them."""
    if len(VOUCHED) < 50:
        pytest.skip("run with the test above")
    assert 0.1 < sum(VOUCHED) / len(VOUCHED) < 0.95, sum(VOUCHED)


def test_threads_checking_at_once_each_count_their_own_rows() -> None:
    """A studio validates in a thread pool: each document's rows are its own."""
    from concurrent.futures import ThreadPoolExecutor

    rows = [[float(i), 0.0, "smooth"] for i in range(quick_check.MAX_ROWS // 2 + 1)]
    rows[0][2], rows[-1][2] = "start", "end"
    shot = {"kind": "hold", "drawing": "a", "frames": 1}
    doc = {"version": 2, "drawings": {"a": {"points": rows}},
           "layers": [{"name": "l", "shots": [shot]}]}  # fmt: skip
    # Together the four are above the bound; each alone is below it.
    with ThreadPoolExecutor(4) as pool:
        made = list(pool.map(lambda _: quick_check.quick_scene(doc), range(8)))
    assert all(m is not None for m in made)
    assert all(m == made[0] for m in made)


def test_rows_with_a_width_factor_are_checked_as_the_models_check_them() -> None:
    rows: list[list[Any]] = [[0, 0, "start", 1], [10, 5, "smooth"], [20, 0, "end", 0.5]]
    shot = {"kind": "hold", "drawing": "a", "frames": 1}
    doc: dict[str, Any] = {"version": 2, "drawings": {"a": {"points": rows}},
                           "layers": [{"name": "l", "shots": [shot]}]}  # fmt: skip
    assert same_as_the_models(doc)
    for bad in ([0, 0, "start", -1], [0, 0, "start", 101], [0, 0, "start", "1"], [0, 0]):
        doc["drawings"]["a"]["points"] = [bad, *rows[1:]]
        assert quick_check.quick_scene(doc) is None
        with pytest.raises(ValidationError):
            SceneModel.model_validate(doc)
