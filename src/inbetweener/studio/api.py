"""The studio's JSON API: each handler is a few lines around a call into the core.

Every answer is JSON; a refusal is ``{"error": {"message", "loc", "point", "kind"}}`` with
an HTTP status saying what kind of refusal it is (400 bad input, 404 no such thing, 409 a
save conflict or a journal another open tab owns, 410 a preview token or journal version
the server no longer has, 413 too large).
"""

from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
from starlette.concurrency import run_in_threadpool
from starlette.requests import Request
from starlette.responses import JSONResponse, Response

from ..core.smooth import METHODS
from ..core.timing import EASE_FAMILIES
from ..errors import InbetweenerError
from ..records import SHOT_KINDS
from ..scene.fields import MAX_FRAMES
from ..style import DEFAULT_CURVE
from .geometry import located, smooth_rows
from .jobs import EXPORTS, Jobs
from .journal import Refused, check_tab
from .live import TURN_AXES, LiveFigures, track_values
from .preview import Previewer
from .security import BodyTooLarge, PathError, confined
from .sweep import FIRST_BYTES, Sweeps
from .workspace import Conflict, Workspace

__all__ = ["MAX_SMOOTH_POINTS", "Api"]

MAX_SMOOTH_POINTS = 200_000


def _error(message: str, status: int = 400, **extra: Any) -> JSONResponse:
    return JSONResponse({"error": {"message": message, **extra}}, status_code=status)


class BadRequest(Exception):
    def __init__(self, message: str, status: int = 400) -> None:
        super().__init__(message)
        self.status = status


async def _body(request: Request) -> dict[str, Any]:
    if not request.headers.get("content-type", "").startswith("application/json"):
        raise BadRequest("send JSON (Content-Type: application/json)", 415)
    try:
        raw = await request.body()
    except BodyTooLarge as exc:
        raise BadRequest(str(exc), 413) from None
    try:
        data = json.loads(raw, parse_constant=_no_constant)
    except (ValueError, RecursionError) as exc:
        raise BadRequest(f"the request is not valid JSON: {exc}") from None
    if not isinstance(data, dict):
        raise BadRequest("expected a JSON object")
    return data


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number JSON allows")


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _index(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool) and v >= 0


def _within(items: Any, i: int) -> bool:
    """Whether ``items`` is a list of objects with an object at index ``i``."""
    return isinstance(items, list) and 0 <= i < len(items) and isinstance(items[i], dict)


def _int(data: dict[str, Any], key: str, default: int | None = None) -> int:
    v = data.get(key, default)
    if not isinstance(v, int) or isinstance(v, bool):
        raise BadRequest(f"{key}: expected an integer")
    return v


class Api:
    """The handlers, sharing one workspace, previewer, live figures and export jobs."""

    def __init__(self, workspace: Workspace) -> None:
        self.ws = workspace
        self.previewer = Previewer()
        self.live = LiveFigures()
        self.sweeps = Sweeps(self.live)
        self.jobs = Jobs()

    def endpoint(self, name: str) -> Any:
        """The handler ``self.<name>``, with bad input turned into located refusals."""

        async def run(request: Request) -> Response:
            return await self.handle(name, request)

        return run

    async def handle(self, name: str, request: Request) -> Response:
        try:
            result: Response = await getattr(self, name)(request)
            return result
        except BadRequest as exc:
            return _error(str(exc), exc.status)
        except PathError as exc:
            return _error(str(exc), 400, kind="path")
        except Refused as exc:
            return _error(str(exc), exc.status, kind="journal")
        except Conflict as exc:
            return _error(str(exc), 409, kind="conflict", revision=exc.revision)
        except InbetweenerError as exc:
            return JSONResponse({"error": located(exc, source="scene")}, status_code=400)

    # -- the session and files --------------------------------------------------------
    async def ping(self, request: Request) -> Response:
        """The page asks whether the server answers again (after it stopped answering)."""
        return JSONResponse({"ok": True})

    async def session(self, request: Request) -> Response:
        """What a new tab opens first: the command line's scene (or the bundled example)."""
        tab = check_tab(request.query_params.get("tab", "-"))
        return JSONResponse(self._opened(self.ws.open(), tab))

    def _opened(self, opened: Any, tab: str) -> dict[str, Any]:
        journals = self.ws.journals
        journals.heard(tab)
        offer = None if opened.error else journals.offer(opened.path, tab, opened.doc)
        return {
            "folder": str(self.ws.root),
            "path": opened.path,
            "doc": opened.doc,
            "revision": opened.revision,
            "example": opened.example,
            "load_error": opened.error,
            "journal": offer,
            "methods": list(METHODS),
            "default_curve": DEFAULT_CURVE,  # a scene that names no curve is drawn with it
            "ease_families": list(EASE_FAMILIES),
            "exports": {k: e._asdict() for k, e in EXPORTS.items()},
            "turn_axes": TURN_AXES,
            "shot_kinds": {
                k.name: {
                    "label": k.label,
                    "min_frames": k.min_frames,
                    "switchable": k.switchable,
                    "template": k.template,
                }
                for k in SHOT_KINDS.values()
            },
            "limits": {"max_frames": MAX_FRAMES},
            "files": self.ws.scene_files(),
        }

    async def open_file(self, request: Request) -> Response:
        """Open ``path`` for the tab ``tab`` (the server remembers no file for anyone)."""
        data = await _body(request)
        path = data.get("path")
        if not isinstance(path, str):
            raise BadRequest("path: expected a file name")
        tab = check_tab(data.get("tab", "-"))
        return JSONResponse(self._opened(self.ws.open(path), tab))

    async def save(self, request: Request) -> Response:
        data = await _body(request)
        doc = data.get("doc")
        path = data.get("path")
        if path is not None and not isinstance(path, str):
            raise BadRequest("path: expected a file name")
        tab = check_tab(data["tab"]) if "tab" in data else None
        was = self.ws.name_of(data.get("was")) if tab is not None else None
        check = data.get("check", True)
        if check:
            _, _, err = await run_in_threadpool(self.previewer.compile, doc)
            if err is not None and not data.get("invalid_ok"):
                return JSONResponse({"error": {**err, "kind": "invalid_save"}}, status_code=400)
        revision = data.get("revision")
        name, revision = await run_in_threadpool(
            lambda: self.ws.save(
                doc, path, revision, force=bool(data.get("force")), tab=tab, was=was
            )
        )
        return JSONResponse({"path": name, "revision": revision})

    def _journal_of(self, data: Any) -> tuple[str | None, str, str | None]:
        """The file, tab and revision a journal request names."""
        path = self.ws.name_of(data.get("path"))
        revision = data.get("revision")
        return path, check_tab(data.get("tab")), revision if isinstance(revision, str) else None

    async def journal_put(self, request: Request) -> Response:
        """The tab's whole unsaved document of its file: {path, tab, revision, seq, doc}."""
        data = await _body(request)
        path, tab, revision = self._journal_of(data)
        seq = _int(data, "seq", 0)
        write = self.ws.journals.write
        out = await run_in_threadpool(
            lambda: write(data.get("doc"), path, tab=tab, revision=revision, seq=seq)
        )
        return JSONResponse(out)

    async def journal_patch(self, request: Request) -> Response:
        """What changed in the tab's document since its version ``base`` (null: since the
        file at ``revision``): {path, tab, revision, base, seq, ops} (see
        :func:`.journal.apply_patch`); 410 when that version is not kept."""
        data = await _body(request)
        path, tab, revision = self._journal_of(data)
        base = data.get("base")
        if base is not None:
            base = _int(data, "base")
        seq = _int(data, "seq")

        def run() -> dict[str, Any]:
            file_doc = self.ws.file_doc(path, revision) if base is None else None
            return self.ws.journals.patch(
                path, tab=tab, revision=revision, base=base, seq=seq,
                ops=data.get("ops"), file_doc=file_doc,
            )  # fmt: skip

        return JSONResponse(await run_in_threadpool(run))

    async def journal_get(self, request: Request) -> Response:
        """A journal, named by ?path (none: the untitled scene's) and ?tab."""
        q = request.query_params
        path, tab, _ = self._journal_of({"path": q.get("path"), "tab": q.get("tab")})
        record = self.ws.journals.read(path, tab)
        if record is None:
            return _error("there is no such journal", 404)
        return JSONResponse(record)

    async def journal_delete(self, request: Request) -> Response:
        """Discard ?tab's journal of ?path, asked by the tab ?by: its own, or an orphan's
        (409 for the journal of another tab still open)."""
        q = request.query_params
        path, tab, _ = self._journal_of({"path": q.get("path"), "tab": q.get("tab")})
        by = check_tab(q.get("by"))
        self.ws.journals.discard(path, tab, by=by)
        return JSONResponse({"ok": True})

    # -- geometry ---------------------------------------------------------------------
    async def smooth(self, request: Request) -> Response:
        data = await _body(request)
        rows = data.get("points")
        if not isinstance(rows, list):
            raise BadRequest("points: expected a list of [x, y, kind] rows")
        if len(rows) > MAX_SMOOTH_POINTS:
            raise BadRequest(f"points: {len(rows)} points; at most {MAX_SMOOTH_POINTS:,} at once")
        closed = data.get("closed") or []
        if not isinstance(closed, list) or not all(isinstance(c, int) for c in closed):
            raise BadRequest("closed: expected stroke indices")
        tol = data.get("tolerance", 0.25)
        if not isinstance(tol, (int, float)) or not 0.01 <= tol <= 50:
            raise BadRequest("tolerance: expected a number of pixels, 0.01 to 50")
        out = smooth_rows(
            rows, closed=closed, method=str(data.get("method", DEFAULT_CURVE)), tolerance=float(tol)
        )
        return JSONResponse(out)

    async def fit(self, request: Request) -> Response:
        """A freehand stroke: the pen's samples {points: [[x, y], …], tolerance, method,
        pressures (optional, one a sample)} fitted with typed points (see :mod:`.freehand`),
        with the error reached; with pressures, the rows carry their line weight."""
        from .freehand import fit_pen

        data = await _body(request)
        tol = data.get("tolerance", 1.5)
        if isinstance(tol, bool) or not isinstance(tol, (int, float)) or not 0.1 <= tol <= 50:
            raise BadRequest("tolerance: expected a number of pixels, 0.1 to 50")
        method = data.get("method", "analog")
        samples = data.get("points")
        if not isinstance(samples, list) or not all(
            isinstance(p, list) and len(p) >= 2 and all(_number(v) for v in p[:2]) for p in samples
        ):
            raise BadRequest("points: expected the pen's samples, [x, y] rows")
        pressures = data.get("pressures")
        if pressures is not None and not (
            isinstance(pressures, list)
            and len(pressures) == len(samples)
            and all(_number(v) for v in pressures)
        ):
            raise BadRequest("pressures: expected one number a sample, 0 to 1")
        try:
            out = await run_in_threadpool(
                lambda: fit_pen(
                    [p[:2] for p in samples],
                    tolerance=float(tol),
                    method=method,
                    pressures=pressures,
                )
            )
        except ValueError as exc:
            raise BadRequest(str(exc)) from None
        return JSONResponse(out)

    async def preview(self, request: Request) -> Response:
        """Compile a document; answer its frames ``frames`` and the ticks of one shot."""
        started = time.perf_counter()
        data = await _body(request)
        out = await run_in_threadpool(self.preview_of, data.get("doc"), data, started=started)
        return JSONResponse(out)

    def preview_of(
        self, doc: Any, data: dict[str, Any], *, started: float | None = None
    ) -> dict[str, Any]:
        """The preview answer for ``doc`` (compiled, its frames ``data["frames"]`` drawn and
        encoded, the ticks of ``data["ticks"]``), in one go; also on the live socket."""
        started = time.perf_counter() if started is None else started
        token, compiled, err = self.previewer.compile(doc)
        if compiled is None:
            return {"token": token, "error": err}
        out = self._frames_of(token, compiled, data)
        out["server_ms"] = round((time.perf_counter() - started) * 1000, 2)
        return out

    async def frames(self, request: Request) -> Response:
        data = await _body(request)
        token = data.get("token")
        compiled = self.previewer.get(token) if isinstance(token, str) else None
        if compiled is None or not isinstance(token, str):
            return _error("this preview is no longer kept; send the document again", 410)
        return JSONResponse(await run_in_threadpool(self._frames_of, token, compiled, data))

    def _frames_of(self, token: str, compiled: Any, data: dict[str, Any]) -> dict[str, Any]:
        want = data.get("frames") or []
        if not isinstance(want, list) or len(want) > 2000:
            raise BadRequest("frames: expected a list of frame indices")
        indices = [i for i in want if isinstance(i, int) and not isinstance(i, bool)]
        frames, err = self.previewer.frames(compiled, indices)
        out: dict[str, Any] = {"token": token, **self.previewer.summary(compiled)}
        out["frames"] = frames
        if err is not None:
            out["error"] = err
        ticks = data.get("ticks")
        if isinstance(ticks, list) and len(ticks) == 2 and all(isinstance(v, int) for v in ticks):
            out["ticks"] = self.previewer.ticks(compiled, ticks[0], ticks[1])
        return out

    async def align(self, request: Request) -> Response:
        """Resample two keys so that they correspond (an explicit step the user sees)."""
        from ..core.align import align
        from ..core.drawing import Drawing, DrawingError

        data = await _body(request)
        a_rows, b_rows = data.get("a"), data.get("b")
        if not isinstance(a_rows, list) or not isinstance(b_rows, list):
            raise BadRequest("a, b: expected two drawings' points")
        keep = [int(k) for k in data.get("keep") or [] if isinstance(k, int)]
        pairs = [
            (int(p[0]), int(p[1]))
            for p in data.get("pairs") or []
            if isinstance(p, list) and len(p) == 2 and all(isinstance(v, int) for v in p)
        ]
        shut = {}
        for key in ("a_closed", "b_closed"):
            c = data.get(key) or []
            if not isinstance(c, list) or not all(_index(v) for v in c):
                raise BadRequest(f"{key}: expected the indices of the closed strokes")
            shut[key] = c
        a = Drawing.from_rows(a_rows, closed=shut["a_closed"])
        b = Drawing.from_rows(b_rows, closed=shut["b_closed"])

        def run() -> Any:
            # ``pairs`` (named correspondences) is newer than ``keep``: passed only when used.
            extra: dict[str, Any] = {"pairs": pairs} if pairs else {}
            try:
                return align(a, b, keep=keep, **extra), True
            except DrawingError:
                if not keep:
                    raise
                # The kept points do not fall alike in both keys: anchor ends and corners only.
                return align(a, b, **extra), False

        al, kept = await run_in_threadpool(run)
        # Every original point of the first key, renumbered: its own new index where it is an
        # anchor, else the nearest new point (for the parts' ranges and representative points).
        new = al.start.points
        near = np.argmin(((a.points[:, None, :] - new[None, :, :]) ** 2).sum(axis=2), axis=1)
        index = np.where(al.start_index >= 0, al.start_index, near)
        return JSONResponse(
            {
                "a": [list(r) for r in al.start.rows()],
                "b": [list(r) for r in al.end.rows()],
                "closed": [s for s, c in enumerate(al.start.closed) if c],
                "a_index": index.tolist(),
                "b_index": al.end_index.tolist(),
                "kept": kept,
            }
        )

    async def sheet(self, request: Request) -> Response:
        """The scene's contact sheet, drawn by the renderer, as a PNG."""
        from ..render import render

        data = await _body(request)
        _, compiled, err = await run_in_threadpool(self.previewer.compile, data.get("doc"))
        if compiled is None:
            return JSONResponse({"error": err}, status_code=400)
        which = "onion" if data.get("which") == "onion" else "contact"

        def draw() -> bytes:
            with tempfile.TemporaryDirectory(prefix="inbetweener-studio-") as tmp:
                out = Path(tmp) / f"{which}.png"
                render(compiled.scene, out, writer=which)
                return out.read_bytes()

        png = await run_in_threadpool(draw)
        return Response(png, media_type="image/png")

    # -- export -----------------------------------------------------------------------
    async def export(self, request: Request) -> Response:
        data = await _body(request)
        writer = data.get("writer")
        if writer not in EXPORTS:
            raise BadRequest(f"writer: expected one of {', '.join(EXPORTS)}")
        output = data.get("output")
        target = confined(self.ws.root, str(output), suffixes=(EXPORTS[writer].suffix,))
        _, compiled, err = await run_in_threadpool(self.previewer.compile, data.get("doc"))
        if compiled is None:
            return JSONResponse({"error": err}, status_code=400)
        shown = target.relative_to(self.ws.root.resolve()).as_posix()
        job = self.jobs.start(compiled.scene, target, shown, writer)
        return JSONResponse(job.public())

    async def job(self, request: Request) -> Response:
        job = self.jobs.get(request.path_params["job_id"])
        if job is None:
            return _error("no such export", 404)
        return JSONResponse(job.public())

    async def job_cancel(self, request: Request) -> Response:
        job = self.jobs.get(request.path_params["job_id"])
        if job is None:
            return _error("no such export", 404)
        job.cancel.set()
        return JSONResponse(job.public())

    # -- figures ----------------------------------------------------------------------
    async def sweep(self, request: Request) -> Response:
        """A slider's figure at every one of its positions (see :mod:`.sweep`): begun with
        {doc, layer, shot, pot, values}, then {sweep, since, at} for the positions made since
        (a head's are made in the background, near ``at``, the slider's value, first).
        Binary: a header and float32 points."""
        data = await _body(request)
        if "sweep" in data:
            since = data.get("since", 0)
            if not isinstance(since, int) or isinstance(since, bool) or since < 0:
                raise BadRequest("since: expected how many positions the page has")
            found = self.sweeps.get(data["sweep"]) if isinstance(data["sweep"], str) else None
            if found is None:
                return _error("this sweep is no longer kept; ask for it again", 410)
            found.aim(data.get("at"))
            body = await run_in_threadpool(found.answer, since, wait=0.5)
            return Response(body, media_type="application/octet-stream")
        layer, shot = _int(data, "layer"), _int(data, "shot")
        pot = data.get("pot")
        values = data.get("values") or {}
        if not isinstance(pot, str):
            raise BadRequest("pot: expected the name of a slider")
        if not isinstance(values, dict):
            raise BadRequest("values: expected the sliders' values")
        started = await run_in_threadpool(
            self.sweeps.start, data.get("doc"), layer, shot, pot, values
        )
        body = await run_in_threadpool(started.answer, 0, wait=0.1, limit=FIRST_BYTES)
        return Response(body, media_type="application/octet-stream")

    async def pots(self, request: Request) -> Response:
        """The sliders of a shot (an analog figure's pots, or a head's yaw, pitch, roll) and
        their tracks' values at ``frame``."""
        data = await _body(request)
        doc = data.get("doc")
        layer, shot = _int(data, "layer"), _int(data, "shot")
        frame = data.get("frame", 0)
        if not isinstance(frame, (int, float)) or isinstance(frame, bool):
            raise BadRequest("frame: expected a number")
        layers: Any = doc.get("layers") if isinstance(doc, dict) else None
        shots: Any = layers[layer].get("shots") if _within(layers, layer) else None
        if not _within(shots, shot):
            raise BadRequest(f"layers[{layer}].shots[{shot}]: there is no such shot")
        kind = shots[shot].get("kind")
        if kind == "turn":
            pots = [{"name": k, "low": lo, "high": hi, "default": 0.0}
                    for k, (lo, hi) in TURN_AXES.items()]  # fmt: skip
        else:
            pots = self.live.pots(doc, layer, shot)
        values = await run_in_threadpool(track_values, doc, layer, shot, float(frame))
        return JSONResponse({"pots": pots, "values": values})
