"""Animated previews: inbetweens and scenes as a short video that plays inline.

The frames are drawn by the project's raster backend (skia) and encoded by its video
backend (PyAV) twice, as WebM (VP9) and MP4 (H.264), both embedded in one ``<video>``: each
browser plays the first it can (VS Code's notebooks have no H.264, old Safaris no VP9). A
typical scene (48 frames, 480×360) weighs 150 to 350 kB in the notebook. A small script
(no internet, nothing but the page's own elements) replaces the video's controls with a
frame slider: play and pause, step frame by frame, key frames ticked on the slider. Where
scripts do not run (an untrusted notebook) the video keeps its own controls. ``media="gif"``
or ``"webp"`` embeds an animated image instead (it plays anywhere, but cannot be scrubbed).
"""

from __future__ import annotations

import base64
import hashlib
import itertools
import json
import tempfile
from collections.abc import Iterable, Iterator, Sequence
from contextlib import ExitStack
from dataclasses import dataclass
from html import escape
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import NDArray

from ..backends.pen import Transform, draw_frame
from ..core.drawing import Drawing
from ..errors import OptionError
from ..frame import Frame, Layer
from ..style import DEFAULT_COLOUR, RGBA, Style, parse_colour
from .pictures import INK_PX, MARK_LIMIT, SIZE, ScreenMarks, fit_box, layers_box

if TYPE_CHECKING:
    from ..scene import Scene

__all__ = ["MAX_FRAMES", "Media", "Preview", "encode", "frames_html", "preview", "scene_html"]

Pixels = NDArray[np.uint8]
Media = Literal["video", "webm", "mp4", "gif", "webp"]
MEDIA: tuple[Media, ...] = ("video", "webm", "mp4", "gif", "webp")
MAX_FRAMES = 600  # a longer animation is previewed by its first frames (a caption says so)
FPS = 12.0  # inbetweens have no frame rate of their own: shown "on twos" of 24 fps
TOLERANCE_PX = 0.3
_ids = itertools.count()


@dataclass(frozen=True)
class Preview:
    """An animation to show in a notebook: its embedded media (mime type, bytes), its size
    in pixels, its frame rate, frame count and key frames, and a caption."""

    media: tuple[tuple[str, bytes], ...]
    width: int
    height: int
    fps: float
    frames: int
    keys: tuple[int, ...] = ()
    caption: str = ""

    @property
    def nbytes(self) -> int:
        """The bytes of media embedded (base64 adds a third in the notebook)."""
        return sum(len(data) for _, data in self.media)

    def _repr_html_(self) -> str:
        return self.html()

    def __repr__(self) -> str:
        kinds = "+".join(mime.split(";")[0].split("/")[1] for mime, _ in self.media)
        return (
            f"Preview({self.frames} frames at {self.fps:g} fps, {self.width}×{self.height}, "
            f"{kinds}, {self.nbytes / 1000:.0f} kB)"
        )

    def html(self) -> str:
        """The preview as one self-contained HTML fragment."""
        digest = hashlib.sha1(b"".join(d for _, d in self.media)).hexdigest()[:10]
        uid = f"inbetweener-{digest}-{next(_ids)}"
        caption = f'<div style="color:#666;margin-top:2px">{escape(self.caption)}</div>'
        style = f"display:block;max-width:100%;height:auto;width:{self.width}px"
        kind = self.media[0][0]
        if kind.startswith("image/"):
            src = _data_uri(kind, self.media[0][1])
            body = f'<img src="{src}" width="{self.width}" height="{self.height}" style="{style}">'
            return f'<div id="{uid}" style="{_BOX}">{body}{caption}</div>'
        sources = "".join(
            f"<source type='{escape(mime, quote=True)}' src=\"{_data_uri(mime, data)}\">"
            for mime, data in self.media
        )
        video = (
            f'<video width="{self.width}" height="{self.height}" style="{style}" autoplay loop '
            f'muted playsinline controls preload="auto">{sources}</video>'
        )
        ticks = "".join(f'<option value="{k}"></option>' for k in self.keys)
        bar = _BAR.format(uid=uid, last=self.frames - 1, ticks=ticks, count=self.frames)
        settings = json.dumps({"fps": self.fps, "frames": self.frames, "keys": list(self.keys)})
        script = f"<script>({_PLAYER})({json.dumps(uid)}, {settings});</script>"
        return f'<div id="{uid}" style="{_BOX}">{video}{bar}{caption}</div>{script}'


_BOX = "display:inline-block;max-width:100%;font:12px/1.4 sans-serif"
_BAR = (
    '<div class="ib-bar" style="display:none;align-items:center;gap:4px;margin-top:4px">'
    '<button type="button" title="play or pause" style="width:2.4em">&#10074;&#10074;</button>'
    '<button type="button" title="previous frame">&lsaquo;</button>'
    '<input type="range" min="0" max="{last}" step="1" value="0" list="{uid}-keys" '
    'style="flex:1;min-width:80px" aria-label="frame">'
    '<datalist id="{uid}-keys">{ticks}</datalist>'
    '<button type="button" title="next frame">&rsaquo;</button>'
    '<span style="min-width:10em;font-variant-numeric:tabular-nums">frame 1 / {count}</span>'
    "</div>"
)
# The frame slider. A frame j is shown from j / fps to (j + 1) / fps: seeking lands in the
# middle of it. While playing, the slider follows the video at every repaint. Some front
# ends run an output's scripts before the output is in the page: the player waits for it.
_PLAYER = """function player(id, o, tries) {
  var root = document.getElementById(id);
  if (!root) {
    if ((tries || 0) < 100) setTimeout(player, 50, id, o, (tries || 0) + 1);
    return;
  }
  var v = root.querySelector("video"), bar = root.querySelector(".ib-bar");
  var b = bar.querySelectorAll("button"), s = bar.querySelector("input");
  var label = bar.querySelector("span"), PLAY = "\\u25b6", PAUSE = "\\u275a\\u275a";
  v.controls = false;
  bar.style.display = "flex";
  function at() { return Math.max(0, Math.min(o.frames - 1, Math.floor(v.currentTime * o.fps))); }
  function show(j) {
    s.value = j;
    label.textContent = "frame " + (j + 1) + " / " + o.frames +
      (o.keys.indexOf(j) >= 0 ? " \\u00b7 key" : "");
  }
  function seek(j) {
    j = (j + o.frames) % o.frames;
    v.pause();
    v.currentTime = (j + 0.5) / o.fps;
    show(j);
  }
  function follow() { show(at()); if (!v.paused) requestAnimationFrame(follow); }
  v.addEventListener("play", function () {
    b[0].textContent = PAUSE;
    requestAnimationFrame(follow);
  });
  v.addEventListener("pause", function () { b[0].textContent = PLAY; });
  b[0].addEventListener("click", function () { if (v.paused) v.play(); else v.pause(); });
  b[1].addEventListener("click", function () { seek(at() - 1); });
  b[2].addEventListener("click", function () { seek(at() + 1); });
  s.addEventListener("input", function () { seek(Number(s.value)); });
  v.addEventListener("seeked", function () { if (v.paused) show(at()); });
  show(0);
  b[0].textContent = v.paused ? PLAY : PAUSE;
  if (!v.paused) requestAnimationFrame(follow);
}"""


def _data_uri(mime: str, data: bytes) -> str:
    return f"data:{mime.split(';')[0]};base64,{base64.b64encode(data).decode('ascii')}"


def _even(size: tuple[int, int]) -> tuple[int, int]:
    return size[0] + size[0] % 2, size[1] + size[1] % 2


def _avc_codec(mp4: bytes) -> str:
    """The RFC 6381 codec string of an H.264 MP4 (its avcC box: profile, flags, level)."""
    at = mp4.find(b"avcC")
    if at < 0 or len(mp4) < at + 8:
        return "avc1"
    profile, flags, level = mp4[at + 5 : at + 8]
    return f"avc1.{profile:02X}{flags:02X}{level:02X}"


def encode(
    pixels: Iterable[Pixels], *, size: tuple[int, int], fps: float, media: Media
) -> tuple[tuple[str, bytes], ...]:
    """Encode RGBA frames of ``size`` as the embedded media (mime type with codecs, bytes)."""
    if media in ("gif", "webp"):
        from ..backends.animated import write_animation

        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / f"preview.{media}"
            write_animation(path, (px.copy() for px in pixels), fps=fps, kind=media)
            return ((f"image/{media}", path.read_bytes()),)
    from ..backends.video import VideoWriter

    kinds = {"video": (".webm", ".mp4"), "webm": (".webm",), "mp4": (".mp4",)}[media]
    with tempfile.TemporaryDirectory() as folder:
        paths = [Path(folder) / f"preview{k}" for k in kinds]
        with ExitStack() as stack:
            writers = [
                stack.enter_context(VideoWriter(p, size=size, fps=fps, suffix=p.suffix))
                for p in paths
            ]
            for px in pixels:
                for w in writers:
                    w.write(px)
        out = []
        for p in paths:
            data = p.read_bytes()
            mime = 'video/webm; codecs="vp9"' if p.suffix == ".webm" else ""
            out.append((mime or f'video/mp4; codecs="{_avc_codec(data)}"', data))
        return tuple(out)


def _check(media: str, fps: float | None, max_frames: int) -> None:
    if media not in MEDIA:
        raise OptionError(f"media: expected one of {', '.join(MEDIA)}, got {media!r}")
    from ..records import check_fps

    check_fps(fps)
    if max_frames < 1:
        raise OptionError(f"max_frames: expected at least 1, got {max_frames}")


def _caption(title: str, shown: int, total: int, fps: float, size: tuple[int, int]) -> str:
    count = f"{total} frames" if shown == total else f"the first {shown} of {total} frames"
    parts = [title] if title else []
    return " · ".join([*parts, f"{count} at {fps:g} fps", f"{size[0]}×{size[1]}"])


def _scene_preview(
    scene: Scene, *, size: tuple[int, int] | None, fps: float | None, media: Media, max_frames: int
) -> Preview:
    from ..backends.raster import RasterCanvas

    rate = scene.rate(fps)
    total = scene.frame_count_at(fps)
    shown = min(total, max_frames)
    box = size or SIZE
    scale = min(1.0, box[0] / scene.width, box[1] / scene.height)
    out = _even((max(2, round(scene.width * scale)), max(2, round(scene.height * scale))))
    canvas = RasterCanvas(
        (scene.width, scene.height), out, background=scene.background, tolerance_px=TOLERANCE_PX
    )
    keys: list[int] = []

    def pixels() -> Iterator[Pixels]:
        for frame in scene.frames(range(shown), fps=fps):
            if frame.is_key:
                keys.append(frame.index)
            yield canvas.render(frame)

    data = encode(pixels(), size=out, fps=rate, media=media)
    title = Path(scene.source).name if scene.source else ""
    return Preview(data, *out, rate, shown, tuple(keys), _caption(title, shown, total, rate, out))


def _drawings_preview(
    drawings: Sequence[Drawing],
    *,
    size: tuple[int, int] | None,
    fps: float | None,
    media: Media,
    max_frames: int,
    marks: bool | None,
    color: str | None,
    background: str,
) -> Preview:
    from ..backends.raster import RasterCanvas, SkiaPen

    rate = float(fps or FPS)
    total = len(drawings)
    shown = min(total, max_frames)
    if shown == 0:
        raise OptionError("preview: there are no frames to show")
    first = drawings[0]
    ink = Style(color=parse_colour(color or DEFAULT_COLOUR))
    ends = [Layer(d, (ink,) * len(d.strokes)) for d in (first, drawings[shown - 1])]
    x0, y0, x1, y1 = layers_box(ends)
    every = np.concatenate([drawings[j].points for j in range(shown)])
    (a0, b0), (a1, b1) = every.min(axis=0), every.max(axis=0)
    box = (min(x0, float(a0)), min(y0, float(b0)), max(x1, float(a1)), max(y1, float(b1)))
    tr, out = fit_box(box, size or SIZE)
    even = _even(out)
    tr = Transform(tr.scale, tr.dx + (even[0] - out[0]) / 2, tr.dy + (even[1] - out[1]) / 2)
    mark = marks if marks is not None else len(first) <= MARK_LIMIT
    style = Style(color=ink.color, width=INK_PX / tr.scale, marks=mark)
    back: RGBA = parse_colour(background)
    canvas = RasterCanvas(even, even, background=back, tolerance_px=TOLERANCE_PX)

    def pixels() -> Iterator[Pixels]:
        for j in range(shown):
            d = drawings[j]
            frame = Frame(j, (Layer(d, (style,) * len(d.strokes)),), is_key=j in (0, total - 1))
            pen = ScreenMarks(SkiaPen(canvas.clear()))
            draw_frame(frame, pen, tolerance=TOLERANCE_PX, transform=tr, min_width=1)
            canvas.surface.flushAndSubmit()
            yield canvas.pixels

    data = encode(pixels(), size=even, fps=rate, media=media)
    keys = tuple(k for k in (0, total - 1) if k < shown)
    return Preview(data, *even, rate, shown, keys, _caption("", shown, total, rate, even))


def preview(
    animation: Any,
    *,
    size: tuple[int, int] | None = None,
    fps: float | None = None,
    media: Media = "video",
    max_frames: int = MAX_FRAMES,
    marks: bool | None = None,
    color: str | None = None,
    background: str = "#ffffff",
) -> Preview:
    """An animated preview of a :class:`~inbetweener.Scene`, the :class:`~inbetweener.Frames`
    of an inbetween, or any list of corresponding drawings.

    ``size`` bounds the picture (default 480×360 pixels; a scene is never enlarged); ``fps``
    is the rate (a scene's own by default, else 12); ``media`` is ``"video"`` (WebM and MP4
    in one player, with a frame slider), one of them alone, or an animated ``"gif"`` or
    ``"webp"``. At most ``max_frames`` frames are shown. Drawings without styles are inked
    ``color`` on ``background``, their read points marked as in :func:`show`.
    """
    _check(media, fps, max_frames)
    if hasattr(animation, "frame_count_at") and hasattr(animation, "frames"):
        return _scene_preview(animation, size=size, fps=fps, media=media, max_frames=max_frames)
    drawings = list(animation) if not isinstance(animation, Sequence) else animation
    if not all(isinstance(d, Drawing) for d in drawings[:1]):
        raise TypeError(
            f"preview: cannot animate a {type(animation).__name__}; give a scene, the frames "
            "of an inbetween or a list of drawings"
        )
    return _drawings_preview(
        drawings,
        size=size,
        fps=fps,
        media=media,
        max_frames=max_frames,
        marks=marks,
        color=color,
        background=background,
    )


# -- the formatters (IPython calls these; see inbetweener.notebook) -----------------------


def frames_html(frames: Sequence[Drawing]) -> str:
    """The frames of an inbetween as an inline video with a frame slider."""
    return preview(frames).html()


def scene_html(scene: Scene) -> str:
    """A scene as an inline video with a frame slider."""
    return preview(scene).html()
