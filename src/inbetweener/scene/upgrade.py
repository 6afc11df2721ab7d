"""Version 1 scene files, read as version 2 (unchanged in meaning).

Version 1 was one list of shots, drawn with the paper's own curve generator wherever a style
or a path named none. As version 2 it is one layer, named ``main``, holding those shots, and
a scene-wide ``curve`` of ``"analog"``. Errors in a version 1 file are still reported at
its own JSON paths (``shots[2]``, not ``layers[0].shots[2]``).
"""

from __future__ import annotations

from typing import Any

from ..formats.jsonio import FormatError

__all__ = ["V1_LAYER", "from_v1_location", "is_v1", "upgrade_v1"]

V1_LAYER = "main"
_V1_FIELDS = {"format", "version", "canvas", "styles", "drawings", "paths", "shots"}


def is_v1(doc: Any) -> bool:
    return isinstance(doc, dict) and doc.get("version", 1) == 1


def upgrade_v1(doc: dict[str, Any], *, source: str) -> dict[str, Any]:
    """The version 2 document of a version 1 one (a new dict; ``doc`` is not changed)."""
    unknown = sorted(set(doc) - _V1_FIELDS, key=str)
    if unknown:
        raise FormatError(
            f"{source}: {unknown[0]}: unknown field; a version 1 scene has "
            f"{', '.join(sorted(_V1_FIELDS))}"
        )
    if "shots" not in doc:
        raise FormatError(f"{source}: shots: required field is missing")
    out: dict[str, Any] = {"format": doc.get("format", "inbetweener/scene"), "version": 2}
    if "canvas" in doc:
        out["canvas"] = doc["canvas"]
    out["curve"] = "analog"
    for key in ("styles", "drawings", "paths"):
        if key in doc:
            out[key] = doc[key]
    out["layers"] = [{"name": V1_LAYER, "shots": doc["shots"]}]
    return out


def from_v1_location(loc: list[str | int]) -> list[str | int]:
    """A version 2 JSON path of an upgraded file, as the version 1 file's own path."""
    if loc[:3] == ["layers", 0, "shots"]:
        return ["shots", *loc[3:]]
    if loc[:2] == ["layers", 0] or loc == ["layers"]:
        return ["shots"]
    return loc
