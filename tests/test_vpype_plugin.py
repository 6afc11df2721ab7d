"""The vpype plugin, run by vpype itself (issue 11)."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from inbetweener.scene import load_scene

EXAMPLES = Path(__file__).parent.parent / "examples"
vpype = pytest.importorskip("vpype")


def run_vpype(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    exe = shutil.which("vpype")
    if exe is None:
        pytest.skip("the vpype command is not installed (pip install 'inbetweener[plotter]')")
    return subprocess.run([exe, *args], cwd=cwd, capture_output=True, text=True, timeout=120)


def test_frames_become_layers_that_vpype_processes_and_writes(tmp_path: Path) -> None:
    done = run_vpype("inbetweener", "--frames", "5-8", str(EXAMPLES / "wave.json"), "linesort",
                     "write", "frames.svg", cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stderr
    doc = vpype.read_multilayer_svg(str(tmp_path / "frames.svg"), quantization=0.1)
    assert sorted(doc.layers) == [5, 6, 7, 8]
    strokes = len(load_scene(EXAMPLES / "wave.json").frame(4).layers[0].drawing.strokes)
    assert all(len(layer) == strokes for layer in doc.layers.values())
    assert doc.page_size == pytest.approx((640, 480), abs=0.01)


def test_a_sheet_of_frames_to_hpgl(tmp_path: Path) -> None:
    done = run_vpype("inbetweener", "--sheet", "--frames", "1-12", str(EXAMPLES / "walk.json"),
                     "linemerge", "linesort", "write", "--device", "hp7475a", "--page-size", "a4",
                     "--center", "sheet.hpgl", cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stderr
    text = (tmp_path / "sheet.hpgl").read_text()
    assert text.startswith("IN;") and text.count("PD") > 100


def test_a_bad_scene_is_one_clear_error(tmp_path: Path) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text('{"version": 2}')
    done = run_vpype("inbetweener", str(bad), "write", "x.svg", cwd=tmp_path)
    assert done.returncode == 2
    assert "bad.json: layers: required field is missing" in done.stderr
    assert "Traceback" not in done.stderr


def test_the_plugins_own_example_runs(tmp_path: Path) -> None:
    """The command in the module's docstring, with a real scene and an SVG out."""
    import inbetweener.vpype_plugin as plugin

    example = next(
        line.split() for line in (plugin.__doc__ or "").splitlines() if "vpype inbetweener" in line
    )
    args = [str(EXAMPLES / "wave.json") if w == "scene.json" else w for w in example[1:]]
    args[-1] = "out.svg"
    done = run_vpype(*args, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "out.svg").stat().st_size > 1000
