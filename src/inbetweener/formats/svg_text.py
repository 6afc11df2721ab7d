"""``<text>`` with ``<tspan>`` lines, as Inkscape writes them, made plain ``<text>`` elements
before svgelements reads the file.

A ``<tspan>`` that places itself (one number each in ``x`` and ``y``, as Inkscape's lines
do) becomes a ``<text>`` of its own at that place, with the text's attributes and style and
the tspan's over them; so does a text's leading characters, at the text's ``x`` and ``y``.
What would need the glyphs' advances to place (a tspan without its own place after other
characters, characters after a tspan, ``dx``, ``dy``, ``rotate``, lists of positions, a
tspan within a tspan, ``<textPath>``) is not guessed: such a text is left out and counted.
"""

from __future__ import annotations

import re
from xml.etree import ElementTree as ET

from .svg_guard import local_name

__all__ = ["flatten_text"]

_NUMBER = re.compile(r"^\s*[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?(px)?\s*$")
_SHIFTS = ("dx", "dy", "rotate")


def _place(elem: ET.Element) -> tuple[str, str] | None:
    x, y = elem.get("x"), elem.get("y")
    if x is None or y is None or not (_NUMBER.match(x) and _NUMBER.match(y)):
        return None
    return x, y


def _runs(text: ET.Element) -> list[tuple[ET.Element | None, str, tuple[str, str]]] | None:
    """The text's runs (the tspan or None for its own characters, the characters, the
    place), or None when one cannot be placed without the glyphs' advances."""
    if any(text.get(k) for k in _SHIFTS):
        return None
    out: list[tuple[ET.Element | None, str, tuple[str, str]]] = []
    own = _place(text)
    if (text.text or "").strip():
        if own is None:
            return None
        out.append((None, text.text or "", own))
    for child in text:
        if local_name(child.tag) != "tspan" or len(child) or any(child.get(k) for k in _SHIFTS):
            return None
        place = _place(child)
        if place is None and not out and own is not None and child.get("x") is None:
            place = own  # the first run, placed by the text
        chars = child.text or ""
        if chars.strip():
            if place is None:
                return None
            out.append((child, chars, place))
        if (child.tail or "").strip():
            return None  # characters after a tspan follow its glyphs
    return out


def flatten_text(root: ET.Element) -> int:
    """Make every ``<text>`` holding elements plain ``<text>`` elements, or leave it out
    (see the module docstring); how many were left out."""
    gone = 0
    parents = {id(c): p for p in root.iter() for c in p}
    for text in [e for e in root.iter() if local_name(e.tag) == "text" and len(e)]:
        parent = parents.get(id(text))
        if parent is None:
            continue
        runs = _runs(text)
        at = list(parent).index(text)
        parent.remove(text)
        if runs is None:
            gone += 1
            continue
        for k, (span, chars, (x, y)) in enumerate(runs):
            line = ET.Element(text.tag, {a: v for a, v in text.attrib.items() if a != "id"})
            if span is not None:
                for a, v in span.attrib.items():
                    if a not in ("id", "x", "y", "style") and local_name(a) == a:
                        line.set(a, v)
                style = ";".join(s for s in (text.get("style"), span.get("style")) if s)
                if style:
                    line.set("style", style)
            line.set("x", x)
            line.set("y", y)
            line.text = chars
            parent.insert(at + k, line)
    return gone
