"""Reading scene files: JSON with located errors, version 1 or 2, validated then compiled.

Every problem is reported once, in one line, with the file name and the JSON path:
``scene.json: layers[0].shots[2].parts[0].tip: point 57 does not exist; drawing 'wave_b'
has 41 points``.

A valid document is checked against the shipped schema without pydantic
(:mod:`.quick_check`); the models are imported to validate what that check cannot vouch
for, and to word the error (:mod:`..formats.located`, which imports pydantic).
"""

from __future__ import annotations

import os
import sys
from typing import TYPE_CHECKING, Any

from ..formats.jsonio import FormatError, read_json, where
from .compile import compile_scene
from .context import Parsed
from .quick_check import quick_scene
from .timeline import Scene
from .upgrade import from_v1_location, is_v1, upgrade_v1

if TYPE_CHECKING:
    from .model import SceneModel

__all__ = ["load_scene", "scene_from_json", "validate_scene"]

Loc = list[str | int]
# As scene/model.py has them (a test ties them): the models are imported only when needed.
SCENE_FORMAT = "inbetweener/scene"
SCENE_VERSION = 2


def load_scene(path: str | os.PathLike[str]) -> Scene:
    """Read, validate and compile a scene file; errors name the file and the JSON path."""
    return scene_from_json(read_json(path), source=str(path))


def _short(value: Any) -> str:
    from ..formats.located import short  # (imports pydantic: only for an error)

    return short(value)


def validate_scene(doc: Any, *, source: str = "<scene>") -> tuple[SceneModel, dict[str, Any], Any]:
    """The validated model of a document (version 1 or 2), the version 2 document itself,
    and how to write a location in the file's own terms."""
    if not isinstance(doc, dict):
        raise FormatError(f"{source}: expected a JSON object (a scene), got {_short(doc)}")
    fmt = doc.get("format", SCENE_FORMAT)
    if fmt != SCENE_FORMAT:
        raise FormatError(f"{source}: format: expected {SCENE_FORMAT!r}, got {_short(fmt)}")
    version = doc.get("version", 1)
    locate = None
    if is_v1(doc):
        doc = upgrade_v1(doc, source=source)
        locate = from_v1_location
    elif version != SCENE_VERSION:
        raise FormatError(
            f"{source}: version: this inbetweener reads scene versions 1 and {SCENE_VERSION}, "
            f"the file is version {_short(version)}"
        )
    # The models, once built in this process (a studio, a notebook), validate a large
    # document faster than the quick check; before that, building them costs more.
    quick = None if "inbetweener.scene.model" in sys.modules else quick_scene(doc)
    if quick is not None:
        return quick, doc, locate
    from pydantic import ValidationError

    from ..formats.located import message
    from .model import SceneModel

    try:
        model = SceneModel.model_validate(doc)
    except ValidationError as exc:
        loc, text = message(doc, exc)
        if locate is not None:
            loc = locate(loc)
        raise FormatError(f"{source}: {where(loc)}: {text}") from None
    except RecursionError:
        raise FormatError(f"{source}: the document is nested too deeply") from None
    return model, doc, locate


def scene_from_json(doc: Any, *, source: str = "<scene>", parsed: Parsed | None = None) -> Scene:
    """Validate and compile a parsed scene document (``parsed``: drawings and paths kept
    from earlier compiles, reused where they did not change; see :class:`.context.Parsed`)."""
    model, v2, locate = validate_scene(doc, source=source)
    return compile_scene(model, source=source, document=v2, locate=locate, parsed=parsed)
