"""Films stay true to the lossless frames (issue 15): MP4 and WebM decoded with PyAV and
compared with the frames drawn for PNG files, by SSIM and PSNR."""

from __future__ import annotations

from pathlib import Path

import av
import numpy as np
import pytest
from av.video.reformatter import VideoReformatter
from hypothesis import given, settings
from hypothesis import strategies as st

from image_measures import ssim
from inbetweener.backends.video import VideoWriter
from inbetweener.render import FilmOptions, FrameRenderer, RasterOptions, render
from inbetweener.scene import load_scene

EXAMPLES = Path(__file__).parent.parent / "examples"


def psnr(a: np.ndarray, b: np.ndarray) -> float:
    mse = float(np.mean((a.astype(np.float64) - b.astype(np.float64)) ** 2))
    return float("inf") if mse == 0 else 10 * np.log10(255**2 / mse)


def decode(path: Path) -> list[np.ndarray]:
    with av.open(str(path)) as container:
        return [f.to_ndarray(format="rgb24") for f in container.decode(video=0)]


@pytest.mark.parametrize("suffix", [".mp4", ".webm"])
@pytest.mark.parametrize("name", ["wave", "obaq"])
def test_films_are_close_to_the_lossless_frames(name: str, suffix: str, tmp_path: Path) -> None:
    scene = load_scene(EXAMPLES / f"{name}.json")
    raster = RasterOptions(size=(320, 240))
    out = tmp_path / f"{name}{suffix}"
    render(scene, out, options=FilmOptions(raster))
    frames = decode(out)
    assert len(frames) == scene.frame_count
    r = FrameRenderer(scene, raster)
    for j in range(0, scene.frame_count, max(1, scene.frame_count // 6)):
        lossless = r.pixels(j)[..., :3]
        assert ssim(frames[j], lossless) >= 0.97, j  # thumbnails: small and busy
        assert psnr(frames[j], lossless) >= 28.0, j


def test_a_1080p_film_of_line_art_keeps_an_ssim_above_0_99(tmp_path: Path) -> None:
    scene = load_scene(EXAMPLES / "wave.json")
    raster = RasterOptions(size=(1920, 1080))
    out = tmp_path / "wave.mp4"
    frames = list(range(0, scene.frame_count, 4))
    render(scene, out, options=FilmOptions(raster), frames=frames)
    decoded = decode(out)
    r = FrameRenderer(scene, raster)
    for k, j in enumerate(frames):
        assert ssim(decoded[k], r.pixels(j)[..., :3]) >= 0.99, j


def test_a_small_film_keeps_a_turning_heads_hairlines(tmp_path: Path) -> None:
    """At 640x480 the default quality steps down (backends.video.x264_crf): the head's thin
    guide lines stay (at crf 34 the worst of these frames had an SSIM of 0.962)."""
    scene = load_scene(EXAMPLES / "head_turn.json")
    out = tmp_path / "head.mp4"
    render(scene, out, options=FilmOptions(RasterOptions()))
    decoded = decode(out)
    r = FrameRenderer(scene, RasterOptions())
    for j in range(0, scene.frame_count, 4):
        assert ssim(decoded[j], r.pixels(j)[..., :3]) >= 0.983, j


@pytest.mark.parametrize("name", ["wave", "obaq", "head_turn"])
def test_converting_only_the_drawn_rows_gives_the_whole_pictures_yuv(
    name: str, tmp_path: Path
) -> None:
    # Compared before the encoder: x264's threads do not give the very same bits every time
    # on a loaded machine, whatever its input.
    scene = load_scene(EXAMPLES / f"{name}.json")
    r = FrameRenderer(scene, RasterOptions(size=(320, 240)))
    video = VideoWriter(tmp_path / "x.mp4", size=r.size, fps=scene.fps)
    whole = VideoReformatter()
    try:
        for j in range(0, scene.frame_count, max(1, scene.frame_count // 10)):
            pixels = r.pixels(j)
            assert r.drawn_rows is not None
            ours = video.yuv(pixels, rows=r.drawn_rows)
            theirs = whole.reformat(
                av.VideoFrame.from_ndarray(pixels, format="rgba"), format="yuv420p"
            )
            assert np.array_equal(ours.to_ndarray(), theirs.to_ndarray()), j
    finally:
        video.abandon()


@settings(max_examples=40, deadline=None)
@given(
    size=st.tuples(st.integers(8, 60), st.integers(8, 90)).map(lambda wh: (2 * wh[0], 2 * wh[1])),
    bands=st.lists(st.tuples(st.floats(0, 1), st.floats(0, 1)), min_size=1, max_size=6),
    seed=st.integers(0, 2**16),
    channels=st.sampled_from([3, 4]),
)
def test_any_band_of_rows_converts_to_the_whole_pictures_yuv(
    size: tuple[int, int],
    bands: list[tuple[float, float]],
    seed: int,
    channels: int,
    tmp_path_factory: pytest.TempPathFactory,
) -> None:
    """Bands anywhere (at the top, the bottom, all of the picture, none of it), RGB or RGBA,
    one after another on the same writer (its converted block grows; frames come back from the
    encoder and are drawn on again): each frame is the very YUV of the whole picture."""
    w, h = size
    rng = np.random.default_rng(seed)
    background = np.array([250, 240, 200, 255][:channels], np.uint8)
    fmt = "rgba" if channels == 4 else "rgb24"
    whole = VideoReformatter()
    video = VideoWriter(tmp_path_factory.mktemp("band") / "x.mp4", size=size, fps=12)
    try:
        for a, b in bands:
            top, bottom = sorted((round(a * h), round(b * h)))
            pixels = np.broadcast_to(background, (h, w, channels)).copy()
            drawn = rng.integers(0, 256, (bottom - top, w, channels), dtype=np.uint8)
            pixels[top:bottom] = drawn
            ours = video.yuv(pixels, rows=(top, bottom))
            frame = av.VideoFrame.from_ndarray(pixels, format=fmt)
            theirs = whole.reformat(frame, format="yuv420p").to_ndarray()
            if ours.format.name == "yuv420p":
                assert np.array_equal(ours.to_ndarray(), theirs), (top, bottom)
                video._spare.put(ours)  # as the encoder gives a frame back
            else:  # every row drawn on: the picture goes to the encoder as it is
                assert (top, bottom) == (0, h)
                assert np.array_equal(ours.to_ndarray(), pixels)
    finally:
        video.abandon()


def test_frames_given_back_by_the_encoder_are_drawn_on_afresh(tmp_path: Path) -> None:
    """A lossless film written a band of rows at a time decodes to the very YUV of each
    whole picture: a yuv420p frame the encoder gave back keeps nothing of its last picture
    (the turning head's rows move, grow and shrink from frame to frame)."""
    scene = load_scene(EXAMPLES / "head_turn.json")
    r = FrameRenderer(scene, RasterOptions(size=(320, 240)))
    whole = VideoReformatter()
    expected = []
    out = tmp_path / "lossless.mp4"
    with VideoWriter(out, size=r.size, fps=scene.fps, crf=0) as video:
        for j in range(scene.frame_count):
            pixels = r.pixels(j)
            assert r.drawn_rows is not None
            video.write(pixels, rows=r.drawn_rows)
            frame = av.VideoFrame.from_ndarray(pixels, format="rgba")
            expected.append(whole.reformat(frame, format="yuv420p").to_ndarray())
    assert len(video._marks) < scene.frame_count // 4, "frames were not drawn on again"
    with av.open(str(out)) as container:
        decoded = [f.to_ndarray() for f in container.decode(video=0)]
    assert len(decoded) == len(expected)
    for j, (ours, theirs) in enumerate(zip(decoded, expected, strict=True)):
        assert np.array_equal(ours, theirs), j


class FullDisk:
    def mux(self, packet: object) -> None:
        raise OSError(28, "No space left on device")

    def close(self) -> None:
        return None


def test_an_encoder_error_reaches_the_writer(tmp_path: Path) -> None:
    video = VideoWriter(tmp_path / "x.mp4", size=(64, 48), fps=12)
    real, video.container = video.container, FullDisk()
    with pytest.raises(OSError, match="No space left"):
        for k in range(200):
            video.write(np.full((48, 64, 4), k, np.uint8))
        video.close()
    video.abandon()
    real.close()


def test_an_interrupted_film_stops_its_encoder(tmp_path: Path) -> None:
    with (
        pytest.raises(KeyboardInterrupt),
        VideoWriter(tmp_path / "x.mp4", size=(64, 48), fps=12) as video,
    ):
        for k in range(30):
            video.write(np.full((48, 64, 4), k, np.uint8))
        raise KeyboardInterrupt
    assert not video._thread.is_alive()
