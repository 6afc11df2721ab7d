"""Rendering a scene's frames to files: the backend is picked from the output name.

Rendering a frame range is a pure function of the scene and the range, so frames can be
drawn by several processes (``workers``) or on a Dask cluster, and a render farm can call
``inbetweener render SCENE -o OUT --frames A-B`` per chunk. Every file is written under a
temporary name and renamed when complete: an interrupted render never leaves a broken file
under the final name, and a rerun of a sequence skips the frames already there.
"""

from __future__ import annotations

import io
import os
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from .backends.plotter import PlotterSetup
from .formats.atomic import atomic_path, write_text_atomic
from .formats.jsonio import FormatError
from .formats.scene import Scene, load_scene

__all__ = [
    "MAX_SIDE",
    "OutputKind",
    "RenderOptions",
    "output_kind",
    "parse_frame_range",
    "parse_size",
    "render",
]

MAX_SIDE = 8192
FILE_KINDS = {".mp4": "mp4", ".webm": "webm", ".gif": "gif", ".apng": "apng", ".webp": "webp",
              ".png": "png", ".svg": "svg", ".hpgl": "hpgl", ".plt": "hpgl", ".gcode": "gcode",
              ".nc": "gcode"}  # fmt: skip
SEQUENCE_FORMATS = ("png", "svg", "hpgl", "gcode")
OutputKind = str
Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class RenderOptions:
    """How to render: size in pixels, fps, which frames (0-based), parallelism, sheets."""

    size: tuple[int, int] | None = None
    fps: float | None = None
    frames: Sequence[int] | None = None
    workers: int = 1
    dask: str | None = None
    sheet: Literal["contact", "onion"] | None = None
    sequence_format: str = "png"
    tolerance_px: float = 0.2
    plotter: PlotterSetup = field(default_factory=PlotterSetup)
    plotter_svg: bool = False
    plotter_layers: Literal["frame", "pen"] = "frame"
    png_level: int = 1
    crt: bool = False


def parse_size(text: str) -> tuple[int, int]:
    """'1920x1080' -> (1920, 1080), with clear errors for zero or absurd sizes."""
    try:
        w_text, h_text = text.lower().replace("×", "x").split("x")
        w, h = int(w_text), int(h_text)
    except ValueError:
        raise FormatError(f"--size: expected WIDTHxHEIGHT such as 1280x720, got {text!r}") from None
    if w < 1 or h < 1:
        raise FormatError(f"--size: width and height must be at least 1 pixel, got {text}")
    if w > MAX_SIDE or h > MAX_SIDE:
        raise FormatError(f"--size: {text} is too large; each side may be at most {MAX_SIDE}")
    return w, h


def parse_frame_range(text: str, count: int) -> range:
    """'1-120' (1-based, inclusive, as render farms count) -> range(0, 120)."""
    try:
        if "-" in text.strip()[1:]:
            a_text, b_text = text.split("-", 1)
            a, b = int(a_text), int(b_text)
        else:
            a = b = int(text)
    except ValueError:
        raise FormatError(f"--frames: expected A-B such as 1-120, got {text!r}") from None
    if a < 1 or b < a:
        raise FormatError(f"--frames: {text} is an empty range; frames count from 1")
    if a > count:
        raise FormatError(f"--frames: {text} starts past the end; the scene has {count} frames")
    return range(a - 1, min(b, count))


def output_kind(out: Path, options: RenderOptions) -> OutputKind:
    """Which backend an output name asks for."""
    if options.sheet:
        if out.suffix.lower() not in (".png", ".svg"):
            raise FormatError(f"{out}: a sheet is written as .png or .svg")
        return f"sheet-{options.sheet}-{out.suffix.lower()[1:]}"
    if out.is_dir() or str(out).endswith(os.sep) or not out.suffix:
        if options.sequence_format not in SEQUENCE_FORMATS:
            raise FormatError(f"--format: expected one of {', '.join(SEQUENCE_FORMATS)}")
        return f"folder-{options.sequence_format}"
    kind = FILE_KINDS.get(out.suffix.lower())
    if kind is None:
        known = " ".join(sorted(FILE_KINDS))
        raise FormatError(
            f"{out}: unknown output type {out.suffix!r}; expected one of {known}, "
            "or a folder for a sequence"
        )
    if kind == "svg" and options.plotter_svg:
        return "plotter-svg"
    return kind


def _check_writable(out: Path, kind: str) -> None:
    folder = out if kind.startswith("folder") else out.parent
    probe = folder if folder.exists() else folder.parent
    if not kind.startswith("folder") and not folder.is_dir():
        raise FormatError(f"{out}: the folder {folder} does not exist")
    if not os.access(probe if probe.exists() else Path("."), os.W_OK):
        raise FormatError(f"{out}: cannot write in {probe}")


# -- frame pixels ----------------------------------------------------------------------------


class _FrameRenderer:
    """Draws frames of one scene at one size (one per process; reuses its pixel buffer)."""

    def __init__(self, scene: Scene, options: RenderOptions) -> None:
        from .backends.raster import RasterCanvas

        self.scene = scene
        self.options = options
        size = options.size or (scene.width, scene.height)
        background = scene.background
        self.crt: Any = None
        if options.crt:
            from .backends.crt import CRT_BACKGROUND, CrtLook, crt_frame

            background = CRT_BACKGROUND
            self.crt = CrtLook(lambda j: self.canvas.render(crt_frame(self.scene.frame(j))))
        self.canvas = RasterCanvas(
            (scene.width, scene.height),
            size,
            background=background,
            tolerance_px=options.tolerance_px,
        )

    def pixels(self, index: int) -> NDArray[np.uint8]:
        if self.crt is not None:
            px: NDArray[np.uint8] = self.crt.pixels(index)
            return px
        return self.canvas.render(self.scene.frame(index))

    def png(self, index: int) -> bytes:
        return encode_png(self.pixels(index), level=self.options.png_level)

    def svg(self, index: int) -> str:
        from .backends.pen import fit_transform
        from .backends.svg import frame_svg

        size = self.options.size or (self.scene.width, self.scene.height)
        tr = fit_transform((self.scene.width, self.scene.height), size)
        return frame_svg(
            self.scene.frame(index),
            size=size,
            transform=tr,
            background=self.scene.background,
            tolerance=self.options.tolerance_px / tr.scale,
        )


def encode_png(pixels: NDArray[np.uint8], *, level: int = 1) -> bytes:
    """Lossless PNG bytes of an RGBA buffer.

    fpng (where installed) writes a 1080p frame in about 8 ms, four times faster than zlib
    at its fastest level (see the README's benchmarks); Pillow is the fallback, with zlib's
    run-length strategy, which suits flat cartoon colours. The buffer is written as RGBA:
    dropping the alpha channel first would cost a strided copy as long as the encoding.
    """
    try:
        import fpng
    except ImportError:
        fpng = None
    if fpng is not None:
        data: bytes = fpng.from_ndarray(pixels)
        return data
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(pixels, mode="RGBA").save(
        buf, format="PNG", compress_level=level, compress_type=3
    )
    return buf.getvalue()


# One renderer per worker process, set by _init_worker (never used in the main process).
_WORKER: dict[str, _FrameRenderer] = {}
_KEYS: dict[str, str] = {}


def _init_worker(scene_source: str | dict[str, Any], options: RenderOptions) -> None:
    from .formats.scene import scene_from_json

    if isinstance(scene_source, dict):
        scene = scene_from_json(scene_source, source="<scene>")
    else:
        scene = load_scene(scene_source)
    _WORKER["renderer"] = _FrameRenderer(scene, options)


def _chunk_pixels(indices: Sequence[int]) -> list[NDArray[np.uint8]]:
    r = _WORKER["renderer"]
    return [r.pixels(j).copy() for j in indices]


def _chunk_files(indices: Sequence[int], folder: str, fmt: str) -> int:
    r = _WORKER["renderer"]
    for j in indices:
        _write_sequence_frame(r, Path(folder), j, fmt)
    return len(indices)


def render_chunk(
    scene_json: dict[str, Any],
    indices: Sequence[int],
    options: RenderOptions,
    folder: str | None = None,
) -> list[bytes] | int:
    """A chunk of frames, for a cluster: PNG bytes, or (with ``folder``) files written."""
    import hashlib
    import json

    key = hashlib.sha1(json.dumps(scene_json, sort_keys=True).encode()).hexdigest()
    if _KEYS.get("scene") != key:
        _init_worker(scene_json, options)
        _KEYS["scene"] = key
    if folder is not None:
        return _chunk_files(indices, folder, options.sequence_format)
    r = _WORKER["renderer"]
    return [encode_png(r.pixels(j), level=options.png_level) for j in indices]


def sequence_name(index: int, fmt: str) -> str:
    return f"frame_{index + 1:05d}.{fmt}"


def _write_sequence_frame(r: _FrameRenderer, folder: Path, index: int, fmt: str) -> None:
    target = folder / sequence_name(index, fmt)
    if fmt == "png":
        data = r.png(index)
        with atomic_path(target) as tmp:
            tmp.write_bytes(data)
    elif fmt == "svg":
        write_text_atomic(target, r.svg(index))
    else:
        from .backends.plotter import gcode, hpgl

        make = hpgl if fmt == "hpgl" else gcode
        frame = r.scene.frame(index)
        write_text_atomic(
            target, make([frame], canvas=(r.scene.width, r.scene.height), setup=r.options.plotter)
        )


# -- orchestration ---------------------------------------------------------------------------


def _chunks(indices: Sequence[int], size: int) -> list[list[int]]:
    items = list(indices)
    return [items[k : k + size] for k in range(0, len(items), size)]


def _pixels_in_order(
    scene: Scene, scene_path: Path | None, options: RenderOptions, indices: Sequence[int]
) -> Iterator[NDArray[np.uint8]]:
    """Frames' pixels in order: here, over a process pool, or over a Dask cluster."""
    if options.dask:
        yield from _dask_pixels(scene, options, indices)
        return
    if options.workers <= 1 or len(indices) < 4:
        r = _FrameRenderer(scene, options)
        for j in indices:
            yield r.pixels(j)
        return
    with _process_pool(scene, scene_path, options) as pool:
        window: deque[Future[list[NDArray[np.uint8]]]] = deque()
        pending = deque(_chunks(indices, 4))
        # A bounded window of chunks in flight keeps memory flat on long films.
        while pending or window:
            while pending and len(window) < 2 * options.workers:
                window.append(pool.submit(_chunk_pixels, pending.popleft()))
            yield from window.popleft().result()


def _process_pool(
    scene: Scene, scene_path: Path | None, options: RenderOptions
) -> ProcessPoolExecutor:
    """Worker processes that each load the scene once (from its file when there is one)."""
    source: str | dict[str, Any] = (
        str(scene_path) if scene_path is not None else scene.model.model_dump(mode="json")
    )
    return ProcessPoolExecutor(
        options.workers, initializer=_init_worker, initargs=(source, options)
    )


def _dask_client(address: str) -> Any:
    try:
        import distributed
    except ImportError:
        raise FormatError(
            "--dask needs the optional extra: pip install 'inbetweener[dask]'"
        ) from None
    client_type: Any = distributed.Client
    if address == "local":
        cluster_type: Any = distributed.LocalCluster
        cluster = cluster_type(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
        )
        return client_type(cluster)
    return client_type(address)


def _dask_pixels(
    scene: Scene, options: RenderOptions, indices: Sequence[int]
) -> Iterator[NDArray[np.uint8]]:
    from PIL import Image

    client = _dask_client(options.dask or "local")
    try:
        doc = scene.model.model_dump(mode="json")
        futures = [
            client.submit(render_chunk, doc, chunk, options, pure=False)
            for chunk in _chunks(indices, 8)
        ]
        for fut in futures:
            for data in fut.result():
                yield np.asarray(Image.open(io.BytesIO(data)).convert("RGBA"))
    finally:
        client.close()


def render(
    scene: Scene,
    out: Path,
    *,
    options: RenderOptions,
    scene_path: Path | None = None,
    progress: Progress | None = None,
) -> dict[str, Any]:
    """Render ``scene`` to ``out``; returns a summary (kind, frames written, skipped)."""
    kind = output_kind(out, options)
    _check_writable(out, kind)
    indices = list(options.frames if options.frames is not None else range(scene.frame_count))
    if not indices:
        raise FormatError("--frames: the range holds no frame")
    fps = options.fps or scene.fps
    size = options.size or (scene.width, scene.height)
    total = len(indices)
    tick = progress or (lambda done, total: None)
    done = 0

    def advance(n: int = 1) -> None:
        nonlocal done
        done += n
        tick(done, total)

    summary: dict[str, Any] = {"kind": kind, "output": str(out), "frames": total, "skipped": 0}
    if kind.startswith("folder-"):
        fmt = kind.split("-", 1)[1]
        out.mkdir(parents=True, exist_ok=True)
        todo = [j for j in indices if not (out / sequence_name(j, fmt)).exists()]
        summary["skipped"] = total - len(todo)
        advance(total - len(todo))
        _render_sequence(scene, scene_path, options, out, fmt, todo, advance)
        return summary
    if kind.startswith("sheet-"):
        _render_sheet(scene, out, kind, options, indices)
        advance(total)
        return summary
    if kind in ("png", "svg") and total != 1:
        raise FormatError(
            f"{out}: a .{kind} file holds one frame and {total} are selected; pick "
            "one with --frames N, or give a folder for a sequence"
        )
    if kind in ("hpgl", "gcode", "plotter-svg"):
        from .backends.plotter import gcode, hpgl, plotter_svg

        frames = list(scene.frames(indices))
        canvas = (scene.width, scene.height)
        if kind == "plotter-svg":
            text = plotter_svg(
                frames, canvas=canvas, setup=options.plotter, layers=options.plotter_layers
            )
        else:
            writer = hpgl if kind == "hpgl" else gcode
            text = writer(frames, canvas=canvas, setup=options.plotter)
        write_text_atomic(out, text)
        advance(total)
        return summary
    renderer = _FrameRenderer(scene, options)
    if kind == "png":
        with atomic_path(out) as tmp:
            tmp.write_bytes(renderer.png(indices[0]))
        advance()
        return summary
    if kind == "svg":
        write_text_atomic(out, renderer.svg(indices[0]))
        advance()
        return summary
    pixels = _pixels_in_order(scene, scene_path, options, indices)
    with atomic_path(out) as tmp:
        if kind in ("mp4", "webm"):
            from .backends.video import VideoWriter

            with VideoWriter(tmp, size=size, fps=fps, suffix=f".{kind}") as video:
                for px in pixels:
                    video.write(px)
                    advance()
        else:
            from .backends.animated import write_animation

            def counted() -> Iterator[NDArray[np.uint8]]:
                for px in pixels:
                    yield px.copy()
                    advance()

            write_animation(tmp, counted(), fps=fps, kind=kind)
    return summary


def _render_sequence(
    scene: Scene,
    scene_path: Path | None,
    options: RenderOptions,
    out: Path,
    fmt: str,
    todo: list[int],
    advance: Callable[[int], None],
) -> None:
    if not todo:
        return
    if options.dask:
        client = _dask_client(options.dask)
        try:
            doc = scene.model.model_dump(mode="json")
            futures = [
                client.submit(render_chunk, doc, chunk, options, str(out.resolve()), pure=False)
                for chunk in _chunks(todo, 8)
            ]
            for fut in futures:
                advance(int(fut.result()))
        finally:
            client.close()
        return
    if options.workers > 1 and len(todo) >= 4:
        with _process_pool(scene, scene_path, options) as pool:
            futures = [pool.submit(_chunk_files, c, str(out), fmt) for c in _chunks(todo, 4)]
            for fut in futures:
                advance(fut.result())
        return
    r = _FrameRenderer(scene, options)
    for j in todo:
        _write_sequence_frame(r, out, j, fmt)
        advance(1)


def _render_sheet(
    scene: Scene, out: Path, kind: str, options: RenderOptions, indices: list[int]
) -> None:
    from .backends import sheets

    _, which, ext = kind.split("-")
    frames = list(scene.frames(indices))
    scene_size = (float(scene.width), float(scene.height))
    if which == "contact":
        layout = sheets.contact_layout(len(frames), scene_size)
        border = replace(sheets.LABEL_STYLE, width=1.0, color=(0.75, 0.75, 0.78, 1.0))
        size = layout.size
    else:
        size = options.size or (scene.width, scene.height)
    if ext == "png":
        import skia

        from .backends.pen import fit_transform
        from .backends.raster import SkiaPen, _colour

        pixels = np.zeros((size[1], size[0], 4), dtype=np.uint8)
        surface = skia.Surface(pixels)
        canvas = surface.getCanvas()
        canvas.clear(_colour(scene.background))
        if which == "contact":
            sheets.draw_contact_sheet(
                frames, SkiaPen(canvas), layout, scene_size=scene_size, border=border
            )
        else:
            tr = fit_transform(scene_size, size)
            sheets.draw_onion_skin(
                scene,
                indices,
                lambda a: SkiaPen(canvas, width_scale=tr.scale, alpha=a),
                transform=tr,
                tolerance=options.tolerance_px / tr.scale,
            )
        surface.flushAndSubmit()
        with atomic_path(out) as tmp:
            tmp.write_bytes(encode_png(pixels, level=6))
        return
    from .backends.pen import fit_transform
    from .backends.svg import SvgPen, svg_document

    elements: list[str] = []
    if which == "contact":
        pen = SvgPen()
        sheets.draw_contact_sheet(frames, pen, layout, scene_size=scene_size, border=border)
        elements = pen.elements
    else:
        tr = fit_transform(scene_size, size)

        def make_pen(alpha: float) -> SvgPen:
            p = SvgPen(width_scale=tr.scale, opacity=alpha)
            pens.append(p)
            return p

        pens: list[SvgPen] = []
        sheets.draw_onion_skin(
            scene, indices, make_pen, transform=tr, tolerance=options.tolerance_px / tr.scale
        )
        elements = [e for p in pens for e in p.elements]
    write_text_atomic(
        out,
        svg_document(
            size[0], size[1], elements, background=scene.background, title=f"{which} sheet"
        ),
    )
