"""The README cannot drift from the code: every command and snippet it shows is run here.

Shell commands run in a temporary folder holding a copy of the examples, with a short frame
range where the command takes one (the real thing, just shorter). The install commands are
the ones ``.ci/run`` runs (the test command) or that ``.ci/wheel-check`` runs for the wheel;
the benchmarks run in their quick mode. Python snippets run one after the other in a fresh
interpreter, as a reader would paste them.
"""

from __future__ import annotations

import os
import re
import shlex
import shutil
import socket
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parent.parent
README = ROOT / "README.md"
FENCE = re.compile(r"^```(\w+)\n(.*?)^```", re.S | re.M)
INSTALL = "python3 -m pip install . && inbetweener demo"
TEST = 'python3 -m pip install -c requirements/test.txt -e ".[test]" && python3 -m pytest -n auto'


def blocks(lang: str) -> list[str]:
    return [body for kind, body in FENCE.findall(README.read_text()) if kind == lang]


def shell_blocks() -> list[list[str]]:
    """The commands of each ``sh`` block, in order (a block's commands build on each other)."""
    out = []
    for body in blocks("sh"):
        lines = [line.strip() for line in body.replace("\\\n", " ").splitlines()]
        out.append([line for line in lines if line and not line.startswith("#")])
    return out


def shell_commands() -> list[str]:
    return [c for block in shell_blocks() for c in block]


def test_the_two_setup_commands_are_the_ones_ci_runs() -> None:
    commands = shell_commands()
    assert commands[:2] == [INSTALL, TEST]
    ci = (ROOT / ".ci" / "run").read_text()
    assert 'python3 -m pip install -c requirements/test.txt -e ".[test]"' in ci
    assert "python3 -m pytest -n auto" in ci
    assert (
        'inbetweener" demo' in (ROOT / ".ci" / "wheel-check").read_text().replace('"$@"', "")
        or "run demo" in (ROOT / ".ci" / "wheel-check").read_text()
    )


def _prepare(tmp: Path) -> dict[str, str]:
    shutil.copytree(ROOT / "examples", tmp / "examples")
    (tmp / "benchmarks").symlink_to(ROOT / "benchmarks")
    env = dict(os.environ, INBETWEENER_QUICK="1")
    return env


def _shorten(words: list[str], tmp: Path) -> list[str]:
    """The same command on less work: a few frames, outputs inside ``tmp``."""
    out = []
    for w in words:
        if w.startswith("/"):  # an absolute output (a render farm's folder): put it here
            w = str(tmp / w.lstrip("/"))
            Path(w).parent.mkdir(parents=True, exist_ok=True)
        out.append(w)
    if out[:2] == ["inbetweener", "render"] and "--frames" not in out and "--sheet" not in out:
        out += ["--frames", "1-3"]
    if out[0] == "inbetweener":
        out = [sys.executable, "-m", "inbetweener", *out[1:]]
    elif out[0] in ("python", "python3"):
        out[0] = sys.executable
    return out


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _serves(words: list[str], cwd: Path, env: dict[str, str]) -> None:
    """A server command (the studio): it must come up and print its address; then stop it.
    A port the README names is replaced by a free one (another program may hold it)."""
    if "--port" in words:
        words = list(words)
        words[words.index("--port") + 1] = str(_free_port())
    proc = subprocess.Popen(words, cwd=cwd, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)  # fmt: skip
    try:
        assert proc.stdout is not None
        for _ in range(50):
            line = proc.stdout.readline()
            if "http://127.0.0.1:" in line:
                return
            assert line or proc.poll() is None, "the studio stopped before printing its address"
        raise AssertionError("the studio printed no address")
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def runnable_blocks() -> list[list[str]]:
    """The blocks to run, without the setup commands; a block of benchmarks (each stands
    alone) is split into one block per benchmark, so that pytest-xdist's workers share them."""
    out = []
    for block in shell_blocks():
        block = [c for c in block if c not in (INSTALL, TEST)]
        if block and all(c.startswith("python benchmarks/") for c in block):
            out += [[c] for c in block]
        elif block:
            out.append(block)
    return out


@pytest.mark.parametrize("block", runnable_blocks(), ids=lambda b: b[0][:60])
def test_every_shell_command_in_the_readme_runs(block: list[str], tmp_path: Path) -> None:
    env = _prepare(tmp_path)
    for command in block:
        _run(command, tmp_path, env)


def _run(command: str, tmp_path: Path, env: dict[str, str]) -> None:
    for part in command.split("&&"):
        words = shlex.split(part.split(" #")[0])
        if words[:2] == ["inbetweener", "studio"]:
            _serves(_shorten(words, tmp_path), tmp_path, env)
            continue
        done = subprocess.run(
            _shorten(words, tmp_path), cwd=tmp_path, env=env, capture_output=True, text=True,
            timeout=600,
        )  # fmt: skip
        assert done.returncode == 0, f"{command}\n{done.stdout}\n{done.stderr}"
        assert "Traceback" not in done.stderr
        _check_made(words, done.stdout, tmp_path)


def _outputs(words: list[str]) -> list[str]:
    """The files or folders a command names as its output: after ``-o`` (``align`` names
    two), or vpype's ``write``."""
    if "-o" in words:
        at = words.index("-o") + 1
        names = [words[at]]
        if words[1] == "align":
            names.append(words[at + 1])
        return names
    if words[0] == "vpype" and "write" in words:
        return [next(w for w in words[words.index("write") + 1 :] if not w.startswith("-")
                     and w not in ("hp7475a", "a4"))]  # fmt: skip
    return []


def _check_made(words: list[str], stdout: str, tmp: Path) -> None:
    """What a command makes is what the README says it makes, not just an exit code of 0:
    each output opens as its type and holds something; a command printing data prints it."""
    import json
    import zipfile
    from xml.etree import ElementTree

    import av
    from PIL import Image

    for name in _outputs(words):
        path = tmp / name.lstrip("/") if name.startswith("/") else tmp / name
        where = f"{' '.join(words)}: {name}"
        if name.endswith("/"):
            files = sorted(path.iterdir())
            assert files, f"{where} is empty"
            for f in files:
                if f.suffix == ".png":
                    with Image.open(f) as im:
                        assert im.format == "PNG", where
            continue
        suffix = path.suffix
        if suffix in (".png", ".gif", ".webp", ".apng"):
            with Image.open(path) as im:
                assert im.format in ("PNG", "GIF", "WEBP"), where
                assert im.size[0] > 0 and im.size[1] > 0, where
        elif suffix in (".mp4", ".webm"):
            with av.open(str(path)) as film:
                frames = sum(1 for _ in film.decode(video=0))
            assert frames >= 1, where
        elif suffix == ".lottie":
            with zipfile.ZipFile(path) as z:
                assert "manifest.json" in z.namelist(), where
        elif suffix == ".json":
            doc = json.loads(path.read_text())
            if words[1] == "import":
                assert doc["format"] == "inbetweener/scene" and doc["drawings"], where
            elif "lottie" in words:
                assert doc["layers"] and doc["op"] > doc["ip"], where
            elif words[1] == "align":
                assert len(doc["points"]) >= 2, where
            else:
                assert doc, where
        elif suffix == ".svg":
            root = ElementTree.parse(path).getroot()
            assert root.tag.endswith("svg") and len(root) > 0, where
        elif suffix in (".hpgl", ".gcode"):
            text = path.read_text()
            assert ("PD" in text) if suffix == ".hpgl" else ("G1" in text), where
        else:
            raise AssertionError(f"{where}: no check for this kind of output")
    if words[1:2] == ["smooth"]:
        strokes = json.loads(stdout)["strokes"]
        assert strokes and all(len(s) >= 2 for s in strokes), stdout[:200]
    if words[1:2] == ["check"]:
        assert "frames" in stdout, stdout[:200]


def test_the_python_snippets_in_the_readme_run(tmp_path: Path) -> None:
    snippets = blocks("python")
    assert snippets, "the README shows no Python"
    _prepare(tmp_path)
    program = "\n\n".join(snippets)
    done = subprocess.run(
        [sys.executable, "-c", program], cwd=tmp_path, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr


def test_the_demo_part_of_the_first_command_runs(tmp_path: Path) -> None:
    done = subprocess.run(
        [sys.executable, "-m", "inbetweener", "demo", "-q"], cwd=tmp_path, capture_output=True,
        text=True, timeout=600,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    # What the README says it makes: a film and a GIF of the bundled scene, every frame.
    _check_made(["inbetweener", "render", "-o", "demo.mp4"], "", tmp_path)
    _check_made(["inbetweener", "render", "-o", "demo.gif"], "", tmp_path)
    import av

    with av.open(str(tmp_path / "demo.mp4")) as film:
        frames = sum(1 for _ in film.decode(video=0))
    assert frames > 24, frames


def test_every_picture_and_link_in_the_readme_exists() -> None:
    text = README.read_text()
    targets = re.findall(r"\]\(([^)#\s]+)\)", text)
    assert targets
    local = [t for t in targets if not t.startswith(("http://", "https://"))]
    missing = [t for t in local if not (ROOT / t).exists()]
    assert missing == []
