"""The studio's files: the scene being edited, its revision, saving, and the autosave journal.

- A scene file's **revision** is a digest of its bytes. A page saves with the revision it
  loaded; if the file changed since (another tab saved, or another program), the save is
  refused with :class:`Conflict` and nothing is overwritten silently.
- Saving writes the scene with :func:`inbetweener.formats.jsonio.dumps_readable` (one point
  per line), atomically (:func:`inbetweener.formats.atomic.write_text_atomic`).
- The **journals** (:mod:`.journal`) hold each tab's latest unsaved document of a file,
  beside it, written at every edit. If the browser or the server is killed, the next page
  on that scene offers to recover it; a save removes the saving tab's journal.
- The server keeps no "current file": every request names its file (and revision); the
  scene given on the command line is only what a new tab opens first.
- Without a scene file the studio shows a bundled example; it is never written back into
  the package: the first save asks for a name in the studio's folder.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import threading
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from ..errors import InbetweenerError
from ..formats.atomic import write_text_atomic
from ..formats.jsonio import FormatError, dumps_readable
from .journal import Journals
from .security import PathError, confined

__all__ = [
    "EXAMPLE",
    "Conflict",
    "Opened",
    "Workspace",
    "new_scene",
    "revision_of",
]

EXAMPLE = "wave.json"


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
    """The studio's folder, the scene a new tab opens first, and the journals."""

    root: Path
    path: str | None = None  # the command line's scene, relative to root
    lock: threading.Lock = field(default_factory=threading.Lock)
    journals: Journals = field(init=False)

    def __post_init__(self) -> None:
        self.journals = Journals(self.root)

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

    def name_of(self, relative: Any) -> str | None:
        """``relative`` as the folder's own name of a scene (None: the untitled scene); a
        path that leaves the folder or is no scene name is refused (:class:`PathError`)."""
        if relative is None:
            return None
        if not isinstance(relative, str):
            raise PathError("path: expected a file name")
        target = confined(self.root, relative, suffixes=(".json",))
        return target.relative_to(Path(os.path.realpath(self.root))).as_posix()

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
        self,
        doc: Any,
        relative: str | None,
        base_revision: str | None,
        *,
        force: bool = False,
        tab: str | None = None,
        was: str | None = None,
    ) -> tuple[str, str]:
        """Write ``doc`` to ``relative``; returns (path, new revision). ``tab``'s journals of
        the file and of ``was`` (the file it edited before, on a save as) are removed.

        Refused with :class:`Conflict` when the file changed since ``base_revision`` (or, for
        a file the page did not load, when it exists), unless ``force``."""
        rel = relative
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
        if tab is not None:
            self.journals.discard_own(name, tab)
            if was != name:
                self.journals.discard_own(was, tab)
        return name, revision_of(text.encode("utf-8"))

    def file_doc(self, relative: str | None, revision: str | None) -> Any:
        """The file's document if it is still at ``revision`` (else None)."""
        if relative is None or revision is None:
            return None
        opened = self.open(relative)
        return opened.doc if opened.revision == revision and opened.error is None else None


def _refuse_package(target: Path) -> None:
    """Never write into the installed package (its bundled examples stay as shipped)."""
    package = Path(os.path.realpath(str(resources.files("inbetweener"))))
    if target == package or package in target.parents:
        raise FormatError(
            f"{target.name}: is inside the inbetweener package; save your scene in your own folder"
        )
