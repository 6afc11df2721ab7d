"""Scene documents checked against the shipped JSON Schema, without pydantic.

Building the scene model's pydantic classes, and importing pydantic, were a quarter of a
one-frame render's start-up. A command line that renders a valid scene needs neither: this
module checks a document against ``data/scene.schema.json`` (which is generated from the
models, and a test keeps it so) and builds plain immutable records with the models'
attributes and defaults. It is at least as strict as the models: whatever it does not know
(a keyword of the schema, a figure written inline, a value the models would coerce) makes
it give up, and :func:`.load.validate_scene` then asks the models, which also word every
error. ``tests/test_scene_quick_check.py`` checks that both give the same values on every
bundled scene and on documents changed at random, and that the models' own validators
(which the schema does not describe) are the two written out here.
"""

from __future__ import annotations

import json
import math
import re
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any

__all__ = ["MAX_ROWS", "Record", "quick_scene"]

SCHEMA = Path(__file__).resolve().parent.parent / "data" / "scene.schema.json"
# Above this many point rows the models' validation (compiled, in Rust) is the faster one,
# and the classes' building is a small part of the time.
MAX_ROWS = 20_000


class _No(Exception):
    """The document is not one this check can vouch for: ask the models."""


class Record:
    """A validated object of a scene document: its fields as attributes, immutable."""

    __slots__ = ()
    _fields: tuple[str, ...] = ()

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable")

    def __eq__(self, other: object) -> bool:
        return type(other) is type(self) and all(
            getattr(self, f) == getattr(other, f) for f in self._fields
        )

    def __hash__(self) -> int:
        return hash((type(self).__name__, *(repr(getattr(self, f)) for f in self._fields)))

    def __repr__(self) -> str:
        inner = ", ".join(f"{f}={getattr(self, f)!r}" for f in self._fields)
        return f"{type(self).__name__}({inner})"


Check = Callable[[Any], Any]
_IGNORED = {"title", "description", "default", "$id", "$schema", "examples"}


def _no(_value: Any) -> Any:
    raise _No


class _Compiler:
    """Turns schema nodes into checks: each returns the validated value or raises _No."""

    def __init__(self, schema: dict[str, Any]) -> None:
        self.defs: dict[str, Any] = schema.get("$defs", {})
        self.done: dict[str, Check] = {}
        self.classes: dict[str, type[Record]] = {}
        self.seen = threading.local()  # .rows: point rows of the document this thread checks

    def ref(self, name: str) -> Check:
        if name not in self.done:
            box: list[Check] = []
            self.done[name] = lambda v: box[0](v)  # recursion: filled in below
            box.append(self.node(self.defs[name], title=name))
            self.done[name] = box[0]
        return self.done[name]

    def node(self, s: dict[str, Any], *, title: str | None = None) -> Check:
        keys = set(s) - _IGNORED
        if "$ref" in s:
            if keys != {"$ref"}:
                return _no
            return self.ref(s["$ref"].removeprefix("#/$defs/"))
        if "anyOf" in s or "oneOf" in s:
            return self.union(s, keys)
        kind = s.get("type")
        if kind == "object":
            if "properties" in s:
                return self.model(s, keys, title or s.get("title", "Record"))
            return self.mapping(s, keys)
        if kind == "array":
            return self.array(s, keys)
        if "enum" in s or "const" in s:
            return self.choice(s, keys)
        if kind in ("number", "integer"):
            return self.number(s, keys)
        if kind == "string":
            return self.string(s, keys)
        if kind == "boolean" and keys == {"type"}:
            return _boolean
        if kind == "null" and keys == {"type"}:
            return _null
        return _no

    def union(self, s: dict[str, Any], keys: set[str]) -> Check:
        which = "anyOf" if "anyOf" in s else "oneOf"
        options = [self.node(o) for o in s[which]]
        if "discriminator" in s:
            if keys != {which, "discriminator"} or which != "oneOf":
                return _no
            prop = s["discriminator"]["propertyName"]
            mapping = {
                tag: self.ref(ref.removeprefix("#/$defs/"))
                for tag, ref in s["discriminator"]["mapping"].items()
            }

            def tagged(v: Any) -> Any:
                if type(v) is not dict or type(v.get(prop)) is not str:
                    raise _No
                check = mapping.get(v[prop])
                if check is None:
                    raise _No
                return check(v)

            return tagged
        if keys != {which}:
            return _no
        lengths = [_fixed_length(o) for o in s[which]]
        if None not in lengths and len(set(lengths)) == len(lengths):
            # Arrays of different fixed lengths (a point row of three or of four): only the
            # one of the value's length can take it.
            by_length = dict(zip(lengths, options, strict=True))

            def by_len(v: Any) -> Any:
                if type(v) is not list or len(v) not in by_length:
                    raise _No
                return by_length[len(v)](v)

            return by_len

        def one_of(v: Any) -> Any:
            # Exactly one member must take the value: where two would, the models' rules of
            # choice decide, so they are asked.
            found: list[Any] = []
            for check in options:
                try:
                    found.append(check(v))
                except _No:
                    continue
            if len(found) != 1:
                raise _No
            return found[0]

        return one_of

    def model(self, s: dict[str, Any], keys: set[str], title: str) -> Check:
        if s.get("additionalProperties") is not False or not keys <= {
            "type", "properties", "required", "additionalProperties"
        }:  # fmt: skip
            return _no
        props: dict[str, Any] = s["properties"]
        required = set(s.get("required", ()))
        fields = tuple(props)
        cls = self.classes.get(title)
        if cls is None:
            cls = type(title, (Record,), {"__slots__": fields, "_fields": fields})
            self.classes[title] = cls
        checks = {name: self.node(p) for name, p in props.items()}
        defaults: dict[str, Callable[[], Any]] = {}
        for name, p in props.items():
            if name not in required:
                defaults[name] = self.default(p, checks[name])
        after = _AFTER.get(title)
        setter = object.__setattr__

        def build(v: Any) -> Any:
            if type(v) is not dict or not required <= v.keys():
                raise _No
            for key in v:
                if key not in checks:
                    raise _No
            out = cls.__new__(cls)
            for name in fields:
                setter(out, name, checks[name](v[name]) if name in v else defaults[name]())
            if after is not None:
                after(out)
            return out

        return build

    def default(self, p: dict[str, Any], check: Check) -> Callable[[], Any]:
        """A field's default: the schema's, validated (a tuple stays a tuple); without one
        (pydantic's ``default_factory``), an empty list or mapping, or the model of nothing."""
        if "default" in p:
            value = p["default"]
            if type(value) in (int, float, str, bool) or value is None:
                made = check(value)
                return lambda: made
            text = json.dumps(value)
            return lambda: check(json.loads(text))
        if p.get("type") == "array":
            return list
        if p.get("type") == "object" and "properties" not in p:
            return dict
        if set(p) - _IGNORED == {"$ref"}:
            return lambda: check({})
        return lambda: _no(None)

    def mapping(self, s: dict[str, Any], keys: set[str]) -> Check:
        if not keys <= {
            "type", "additionalProperties", "patternProperties", "propertyNames", "maxProperties"
        }:  # fmt: skip
            return _no
        names = s.get("propertyNames", {})
        if not set(names) <= {"minLength", "maxLength", "enum"}:
            return _no
        lo, hi = names.get("minLength", 0), names.get("maxLength", math.inf)
        only = frozenset(names["enum"]) if "enum" in names else None
        most = s.get("maxProperties", math.inf)
        patterns = [
            (re.compile(k), self.node(v)) for k, v in s.get("patternProperties", {}).items()
        ]
        extra = s.get("additionalProperties")
        values = self.node(extra) if isinstance(extra, dict) else None
        if values is None and not patterns:
            return _no
        if values is not None and patterns:
            return _no

        def check(v: Any) -> Any:
            if type(v) is not dict or len(v) > most:
                raise _No
            out = {}
            for key, item in v.items():
                if type(key) is not str or not lo <= len(key) <= hi:
                    raise _No
                if only is not None and key not in only:
                    raise _No
                if values is not None:
                    out[key] = values(item)
                    continue
                for pattern, inner in patterns:
                    if pattern.search(key):
                        out[key] = inner(item)
                        break
                else:
                    raise _No
            return out

        return check

    def array(self, s: dict[str, Any], keys: set[str]) -> Check:
        if not keys <= {"type", "items", "prefixItems", "minItems", "maxItems"}:
            return _no
        lo, hi = s.get("minItems", 0), s.get("maxItems", math.inf)
        if "prefixItems" in s:
            parts = [self.node(p) for p in s["prefixItems"]]
            if "items" in s or lo != len(parts) or hi != len(parts):
                return _no
            if len(parts) in (3, 4) and s["prefixItems"][2].get("enum") == [
                "start", "smooth", "corner", "end"
            ]:  # fmt: skip
                return self.row(s["prefixItems"])

            def fixed(v: Any) -> Any:
                if type(v) is not list or len(v) != len(parts):
                    raise _No
                return tuple(check(x) for check, x in zip(parts, v, strict=True))

            return fixed
        items = self.node(s["items"]) if "items" in s else _no

        def many(v: Any) -> Any:
            if type(v) is not list or not lo <= len(v) <= hi:
                raise _No
            return [items(x) for x in v]

        return many

    def row(self, prefix: list[dict[str, Any]]) -> Check:
        """A point row, [x, y, kind] (or [x, y, kind, width]: its fourth a number checked as
        the schema says): the one check made per point, so made quickly."""
        for p in [prefix[0], prefix[1], *prefix[3:]]:
            if set(p) - _IGNORED != {"type", "minimum", "maximum"} or p["type"] != "number":
                return _no
        lo0, hi0, lo1, hi1 = (prefix[i][b] for i in (0, 1) for b in ("minimum", "maximum"))
        kinds = frozenset(prefix[2]["enum"])
        seen = self.seen
        if len(prefix) == 4:
            width = self.number(prefix[3], set(prefix[3]) - _IGNORED)
            plain = self.row(prefix[:3])

            def wide(v: Any) -> Any:
                if type(v) is not list or len(v) != 4:
                    raise _No
                return (*plain(v[:3]), width(v[3]))

            return wide

        def check(v: Any) -> Any:
            if type(v) is not list or len(v) != 3:
                raise _No
            x, y, k = v
            tx, ty = type(x), type(y)
            if not (
                (tx is float or tx is int)
                and (ty is float or ty is int)
                and lo0 <= x <= hi0
                and lo1 <= y <= hi1
                and type(k) is str
                and k in kinds
            ):
                raise _No
            seen.rows += 1
            if seen.rows > MAX_ROWS:
                raise _No
            return (float(x), float(y), k)

        return check

    def choice(self, s: dict[str, Any], keys: set[str]) -> Check:
        if not keys <= {"type", "enum", "const"}:
            return _no
        allowed = s["enum"] if "enum" in s else [s["const"]]
        kinds = {type(a) for a in allowed}
        if not kinds <= {str, int}:
            return _no

        def check(v: Any) -> Any:
            if type(v) not in kinds or v not in allowed:
                raise _No
            return v

        return check

    def number(self, s: dict[str, Any], keys: set[str]) -> Check:
        if not keys <= {"type", "minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"}:
            return _no
        lo, hi = s.get("minimum", -math.inf), s.get("maximum", math.inf)
        xlo, xhi = s.get("exclusiveMinimum", -math.inf), s.get("exclusiveMaximum", math.inf)
        if s["type"] == "integer":

            def integer(v: Any) -> Any:
                if type(v) is not int or not (lo <= v <= hi and xlo < v < xhi):
                    raise _No
                return v

            return integer

        def real(v: Any) -> Any:
            t = type(v)
            if not (t is float or t is int) or not (lo <= v <= hi and xlo < v < xhi):
                raise _No
            if t is float and not math.isfinite(v):
                raise _No
            return float(v)

        return real

    def string(self, s: dict[str, Any], keys: set[str]) -> Check:
        if not keys <= {"type", "minLength", "maxLength", "pattern"}:
            return _no
        lo, hi = s.get("minLength", 0), s.get("maxLength", math.inf)
        pattern = re.compile(s["pattern"]) if "pattern" in s else None

        def check(v: Any) -> Any:
            if type(v) is not str or not lo <= len(v) <= hi:
                raise _No
            if pattern is not None and pattern.search(v) is None:
                raise _No
            return v

        return check


def _fixed_length(s: dict[str, Any]) -> int | None:
    """The length of the arrays a schema node takes, when they all have one (a tuple)."""
    n = len(s.get("prefixItems", ()))
    if s.get("type") == "array" and n and s.get("minItems") == n == s.get("maxItems"):
        return n
    return None


def _boolean(v: Any) -> Any:
    if type(v) is not bool:
        raise _No
    return v


def _null(v: Any) -> Any:
    if v is not None:
        raise _No
    return v


# The models' own validators, which the schema does not describe (a test checks that these
# are all of them): a carry names a part or two points; layer names are unique.
def _carry(carry: Any) -> None:
    if (carry.part is None) == (carry.tip is None or carry.base is None):
        raise _No


def _scene(scene: Any) -> None:
    names = [layer.name for layer in scene.layers]
    if len(set(names)) != len(names):
        raise _No


_AFTER: dict[str, Callable[[Any], None]] = {"CarryModel": _carry, "SceneModel": _scene}
# Checked by the models only: records of these would not be what the compilers expect.
_MODELS_ONLY = ("FigureModel",)

_built: tuple[_Compiler, Check] | None = None
_building = threading.Lock()


def _scene_check() -> tuple[_Compiler, Check]:
    """The schema's checks, compiled at the first call (once, whichever thread calls)."""
    global _built
    with _building:
        if _built is None:
            schema = json.loads(SCHEMA.read_text(encoding="utf-8"))
            compiler = _Compiler(schema)
            for name in _MODELS_ONLY:
                compiler.done[name] = _no
            top = {k: v for k, v in schema.items() if k != "$defs"}
            _built = (compiler, compiler.node(top, title="SceneModel"))
        return _built


def quick_scene(doc: Any) -> Any | None:
    """The records of a version 2 scene document, as the models would make them, or None
    when this check cannot vouch for the document (then ask the models)."""
    compiler, check = _scene_check()
    compiler.seen.rows = 0
    try:
        out = check(doc)
    except (_No, RecursionError):
        return None
    return out
