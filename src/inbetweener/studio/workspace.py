"""The studio's files: the scene being edited, its revision, saving, and the autosave journal.

- A scene file's **revision** is a digest of its bytes. A page saves with the revision it
  loaded; if the file changed since (another tab saved, or another program), the save is
  refused with :class:`Conflict` and nothing is overwritten silently.
- Saving writes the scene with :func:`inbetweener.formats.jsonio.dumps_readable` (one point
  per line), atomically (:func:`inbetweener.formats.atomic.write_text_atomic`).
- The **journal** holds the page's latest unsaved document, written atomically beside the
  scene (``.NAME.studio-journal.json``) a moment after every edit. If the browser or the
  server is killed, the next studio on that scene offers to recover it; a save removes it.
- Without a scene file the studio shows a bundled example; it is never written back into
  the package: the first save asks for a name in the studio's folder.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import threading
import time
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from ..errors import InbetweenerError
from ..formats.atomic import write_text_atomic
from ..formats.jsonio import FormatError, dumps_readable
from .security import PathError, confined

__all__ = [
    "EXAMPLE",
    "JOURNAL_FORMAT",
    "Conflict",
    "Opened",
    "Workspace",
    "new_scene",
    "revision_of",
]

EXAMPLE = "wave.json"
JOURNAL_FORMAT = "inbetweener/studio-journal"
OTHER_TAB_SECONDS = 15.0  # a journal written by another tab this recently: two tabs are open


class Conflict(InbetweenerError):
    """A save that would overwrite changes made since the page loaded the file."""

    def __init__(self, message: str, *, revision: str | None) -> None:
        super().__init__(message)
        self.revision = revision


def revision_of(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()[:16]


def new_scene() -> dict[str, Any]:
    """An empty scene to draw in: one layer holding one (still empty) key drawing."""
    return {
        "format": "inbetweener/scene",
        "version": 2,
        "canvas": {"width": 640, "height": 480, "fps": 12, "background": "#fdfbf6"},
        "curve": "analog",
        "styles": {"ink": {"width": 3, "color": "#222222"}},
        "drawings": {"key 1": {"points": [], "style": "ink"}},
        "paths": {},
        "layers": [
            {"name": "layer 1", "shots": [{"kind": "hold", "drawing": "key 1", "frames": 1}]}
        ],
    }


@dataclass
class Opened:
    """What the page gets when it opens a scene."""

    doc: Any
    path: str | None  # relative to the studio's folder; None: not saved anywhere yet
    revision: str | None
    example: bool = False
    error: str | None = None  # the file does not parse as JSON: nothing to edit


@dataclass
class Workspace:
    """The studio's folder and the scene open in it (one per server)."""

    root: Path
    path: str | None = None  # the scene, relative to root
    lock: threading.Lock = field(default_factory=threading.Lock)
    _journal_tab: tuple[str, float] | None = None

    @classmethod
    def for_scene(cls, scene: Path | None) -> Workspace:
        if scene is None:
            return cls(Path(os.path.realpath(Path.cwd())))
        real = Path(os.path.realpath(scene))
        return cls(real.parent, real.name)

    # -- reading -----------------------------------------------------------------------
    def open(self, relative: str | None = None) -> Opened:
        """The scene at ``relative`` (default: the studio's scene, or the bundled example)."""
        rel = self.path if relative is None else relative
        if rel is None:
            text = resources.files("inbetweener").joinpath("data/examples", EXAMPLE).read_text()
            return Opened(json.loads(text), None, None, example=True)
        target = confined(self.root, rel, suffixes=(".json",))
        name = target.relative_to(Path(os.path.realpath(self.root))).as_posix()
        if not target.exists():
            return Opened(new_scene(), name, None)
        data = target.read_bytes()
        revision = revision_of(data)
        try:
            doc = json.loads(data.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            where = f":{exc.lineno}:{exc.colno}" if isinstance(exc, json.JSONDecodeError) else ""
            return Opened(None, name, revision, error=f"{name}{where}: not valid JSON: {exc}")
        return Opened(doc, name, revision)

    def current_revision(self, relative: str) -> str | None:
        target = confined(self.root, relative, suffixes=(".json",))
        try:
            return revision_of(target.read_bytes())
        except FileNotFoundError:
            return None

    def scene_files(self) -> list[str]:
        """The .json files of the studio's folder (not its hidden files or subfolders)."""
        out = []
        with contextlib.suppress(OSError):
            for entry in sorted(os.scandir(self.root), key=lambda e: e.name):
                if entry.name.endswith(".json") and not entry.name.startswith("."):
                    with contextlib.suppress(PathError):
                        confined(self.root, entry.name)
                        out.append(entry.name)
        return out

    # -- saving ------------------------------------------------------------------------
    def save(
        self, doc: Any, relative: str | None, base_revision: str | None, *, force: bool = False
    ) -> tuple[str, str]:
        """Write ``doc`` to ``relative`` (default: the scene); returns (path, new revision).

        Refused with :class:`Conflict` when the file changed since ``base_revision`` (or, for
        a file the page did not load, when it exists), unless ``force``."""
        rel = relative or self.path
        if rel is None:
            raise PathError("this scene has no file yet: give a name to save it under")
        target = confined(self.root, rel, suffixes=(".json",))
        _refuse_package(target)
        name = target.relative_to(Path(os.path.realpath(self.root))).as_posix()
        text = dumps_readable(doc)
        with self.lock:
            now = self.current_revision(name)
            if not force and now is not None and now != base_revision:
                if base_revision is None:
                    raise Conflict(f"{name} exists already; save over it?", revision=now)
                raise Conflict(
                    f"{name} was changed since this page opened it (saved from another tab or "
                    "program); saving now would overwrite those changes",
                    revision=now,
                )
            write_text_atomic(target, text)
            old = self.path
            self.path = name
            if old != name:
                self.discard_journal(old)
            self.discard_journal(name)
        return name, revision_of(text.encode("utf-8"))

    # -- the journal -------------------------------------------------------------------
    def journal_path(self, relative: str | None) -> Path:
        stem = Path(relative).name if relative else "untitled"
        folder = self.root / Path(relative).parent if relative else self.root
        return folder / f".{stem}.studio-journal.json"

    def write_journal(
        self, doc: Any, relative: str | None, revision: str | None, tab: str
    ) -> dict[str, Any]:
        """Keep the page's unsaved ``doc``; says whether another tab wrote it just before."""
        if relative is not None:
            confined(self.root, relative, suffixes=(".json",))
        now = time.time()
        record = {
            "format": JOURNAL_FORMAT,
            "scene": relative,
            "revision": revision,
            "tab": tab,
            "saved_at": now,
            "doc": doc,
        }
        with self.lock:
            previous = self._journal_tab
            write_text_atomic(self.journal_path(relative), json.dumps(record))
            self._journal_tab = (tab, now)
        other = (
            previous is not None and previous[0] != tab and now - previous[1] < OTHER_TAB_SECONDS
        )
        return {"saved_at": now, "other_tab": other}

    def read_journal(self, relative: str | None) -> dict[str, Any] | None:
        path = self.journal_path(relative)
        try:
            record = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        if not isinstance(record, dict) or record.get("format") != JOURNAL_FORMAT:
            return None
        return record

    def discard_journal(self, relative: str | None) -> None:
        with contextlib.suppress(FileNotFoundError):
            self.journal_path(relative).unlink()


def _refuse_package(target: Path) -> None:
    """Never write into the installed package (its bundled examples stay as shipped)."""
    package = Path(os.path.realpath(str(resources.files("inbetweener"))))
    if target == package or package in target.parents:
        raise FormatError(
            f"{target.name}: is inside the inbetweener package; save your scene in your own folder"
        )
