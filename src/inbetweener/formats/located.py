"""A pydantic ``ValidationError`` in the user's words, at the place of the file it names.

Used by every file model validated with pydantic (scenes, figures): the first problem, with
its JSON path (the tags of unions left out, which the user never wrote), in one sentence.
"""

from __future__ import annotations

import json
from typing import Any

from pydantic import ValidationError

from ..records import SHOT_KINDS

__all__ = ["message", "short", "user_path"]

Loc = list[str | int]


def user_path(doc: Any, loc: tuple[Any, ...], *, missing: bool = False) -> Loc:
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


def short(value: Any) -> str:
    text = json.dumps(value, default=str)
    return text if len(text) <= 40 else text[:37] + "..."


def sentence(err: Any) -> str:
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


def message(doc: Any, exc: ValidationError) -> tuple[Loc, str]:
    """Where the first problem is, and what it is, in the user's words."""
    errors = exc.errors()
    if errors[0]["type"] == "too_long" and any(e["type"] != "too_long" for e in errors):
        # A row of four fails the rows of three for its length: say what the row of four's
        # own member says (a point's width factor).
        errors = sorted(errors, key=lambda e: e["type"] == "too_long")
    err = errors[0]
    kind = err["type"]
    loc = user_path(doc, err["loc"], missing=kind == "missing")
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
        if user_path(doc, e["loc"]) == loc and sentence(e) not in texts:
            texts.append(sentence(e))
    text = texts[0] + "".join(" or " + x.removeprefix("expected ") for x in texts[1:])
    value = err.get("input")
    if kind != "value_error" and not isinstance(value, (dict, list)):
        text += f", got {short(value)}"
    return loc, text
