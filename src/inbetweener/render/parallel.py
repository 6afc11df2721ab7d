"""Drawing frames in parallel: worker processes on this machine, or a Dask cluster.

Rendering a frame range is a pure function of the scene and the range, so each worker loads
the scene once (from its file, or from the validated document) and draws chunks of frames.
Workers die with the process that started them (on Linux each asks for SIGKILL when its
parent dies, which ends it even while it is stopped), so a killed render leaves no orphans
writing frames or stopped forever; a render that is stopped ends its workers, stopped ones
too. Ctrl-C and SIGTERM that come while the workers are being started wait until they are
(a signal landing in Python's own fork handlers would be lost there).
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading
import time
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..errors import OptionError
from ..scene import Scene, load_scene, scene_from_json
from .pixels import FrameRenderer, RasterOptions, encode_png

if TYPE_CHECKING:
    from concurrent.futures import ProcessPoolExecutor

__all__ = [
    "Picture",
    "chunks",
    "dask_client",
    "picture_stream",
    "pixel_stream",
    "process_pool",
    "scene_source",
]

SceneSource = str | dict[str, Any]
# A frame's pixels and the rows it drew on (None: any row may differ from the background).
Picture = tuple[NDArray[np.uint8], tuple[int, int] | None]
# Writes frame ``index``: what needs the renderer is done at once, and what is left (e.g.
# compressing and writing the file) may be returned, to run while the next frame is drawn.
Finish = Callable[[], None]
FrameWriter = Callable[[FrameRenderer, int], Finish | None]

# One renderer per worker process, made by _init_worker (never used in the main process).
_WORKER: dict[str, Any] = {}


# The signals that stop a render: the parent handles them, and holds them while it forks.
_STOPS = {signal.SIGINT, signal.SIGTERM}
# How long stopped workers are given to end on SIGTERM before they are killed.
_END_SECONDS = 2.0


def _die_with_parent(parent: int) -> None:
    """Ask Linux to kill this worker when its parent dies (prctl PDEATHSIG). SIGKILL, not
    SIGTERM: a stopped process (SIGSTOP, Ctrl-Z) acts on no other signal until it is
    continued, and would stay stopped forever with its parent gone."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # pragma: no cover - not Linux
        return
    if os.getppid() != parent:  # the parent died before the signal was set
        os._exit(1)


def _init_worker(
    source: SceneSource, options: RasterOptions, fps: float | None, parent: int
) -> None:
    # A forked worker inherits the parent's handlers and its held signals (see _forking):
    # SIGTERM must end it at once, and Ctrl-C is the parent's to handle (it stops the
    # workers); a Ctrl-C held since the fork is dropped, a SIGTERM acted on.
    _die_with_parent(parent)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, _STOPS)
    scene = (
        scene_from_json(source, source="<scene>")
        if isinstance(source, dict)
        else load_scene(source)
    )
    _WORKER["renderer"] = FrameRenderer(scene, options, fps=fps)


def _ready() -> None:
    """A task that does nothing: submitting it starts the workers."""


@contextlib.contextmanager
def _forking() -> Iterator[None]:
    """Hold Ctrl-C and SIGTERM while worker processes are forked, then act on them.

    Python runs its own at-fork handlers (logging's locks, ...) in both processes, and a
    KeyboardInterrupt raised inside one is printed as "Exception ignored" and lost: the
    render would go on, or a worker hang with a lock held. So the signals are blocked in
    the forking thread (a worker starts with them blocked, until ``_init_worker``) and the
    parent's handlers only note them, to be run when the workers are started."""
    if threading.current_thread() is not threading.main_thread():
        yield  # handlers can be set from the main thread only; no Ctrl-C comes here
        return
    noted: list[int] = []
    previous = {s: signal.signal(s, lambda signum, frame: noted.append(signum)) for s in _STOPS}
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, _STOPS)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        for s, handler in previous.items():
            signal.signal(s, handler)
    for signum in noted[:1]:
        handler = previous[signal.Signals(signum)]
        if callable(handler):
            handler(signum, None)  # the command line's handler raises KeyboardInterrupt
        elif handler == signal.SIG_DFL:
            signal.raise_signal(signum)


# What a worker sends back for a frame: its pixels, or only the rows it drew on, with one
# background row, the frame's shape and those rows (a 1080p frame is 8 MB; its drawn rows
# are often a fifth of that).
Sent = tuple[NDArray[np.uint8], NDArray[np.uint8] | None, tuple[int, ...], tuple[int, int] | None]


def _chunk_pixels(indices: Sequence[int]) -> list[Sent]:
    r: FrameRenderer = _WORKER["renderer"]
    r.expect(indices)
    out: list[Sent] = []
    for j in indices:
        pixels, rows = r.pixels(j), r.drawn_rows
        h = pixels.shape[0]
        if rows is None or (rows[0] <= 0 and rows[1] >= h):
            out.append((pixels.copy(), None, pixels.shape, rows))
            continue
        top, bottom = rows
        background = pixels[0] if top > 0 else pixels[h - 1]
        out.append((pixels[top:bottom].copy(), background.copy(), pixels.shape, rows))
    return out


class _Frames:
    """Whole frames again from what the workers send, in one buffer reused frame after
    frame (only the rows drawn on, now and before, are written)."""

    def __init__(self) -> None:
        self.buffer: NDArray[np.uint8] | None = None
        self.background: NDArray[np.uint8] | None = None
        self.rows = (0, 0)

    def whole(self, sent: Sent) -> Picture:
        data, background, shape, rows = sent
        if background is None or rows is None:
            return data, rows
        buffer, known = self.buffer, self.background
        if (
            buffer is None
            or known is None
            or buffer.shape != shape
            or not np.array_equal(background, known)
        ):
            buffer = self.buffer = np.empty(shape, dtype=np.uint8)
            buffer[:] = background
            self.background = background
        else:
            buffer[self.rows[0] : self.rows[1]] = background
        buffer[rows[0] : rows[1]] = data
        self.rows = rows
        return buffer, rows


def _chunk_files(indices: Sequence[int], write: FrameWriter) -> int:
    write_frames(_WORKER["renderer"], indices, write, lambda n: None)
    return len(indices)


def stop(pool: ProcessPoolExecutor) -> None:
    """Stop a pool now (Ctrl-C, SIGTERM, an error): nothing more is started, and the
    workers drawing frames are ended instead of being waited for. A stopped worker
    (SIGSTOP) is continued so that it acts on SIGTERM, and one that has not ended within
    two seconds is killed."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    manager = getattr(pool, "_executor_manager_thread", None)
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive() and process.pid is not None:
            process.terminate()
            with contextlib.suppress(ProcessLookupError):
                os.kill(process.pid, signal.SIGCONT)
    end = time.monotonic() + _END_SECONDS
    for process in processes:
        process.join(max(0.0, end - time.monotonic()))
        if process.is_alive():
            process.kill()
            process.join(_END_SECONDS)
    # The pool's own thread notices and closes its pipes: waited for here, or it races the
    # interpreter's exit, which writes to one of them ("Bad file descriptor" at exit).
    if manager is not None:
        manager.join(_END_SECONDS)


def write_frames(
    r: FrameRenderer, indices: Sequence[int], write: FrameWriter, advance: Callable[[int], None]
) -> None:
    """Write frames in order; each one's finishing step runs on a background thread while
    the next frame is drawn (deflate and file writes let go of the interpreter)."""
    r.expect(indices)
    with ThreadPoolExecutor(1, thread_name_prefix="inbetweener-write") as background:
        pending: deque[Future[None]] = deque()
        try:
            for j in indices:
                finish = write(r, j)
                if finish is None:
                    advance(1)
                    continue
                pending.append(background.submit(finish))
                # Two frames in flight at most: memory stays flat on long sequences.
                while len(pending) > 2 or (pending and pending[0].done()):
                    pending.popleft().result()
                    advance(1)
            while pending:
                pending.popleft().result()
                advance(1)
        finally:
            for fut in pending:
                fut.cancel()


def scene_source(scene: Scene, scene_path: Path | None) -> SceneSource:
    return str(scene_path) if scene_path is not None else scene.document


def chunks(indices: Sequence[int], size: int) -> list[list[int]]:
    items = list(indices)
    return [items[k : k + size] for k in range(0, len(items), size)]


def process_pool(
    source: SceneSource, options: RasterOptions, fps: float | None, workers: int
) -> ProcessPoolExecutor:
    """Worker processes that each load the scene once."""
    # Imported here: one process never needs multiprocessing (20 ms of start-up).
    from concurrent.futures import ProcessPoolExecutor

    pool = ProcessPoolExecutor(
        workers, initializer=_init_worker, initargs=(source, options, fps, os.getpid())
    )
    try:
        with _forking():
            pool.submit(_ready)  # forks the workers (all of them, with the fork start method)
    except BaseException:
        stop(pool)
        raise
    return pool


def pixel_stream(
    scene: Scene,
    source: SceneSource,
    options: RasterOptions,
    indices: Sequence[int],
    *,
    fps: float | None,
    workers: int,
    dask: str | None,
) -> Iterator[NDArray[np.uint8]]:
    """Frames' pixels in order: here, over a process pool, or over a Dask cluster."""
    stream = picture_stream(scene, source, options, indices, fps=fps, workers=workers, dask=dask)
    for pixels, _ in stream:
        yield pixels


def picture_stream(
    scene: Scene,
    source: SceneSource,
    options: RasterOptions,
    indices: Sequence[int],
    *,
    fps: float | None,
    workers: int,
    dask: str | None,
) -> Iterator[Picture]:
    """Frames' pixels in order, each with the rows it drew on (None: any row may differ
    from the background): here, over a process pool, or over a Dask cluster. The pixels are
    a buffer that the next frame is drawn or written into: copy them to keep them."""
    if dask:
        for pixels in _dask_pixels(scene, options, indices, fps=fps, address=dask):
            yield pixels, None
        return
    if workers <= 1 or len(indices) < 4:
        r = FrameRenderer(scene, options, fps=fps)
        r.expect(indices)
        for j in indices:
            yield r.pixels(j), r.drawn_rows
        return
    frames = _Frames()
    with process_pool(source, options, fps, workers) as pool:
        window: deque[Future[list[Sent]]] = deque()
        pending = deque(chunks(indices, 4))
        try:
            # A bounded window of chunks in flight keeps memory flat on long films.
            while pending or window:
                while pending and len(window) < 2 * workers:
                    window.append(pool.submit(_chunk_pixels, pending.popleft()))
                for sent in window.popleft().result():
                    yield frames.whole(sent)
        except BaseException:
            stop(pool)
            raise


def write_files(
    scene: Scene,
    source: SceneSource,
    options: RasterOptions,
    indices: Sequence[int],
    write: FrameWriter,
    advance: Callable[[int], None],
    *,
    fps: float | None,
    workers: int,
    dask: str | None,
) -> None:
    """Write one file per frame (``write(renderer, index)``): here, in a pool, or on Dask."""
    if not indices:
        return
    if dask:
        client = dask_client(dask)
        try:
            futures = [
                client.submit(render_chunk, scene.document, chunk, options, fps, write, pure=False)
                for chunk in chunks(indices, 8)
            ]
            for fut in futures:
                advance(int(fut.result()))
        finally:
            client.close()
        return
    if workers > 1 and len(indices) >= 4:
        with process_pool(source, options, fps, workers) as pool:
            futures = [pool.submit(_chunk_files, c, write) for c in chunks(indices, 8)]
            try:
                for fut in futures:
                    advance(fut.result())
            except BaseException:
                stop(pool)
                raise
        return
    write_frames(FrameRenderer(scene, options, fps=fps), indices, write, advance)


def render_chunk(
    document: dict[str, Any],
    indices: Sequence[int],
    options: RasterOptions,
    fps: float | None,
    write: FrameWriter | None = None,
) -> list[bytes] | int:
    """A chunk of frames on a cluster worker: PNG bytes, or (with ``write``) files written."""
    import hashlib
    import json

    key = hashlib.sha1(json.dumps([document, fps], sort_keys=True).encode()).hexdigest()
    if _WORKER.get("key") != key:
        scene = scene_from_json(document, source="<scene>")
        _WORKER["renderer"] = FrameRenderer(scene, options, fps=fps)
        _WORKER["key"] = key
    if write is not None:
        return _chunk_files(indices, write)
    r: FrameRenderer = _WORKER["renderer"]
    return [encode_png(r.pixels(j), level=options.png_level) for j in indices]


def dask_client(address: str) -> Any:
    try:
        import distributed
    except ImportError:
        raise OptionError(
            "dask: rendering on a cluster needs the optional extra: pip install 'inbetweener[dask]'"
        ) from None
    from .cluster import CONNECT_SECONDS, check_dask_address

    address = check_dask_address(address)
    client_type: Any = distributed.Client
    if address == "local":
        cluster_type: Any = distributed.LocalCluster
        cluster = cluster_type(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
        )
        return client_type(cluster)
    try:
        return client_type(address, timeout=2 * CONNECT_SECONDS)
    except (OSError, TimeoutError) as exc:
        raise OptionError(f"--dask {address}: cannot connect ({exc})") from None


def _dask_pixels(
    scene: Scene,
    options: RasterOptions,
    indices: Sequence[int],
    *,
    fps: float | None,
    address: str,
) -> Iterator[NDArray[np.uint8]]:
    import io

    from PIL import Image

    client = dask_client(address)
    try:
        futures = [
            client.submit(render_chunk, scene.document, chunk, options, fps, pure=False)
            for chunk in chunks(indices, 8)
        ]
        for fut in futures:
            for data in fut.result():
                yield np.asarray(Image.open(io.BytesIO(data)).convert("RGBA"))
    finally:
        client.close()
