"""Reading scene files: JSON with located errors, version 1 or 2, validated then compiled.

Every problem is reported once, in one line, with the file name and the JSON path:
``scene.json: layers[0].shots[2].parts[0].tip: point 57 does not exist; drawing 'wave_b'
has 41 points``.
"""

from __future__ import annotations

import os
from typing import Any

from pydantic import ValidationError

from ..formats.jsonio import FormatError, read_json, where
from ..formats.located import message as _message
from ..formats.located import short as _short
from .compile import compile_scene
from .context import Parsed
from .model import SCENE_FORMAT, SCENE_VERSION, SceneModel
from .timeline import Scene
from .upgrade import from_v1_location, is_v1, upgrade_v1

__all__ = ["load_scene", "scene_from_json", "validate_scene"]

Loc = list[str | int]


def load_scene(path: str | os.PathLike[str]) -> Scene:
    """Read, validate and compile a scene file; errors name the file and the JSON path."""
    return scene_from_json(read_json(path), source=str(path))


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
    try:
        model = SceneModel.model_validate(doc)
    except ValidationError as exc:
        loc, text = _message(doc, exc)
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
