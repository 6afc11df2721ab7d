"""Films stay true to the lossless frames (issue 15): MP4 and WebM decoded with PyAV and
compared with the frames drawn for PNG files, by SSIM and PSNR."""

from __future__ import annotations

from pathlib import Path

import av
import numpy as np
import pytest
from av.video.reformatter import VideoReformatter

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
