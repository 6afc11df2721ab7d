"""The autosave journals: a page's unsaved document, one journal per file and tab.

- A journal belongs to one scene file (or to the untitled scene) *and* one tab: it is
  written beside the scene as ``.NAME.TAB.studio-journal.json``. Every request names both;
  the server keeps no "current file" of its own, so a tab's work can never be journaled
  under another tab's file.
- The page sends its document once, then **patches** (:func:`apply_patch`): what changed
  since the version the server acknowledged (``seq``). The first patch may start from the
  file itself, at the revision the page loaded. A patch on a version the server no longer
  has (restarted, or the journal was removed) is refused with 410: the page then sends the
  whole document.
- A tab is **live** while this server heard from it in the last :data:`LIVE_SECONDS` (a
  page with unsaved edits touches its journal every few seconds). Another tab may recover a
  copy of a live tab's journal but not delete it; a journal whose tab is no longer live is
  an orphan, offered to whoever opens its file, and theirs to recover or discard.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..formats.atomic import write_text_atomic

__all__ = [
    "JOURNAL_FORMAT",
    "LIVE_SECONDS",
    "MAX_OPS",
    "Journals",
    "Refused",
    "apply_patch",
    "check_tab",
]

JOURNAL_FORMAT = "inbetweener/studio-journal"
LIVE_SECONDS = 30.0  # a tab heard from this recently is still open
MAX_OPS = 10_000  # operations in one patch
_TAB = re.compile(r"[A-Za-z0-9_-]{1,32}")
_SUFFIX = ".studio-journal.json"


class Refused(Exception):
    """A journal request refused, with the HTTP status saying why (409, 410, 400)."""

    def __init__(self, message: str, status: int) -> None:
        super().__init__(message)
        self.status = status


def check_tab(tab: Any) -> str:
    if not isinstance(tab, str) or not _TAB.fullmatch(tab):
        raise Refused("tab: expected the tab's name (1 to 32 letters, digits, - or _)", 400)
    return tab


# -- patches ---------------------------------------------------------------------------
def _step(node: Any, key: Any, where: list[Any]) -> Any:
    if isinstance(node, dict) and isinstance(key, str) and key in node:
        return node[key]
    if isinstance(node, list) and _index(key) and key < len(node):
        return node[key]
    raise Refused(f"patch: {where + [key]} does not exist", 400)


def _index(key: Any) -> bool:
    return isinstance(key, int) and not isinstance(key, bool) and key >= 0


def apply_patch(doc: Any, ops: Any) -> Any:
    """``doc`` changed by ``ops`` (in place where it can be; the result is returned).

    An operation is ``["set", path, value]`` (an object's key, new or not, or an existing
    list item), ``["del", path]`` (an object's key) or ``["splice", path, start, count,
    items]`` (a list's items ``start``…``start+count`` replaced by ``items``); a path is
    the list of keys and indices from the document down. Anything else is refused
    (:class:`Refused`, 400), and the document is then not to be used."""
    if not isinstance(ops, list) or len(ops) > MAX_OPS:
        raise Refused(f"ops: expected a list of at most {MAX_OPS} operations", 400)
    for op in ops:
        if not isinstance(op, list) or len(op) < 2 or not isinstance(op[1], list):
            raise Refused("ops: each operation is [kind, path, …]", 400)
        kind, path = op[0], op[1]
        if kind == "set" and len(op) == 3 and not path:
            doc = op[2]
            continue
        if kind == "splice" and len(op) == 5:
            target = doc
            for n, key in enumerate(path):
                target = _step(target, key, path[:n])
            start, count, items = op[2], op[3], op[4]
            ok = isinstance(target, list) and _index(start) and _index(count)
            if not ok or not isinstance(items, list) or start + count > len(target):
                raise Refused(f"patch: cannot splice {path} at {start}", 400)
            target[start : start + count] = items
            continue
        if not path or kind not in ("set", "del") or len(op) != (3 if kind == "set" else 2):
            raise Refused(f"ops: unknown operation {str(kind)[:20]!r}", 400)
        parent = doc
        for n, key in enumerate(path[:-1]):
            parent = _step(parent, key, path[:n])
        key = path[-1]
        in_list = isinstance(parent, list) and _index(key) and key < len(parent)
        if kind == "set" and ((isinstance(parent, dict) and isinstance(key, str)) or in_list):
            parent[key] = op[2]
        elif kind == "del" and isinstance(parent, dict) and isinstance(key, str) and key in parent:
            del parent[key]
        else:
            raise Refused(f"patch: cannot {kind} {path}", 400)
    return doc


# -- the journals ----------------------------------------------------------------------
@dataclass
class Journals:
    """The journals of a folder's scenes, and the tabs this server heard from."""

    root: Path
    lock: threading.Lock = field(default_factory=threading.Lock)
    _kept: dict[tuple[str | None, str], dict[str, Any]] = field(default_factory=dict)
    _heard: dict[str, float] = field(default_factory=dict)

    def path(self, relative: str | None, tab: str) -> Path:
        """Where ``tab``'s journal of ``relative`` (None: the untitled scene) is written."""
        stem = Path(relative).name if relative else "untitled"
        folder = self.root / Path(relative).parent if relative else self.root
        return folder / f".{stem}.{check_tab(tab)}{_SUFFIX}"

    def heard(self, tab: str) -> None:
        self._heard[tab] = time.monotonic()

    def live(self, tab: str) -> bool:
        at = self._heard.get(tab)
        return at is not None and time.monotonic() - at < LIVE_SECONDS

    def _write(self, relative: str | None, tab: str, record: dict[str, Any]) -> None:
        write_text_atomic(self.path(relative, tab), json.dumps(record))
        self._kept[(relative, tab)] = record

    def write(
        self, doc: Any, relative: str | None, *, tab: str, revision: str | None, seq: int
    ) -> dict[str, Any]:
        """Keep ``tab``'s whole unsaved ``doc`` of ``relative``, as its version ``seq``."""
        record = {
            "format": JOURNAL_FORMAT,
            "scene": relative,
            "revision": revision,
            "tab": tab,
            "seq": seq,
            "saved_at": time.time(),
            "doc": doc,
        }
        with self.lock:
            self.heard(tab)
            self._write(relative, tab, record)
        return self._answer(relative, tab, record)

    def patch(
        self,
        relative: str | None,
        *,
        tab: str,
        revision: str | None,
        base: int | None,
        seq: int,
        ops: Any,
        file_doc: Any = None,
    ) -> dict[str, Any]:
        """Change ``tab``'s journal of ``relative`` from its version ``base`` to ``seq`` by
        ``ops``; ``base`` None: from ``file_doc``, the file at the page's revision. No ops:
        the page is still open (nothing is rewritten)."""
        with self.lock:
            self.heard(tab)
            if base is None:
                if file_doc is None:
                    raise Refused("the file is not as the page loaded it: send the document", 410)
                record = {"format": JOURNAL_FORMAT, "scene": relative, "tab": tab, "doc": file_doc}
            else:
                found = self._kept.get((relative, tab)) or self.read(relative, tab)
                if found is None or found.get("seq") != base:
                    raise Refused("this journal's version is not kept: send the document", 410)
                record = found
            if not ops and base is not None:
                with contextlib.suppress(OSError):
                    os.utime(self.path(relative, tab))
                return self._answer(relative, tab, record)
            self._kept.pop((relative, tab), None)  # until the patch is whole
            record["doc"] = apply_patch(record["doc"], ops)
            record.update(revision=revision, seq=seq, saved_at=time.time())
            self._write(relative, tab, record)
        return self._answer(relative, tab, record)

    def _answer(self, relative: str | None, tab: str, record: dict[str, Any]) -> dict[str, Any]:
        """Also says whether another open tab journals the same file (from memory: an answer
        at every edit does not read the other journals)."""
        other = any(r == relative and t != tab and self.live(t) for r, t in self._kept)
        return {"saved_at": record.get("saved_at"), "seq": record.get("seq"), "other_tab": other}

    def read(self, relative: str | None, tab: str) -> dict[str, Any] | None:
        try:
            record = json.loads(self.path(relative, tab).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        ok = isinstance(record, dict) and record.get("format") == JOURNAL_FORMAT
        ok = ok and record.get("scene") == relative and record.get("tab") == tab
        return record if ok else None

    def of(self, relative: str | None) -> list[dict[str, Any]]:
        """Every tab's journal of ``relative``, newest first."""
        stem = Path(relative).name if relative else "untitled"
        folder = self.root / Path(relative).parent if relative else self.root
        out = []
        with contextlib.suppress(OSError):
            for entry in os.scandir(folder):
                name = entry.name
                head = f".{stem}."
                if not (name.startswith(head) and name.endswith(_SUFFIX)):
                    continue
                tab = name[len(head) : -len(_SUFFIX)]
                if _TAB.fullmatch(tab) and (record := self.read(relative, tab)) is not None:
                    out.append(record)
        out.sort(key=lambda r: -float(r.get("saved_at") or 0))
        return out

    def offer(self, relative: str | None, tab: str, file_doc: Any) -> dict[str, Any] | None:
        """The journal to offer ``tab`` opening ``relative``: its own, else the newest other
        one, when it holds something the file does not; ``live``: its tab is still open."""
        found = [j for j in self.of(relative) if j.get("doc") != file_doc]
        found.sort(key=lambda j: j["tab"] != tab)  # its own first (a reload)
        if not found:
            return None
        j = found[0]
        live = j["tab"] != tab and self.live(j["tab"])
        return {"saved_at": j.get("saved_at"), "scene": relative, "tab": j["tab"], "live": live}

    def discard(self, relative: str | None, tab: str, *, by: str) -> None:
        """Remove ``tab``'s journal of ``relative``, asked by tab ``by``: its own, or an
        orphan; never the journal of another tab still open (409)."""
        with self.lock:
            if tab != by and self.live(tab):
                raise Refused(
                    "these edits belong to another tab that is still open; they are kept", 409
                )
            self._kept.pop((relative, tab), None)
            with contextlib.suppress(FileNotFoundError):
                self.path(relative, tab).unlink()

    def discard_own(self, relative: str | None, tab: str) -> None:
        with self.lock:
            self._kept.pop((relative, tab), None)
            with contextlib.suppress(FileNotFoundError):
                self.path(relative, tab).unlink()
