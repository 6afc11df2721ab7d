"""Reading scene files: JSON with located errors, version 1 or 2, validated then compiled.

Every problem is reported once, in one line, with the file name and the JSON path:
``scene.json: layers[0].shots[2].parts[0].tip: point 57 does not exist; drawing 'wave_b'
has 41 points``.
"""

from __future__ import annotations

import json
import os
import sys
from typing import TYPE_CHECKING, Any

from ..formats.jsonio import FormatError, read_json, where
from ..records import SHOT_KINDS as KINDS
from .compile import compile_scene
from .context import Parsed
from .quick_check import quick_scene
from .timeline import Scene
from .upgrade import from_v1_location, is_v1, upgrade_v1

if TYPE_CHECKING:
    from pydantic import ValidationError

    from .model import SceneModel

__all__ = ["load_scene", "scene_from_json", "validate_scene"]

Loc = list[str | int]
# As scene/model.py has them (a test ties them): the models are imported only to word an error.
SCENE_FORMAT = "inbetweener/scene"
SCENE_VERSION = 2
SHOT_KINDS = tuple(KINDS)


def load_scene(path: str | os.PathLike[str]) -> Scene:
    """Read, validate and compile a scene file; errors name the file and the JSON path."""
    return scene_from_json(read_json(path), source=str(path))


def _user_path(doc: Any, loc: tuple[Any, ...], *, missing: bool = False) -> Loc:
    """The part of a pydantic location that names places in the document; the rest are the
    tags of unions (a shot's kind, a timing's form), which the user never wrote. A tag may
    also be a key of the object (``{"ease": …, "family": …}``): it is a tag when the next
    key is found beside it rather than inside it. A missing field is named by the
    location's last key."""
    out: Loc = []
    here = doc
    for pos, key in enumerate(loc):
        nxt = loc[pos + 1] if pos + 1 < len(loc) else None
        if isinstance(here, dict) and isinstance(key, str) and key in here:
            inside = here[key]
            if (
                isinstance(nxt, str)
                and nxt in here
                and not (isinstance(inside, dict) and nxt in inside)
            ):
                continue  # a tag named like a key
            here = inside
            out.append(key)
        elif isinstance(here, list) and isinstance(key, int) and 0 <= key < len(here):
            here = here[key]
            out.append(key)
        elif missing and pos == len(loc) - 1 and isinstance(key, str):
            out.append(key)
    return out


_PATTERNS = {
    "#": "a colour such as #rrggbb (or #rgb, #rrggbbaa)",
    "s$": 'a time in seconds such as "1.5s"',
    "{1,7}": 'a stroke index such as "3"',
}


def _short(value: Any) -> str:
    text = json.dumps(value, default=str)
    return text if len(text) <= 40 else text[:37] + "..."


def _sentence(err: Any) -> str:
    if err["type"] == "string_pattern_mismatch":
        pattern = str(err.get("ctx", {}).get("pattern", ""))
        for mark, words in _PATTERNS.items():
            if mark in pattern:
                return f"expected {words}"
    ctx = err.get("ctx", {})
    if err["type"] == "string_too_long":
        return f"expected at most {ctx.get('max_length')} characters"
    msg = str(err["msg"]).removeprefix("Value error, ").replace("Input should be", "expected")
    return msg[0].lower() + msg[1:] if msg[:1].isupper() and not msg[1:2].isupper() else msg


def _message(doc: Any, exc: ValidationError) -> tuple[Loc, str]:
    """Where the first problem is, and what it is, in the user's words."""
    errors = exc.errors()
    if errors[0]["type"] == "too_long" and any(e["type"] != "too_long" for e in errors):
        # A row of four fails the rows of three for its length: say what the row of four's
        # own member says (a point's width factor).
        errors = sorted(errors, key=lambda e: e["type"] == "too_long")
    err = errors[0]
    kind = err["type"]
    loc = _user_path(doc, err["loc"], missing=kind == "missing")
    if kind in ("union_tag_invalid", "union_tag_not_found"):
        # Shots and a figure's curves are both told apart by their "kind".
        ctx = err.get("ctx", {})
        shot = len(loc) >= 2 and loc[-2] == "shots"
        what = "shot" if shot else "curve" if len(loc) >= 2 and loc[-2] == "curves" else "value"
        tags = ", ".join(SHOT_KINDS) if shot else str(ctx.get("expected_tags", "")).replace("'", "")
        field = str(ctx.get("discriminator", "'kind'"))
        if kind == "union_tag_not_found":
            return loc, f"a {what} needs a {field}" + (f": {tags}" if tags else "")
        return (
            loc,
            f"unknown {what} {field.strip(chr(39))} {ctx.get('tag')!r}; expected one of {tags}",
        )
    if kind == "extra_forbidden":
        return loc, "unknown field"
    if kind == "missing":
        return loc, "required field is missing"
    # A value may fail each member of a union (a number or an expression): say all.
    texts: list[str] = []
    for e in errors:
        if _user_path(doc, e["loc"]) == loc and _sentence(e) not in texts:
            texts.append(_sentence(e))
    text = texts[0] + "".join(" or " + x.removeprefix("expected ") for x in texts[1:])
    value = err.get("input")
    if kind != "value_error" and not isinstance(value, (dict, list)):
        text += f", got {_short(value)}"
    return loc, text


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

    from .model import SceneModel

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
