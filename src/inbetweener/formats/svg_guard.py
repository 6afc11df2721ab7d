"""The safe half of reading an SVG file: bytes, XML and structure, before any geometry.

Files come from anywhere, so everything here is bounded: at most :data:`MAX_BYTES` of file
(gzip-compressed ``.svgz`` files are inflated up to the same limit), parsed by defusedxml:
entity declarations (the "billion laughs"), external entities and external DTDs are
refused; a ``<!DOCTYPE>`` that only names the standard SVG DTD is accepted and ignored
(never fetched). At most :data:`MAX_DEPTH` levels of nesting and :data:`MAX_ELEMENTS`
elements once every ``<use>`` is expanded; a ``<use>`` that refers to itself, directly or
through others, is refused before anything is expanded. NaN, infinities and numbers beyond
the float range in geometry attributes are refused. Every refusal is a :class:`FormatError`
naming the file and the element (its id, or its tag and position in document order).
"""

from __future__ import annotations

import gzip
import io
import math
import re
import zlib
from collections.abc import Iterator
from pathlib import Path
from xml.etree import ElementTree as ET

from .jsonio import FormatError

__all__ = [
    "MAX_BYTES",
    "MAX_DEPTH",
    "MAX_ELEMENTS",
    "check_structure",
    "describe",
    "href",
    "local_name",
    "parse_xml",
    "read_bytes",
]

MAX_BYTES = 20 * 1024 * 1024
MAX_DEPTH = 200
MAX_ELEMENTS = 200_000
_SVG_NS = "{http://www.w3.org/2000/svg}"
_HREFS = ("{http://www.w3.org/1999/xlink}href", "href")


def local_name(tag: object) -> str:
    text = tag if isinstance(tag, str) else ""
    return text.rsplit("}", 1)[-1]


def describe(elem: ET.Element, position: int | None = None) -> str:
    name = local_name(elem.tag)
    ident = elem.get("id")
    if ident:
        return f"<{name} id={ident!r}>"
    return f"<{name}> (element {position})" if position is not None else f"<{name}>"


def read_bytes(path: Path, source: str) -> bytes:
    try:
        size = path.stat().st_size
        if path.is_dir():
            raise FormatError(f"{source}: is a folder, not an SVG file")
        if size > MAX_BYTES:
            raise FormatError(
                f"{source}: the file has {size:,} bytes; SVG files are read up to "
                f"{MAX_BYTES // (1024 * 1024)} MB"
            )
        with path.open("rb") as fh:
            data = fh.read(MAX_BYTES + 1)
    except FileNotFoundError:
        raise FormatError(f"{source}: no such file") from None
    except OSError as exc:
        raise FormatError(f"{source}: cannot read ({exc.strerror})") from None
    if data[:2] == b"\x1f\x8b":  # .svgz
        try:
            with gzip.GzipFile(fileobj=io.BytesIO(data)) as gz:
                data = gz.read(MAX_BYTES + 1)
        except (OSError, EOFError, zlib.error) as exc:
            raise FormatError(f"{source}: broken gzip data ({exc})") from None
        if len(data) > MAX_BYTES:
            raise FormatError(
                f"{source}: the compressed file inflates to more than "
                f"{MAX_BYTES // (1024 * 1024)} MB; SVG files are read up to that size"
            )
    if len(data) > MAX_BYTES:  # pragma: no cover - the file grew while being read
        raise FormatError(f"{source}: SVG files are read up to {MAX_BYTES // (1024 * 1024)} MB")
    if not data.strip():
        raise FormatError(f"{source}: the file is empty; expected an SVG document")
    return data


def parse_xml(data: bytes, source: str) -> ET.Element:
    import defusedxml
    import defusedxml.ElementTree as SafeET

    try:
        root = SafeET.fromstring(data, forbid_dtd=False, forbid_entities=True, forbid_external=True)
    except defusedxml.EntitiesForbidden as exc:
        raise FormatError(
            f"{source}: <!ENTITY {exc.name}> in the document type: XML entity declarations "
            "are refused (they can expand without bound); expected plain SVG"
        ) from None
    except defusedxml.ExternalReferenceForbidden as exc:
        raise FormatError(
            f"{source}: a reference to the external resource {exc.sysid!r}: external "
            "entities and DTDs are never loaded; expected a self-contained SVG"
        ) from None
    except defusedxml.DefusedXmlException as exc:
        raise FormatError(f"{source}: refused XML feature ({exc}); expected plain SVG") from None
    except LookupError as exc:  # an encoding Python does not know
        raise FormatError(f"{source}: {exc}; expected UTF-8 (or another known encoding)") from None
    except ET.ParseError as exc:
        line, col = exc.position
        reason = str(exc).split(":")[0]
        raise FormatError(
            f"{source}:{line}:{col}: not well-formed XML ({reason}); expected an SVG document"
        ) from None
    if not isinstance(root, ET.Element):  # pragma: no cover - defusedxml returns elements
        raise FormatError(f"{source}: expected an SVG document")
    tag = root.tag if isinstance(root.tag, str) else ""
    if tag not in (f"{_SVG_NS}svg", "svg"):
        raise FormatError(
            f"{source}: the root element is <{local_name(tag)}>, expected <svg> (an SVG document)"
        )
    return root


_GEOMETRY = (
    "d", "points", "x", "y", "x1", "y1", "x2", "y2", "cx", "cy", "r", "rx", "ry",
    "width", "height", "transform", "viewBox", "stroke-width", "style", "opacity",
)  # fmt: skip
_NOT_A_NUMBER = re.compile(r"(?<![\w.#-])[-+]?(nan|inf|infinity)(?![\w])", re.IGNORECASE)
# A number, not the digits of a colour (#8e5100) or of a name.
_NUMBER = re.compile(r"(?<![\w#.])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def _check_numbers(elem: ET.Element, where: str) -> None:
    """Refuse NaN, infinities and numbers beyond the float range in geometry attributes
    (svgelements would silently stop reading a path there, or compute with them)."""
    for key in _GEOMETRY:
        value = elem.get(key)
        if not value:
            continue
        bad = _NOT_A_NUMBER.search(value)
        if bad:
            raise FormatError(
                f"{where}: {key}={value[:40]!r}: {bad.group(0)!r} is not a number; "
                "expected finite numbers"
            )
        if "e" in value.lower() or len(value) > 300:
            for m in _NUMBER.finditer(value):
                if math.isinf(float(m.group(0))):
                    raise FormatError(
                        f"{where}: {key}: {m.group(0)[:20]!r} is beyond the range of numbers; "
                        "expected finite numbers"
                    )


def href(elem: ET.Element) -> str | None:
    for key in _HREFS:
        value = elem.get(key)
        if value is not None:
            return value.strip()
    return None


def check_structure(root: ET.Element, source: str) -> None:
    """Refuse recursive ``<use>`` and documents too deep or too large once expanded.

    The expanded size of an element is 1 + its children's + its ``<use>`` target's, so it
    is computed once per element (depth-first, without recursion in Python) and a cycle is
    found as a back edge, before svgelements expands anything.
    """
    ids: dict[str, ET.Element] = {}
    order: dict[int, int] = {}
    for k, elem in enumerate(root.iter()):
        order[id(elem)] = k
        _check_numbers(elem, f"{source}: {describe(elem, k)}")
        ident = elem.get("id")
        if ident is not None:
            ids.setdefault(ident, elem)

    def edges(elem: ET.Element) -> list[ET.Element]:
        out = list(elem)
        if local_name(elem.tag) == "use":
            ref = href(elem)
            if ref and ref.startswith("#") and ref[1:] in ids:
                out.append(ids[ref[1:]])
        return out

    size: dict[int, int] = {}
    depth: dict[int, int] = {}
    on_path: set[int] = set()
    stack: list[tuple[ET.Element, Iterator[ET.Element]]] = [(root, iter(edges(root)))]
    on_path.add(id(root))
    while stack:
        elem, it = stack[-1]
        child = next(it, None)
        if child is None:
            stack.pop()
            on_path.discard(id(elem))
            kids = edges(elem)
            size[id(elem)] = 1 + sum(size[id(c)] for c in kids)
            depth[id(elem)] = 1 + max((depth[id(c)] for c in kids), default=0)
            where = describe(elem, order.get(id(elem)))
            if size[id(elem)] > MAX_ELEMENTS:
                raise FormatError(
                    f"{source}: {where}: more than {MAX_ELEMENTS:,} elements once every "
                    "<use> is expanded; expected a drawing of reasonable size"
                )
            if depth[id(elem)] > MAX_DEPTH:
                raise FormatError(
                    f"{source}: {where}: elements nested more than {MAX_DEPTH} deep "
                    "(counting <use> references); expected a shallower document"
                )
            continue
        if id(child) in on_path:
            use = elem if local_name(elem.tag) == "use" else child
            raise FormatError(
                f"{source}: {describe(use, order.get(id(use)))} refers to "
                f"{describe(child, order.get(id(child)))}, which contains it: a recursive "
                "<use> reference; expected references to elements outside the <use>"
            )
        if id(child) in size:
            continue
        on_path.add(id(child))
        stack.append((child, iter(edges(child))))
