"""Killed and interrupted renders: no orphans, no stale temporaries, no mixed frames (issue 13)."""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import psutil
import pytest
from PIL import Image

EXAMPLES = Path(__file__).parent.parent / "examples"


def start(*args: str, cwd: Path) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [sys.executable, "-m", "inbetweener", *args], cwd=cwd,
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
    )  # fmt: skip


def run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "inbetweener", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=300)  # fmt: skip


def wait_for(condition, timeout: float = 60.0) -> None:  # type: ignore[no-untyped-def]
    end = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > end:
            raise AssertionError("timed out waiting")
        time.sleep(0.05)


def workers_of(marker: str) -> list[psutil.Process]:
    """Processes whose command line names ``marker`` (forked workers share the parent's)."""
    found = []
    for p in psutil.process_iter(["cmdline", "pid"]):
        try:
            if marker in " ".join(p.info["cmdline"] or []) and p.pid != os.getpid():
                found.append(p)
        except psutil.Error:
            continue
    return found


@pytest.mark.parametrize("how", [signal.SIGKILL, signal.SIGTERM])
def test_workers_die_with_their_parent(tmp_path: Path, how: signal.Signals) -> None:
    out = tmp_path / f"seq-{how.name}"
    proc = start("render", str(EXAMPLES / "walk.json"), "-o", str(out), "--workers", "2",
                 "--size", "1920x1080", "-q", cwd=tmp_path)  # fmt: skip
    wait_for(lambda: len(list(out.glob("frame_*.png"))) >= 2)
    marker = str(out)
    assert len(workers_of(marker)) >= 3  # the parent and its two workers
    proc.send_signal(how)
    proc.wait(timeout=30)
    wait_for(lambda: not workers_of(marker), timeout=15)
    if how == signal.SIGTERM:  # stopped as by Ctrl-C: a clear word, no traceback
        err = proc.stderr.read().decode() if proc.stderr else ""
        assert "Traceback" not in err
    # What was written is whole; a rerun finishes the sequence and leaves no temporaries.
    done = run("render", str(EXAMPLES / "walk.json"), "-o", str(out), "--size", "1920x1080", "-q",
               "--workers", "2")  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert len(list(out.glob("frame_*.png"))) == 49
    assert not [p for p in out.iterdir() if ".part" in p.name]


def test_a_killed_film_leaves_a_temporary_that_the_rerun_removes(tmp_path: Path) -> None:
    proc = start("render", str(EXAMPLES / "walk.json"), "-o", "walk.mp4", "--size", "1920x1080",
                 "-q", cwd=tmp_path)  # fmt: skip
    # Killed as soon as its temporary exists (waited for; no sleep).
    wait_for(lambda: any(".part" in p.name for p in tmp_path.iterdir()))
    proc.kill()
    proc.wait(timeout=30)
    assert not (tmp_path / "walk.mp4").exists()
    assert [p for p in tmp_path.iterdir() if ".part" in p.name]
    done = run("render", str(EXAMPLES / "walk.json"), "-o", "walk.mp4", "--size", "320x180", "-q",
               cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["walk.mp4"]


def test_temporaries_of_live_processes_are_left_alone(tmp_path: Path) -> None:
    from inbetweener.formats.atomic import _HOST, remove_stale_parts

    live = tmp_path / f".x.mp4.{_HOST}-{os.getpid()}-abc.part.mp4"
    dead_pid = 2**22 + 12345
    dead = tmp_path / f".x.mp4.{_HOST}-{dead_pid}-abc.part.mp4"
    other_host = tmp_path / f".x.mp4.elsewhere-{dead_pid}-abc.part.mp4"
    for p in (live, dead, other_host):
        p.write_bytes(b"x")
    assert remove_stale_parts(tmp_path) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([live.name, other_host.name])


def test_temporaries_of_ended_unreaped_processes_are_removed(tmp_path: Path) -> None:
    """A killed render's worker may stay a zombie for a while (its parent gone, nobody has
    reaped it yet): it writes nothing more, so its temporaries are stale."""
    from inbetweener.formats.atomic import _HOST, remove_stale_parts

    child = os.fork()
    if child == 0:  # pragma: no cover - the child ends at once
        os._exit(0)
    try:
        wait_for(lambda: psutil.Process(child).status() == psutil.STATUS_ZOMBIE)
        part = tmp_path / f".x.png.{_HOST}-{child}-abc.part.png"
        part.write_bytes(b"x")
        assert remove_stale_parts(tmp_path) == 1
        assert not part.exists()
    finally:
        os.waitpid(child, 0)


def render_seq(scene: Path, out: Path, *extra: str) -> subprocess.CompletedProcess[str]:
    return run("render", str(scene), "-o", str(out), "--frames", "1-6", "--size", "320x240", "-q",
               *extra)  # fmt: skip


@pytest.mark.parametrize(
    "kept", [1, 10, 30, -1], ids=["1-byte", "header-cut", "after-header", "last-byte-cut"]
)
def test_resume_redoes_a_frame_cut_anywhere(tmp_path: Path, kept: int) -> None:
    """A frame cut short anywhere, even by its last byte only, is drawn again on resuming
    (the resume reads each frame's two ends, not its pixels); the whole frames are kept."""
    scene = tmp_path / "wave.json"
    scene.write_text((EXAMPLES / "wave.json").read_text())
    out = tmp_path / "seq"
    assert render_seq(scene, out).returncode == 0
    third, fifth = out / "frame_00003.png", out / "frame_00005.png"
    whole = third.read_bytes()
    third.write_bytes(whole[:kept])
    kept_stamp = fifth.stat().st_mtime_ns
    assert render_seq(scene, out).returncode == 0
    with Image.open(third) as again, Image.open(io.BytesIO(whole)) as first:
        np.testing.assert_array_equal(np.asarray(again), np.asarray(first))
    assert fifth.stat().st_mtime_ns == kept_stamp


def test_resume_redoes_broken_frames_and_refuses_another_render(tmp_path: Path) -> None:
    scene = tmp_path / "wave.json"
    scene.write_text((EXAMPLES / "wave.json").read_text())
    out = tmp_path / "seq"
    assert render_seq(scene, out).returncode == 0
    third = out / "frame_00003.png"
    whole = third.read_bytes()
    third.write_bytes(whole[: len(whole) // 2])  # a frame cut short
    assert render_seq(scene, out).returncode == 0
    # The same picture, pixel for pixel. (Not always the same bytes: a frame drawn alone
    # clears fewer rows than one drawn after its neighbour, so its drawn band, deflated
    # apart from the background rows, can start elsewhere.)
    with Image.open(third) as again, Image.open(io.BytesIO(whole)) as first:
        np.testing.assert_array_equal(np.asarray(again), np.asarray(first))
    # Another size: refused, naming what differs; nothing is overwritten.
    before = {p.name: p.read_bytes() for p in out.glob("*.png")}
    bigger = render_seq(scene, out, "--size", "640x480")
    assert bigger.returncode == 2 and "size was [320, 240], now [640, 480]" in bigger.stderr
    # A changed scene: refused too.
    doc = json.loads(scene.read_text())
    doc["canvas"]["background"] = "#000000"
    scene.write_text(json.dumps(doc))
    changed = render_seq(scene, out)
    assert changed.returncode == 2 and "the scene has changed" in changed.stderr
    assert "Traceback" not in changed.stderr
    assert {p.name: p.read_bytes() for p in out.glob("*.png")} == before


# What pip writes as the ``inbetweener`` console script (its wrapper for an entry point).
CONSOLE_SCRIPT = "import sys\nfrom {module} import {name}\nsys.exit({name}())\n"


def _entry_point() -> tuple[str, str]:
    """The module and function the ``inbetweener`` console script runs (pyproject.toml)."""
    import tomllib

    project = tomllib.loads((Path(__file__).parent.parent / "pyproject.toml").read_text())
    module, name = project["project"]["scripts"]["inbetweener"].split(":")
    return module, name


def _catches(pid: int, signum: int) -> bool:
    """Whether process ``pid`` has a handler of its own for ``signum`` (/proc's SigCgt)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    caught = next(line for line in status.splitlines() if line.startswith("SigCgt:"))
    return bool(int(caught.split()[1], 16) & (1 << (signum - 1)))


def test_the_console_script_guards_the_import_of_the_command_line() -> None:
    """The installed ``inbetweener`` command's entry point takes the signals over before it
    imports the command line, as ``python -m inbetweener`` does: importing it imports
    nothing of ours but itself and the package's lazy name table (so a Ctrl-C cannot land
    in our imports unguarded)."""
    module, name = _entry_point()
    probe = (
        f"import sys\nfrom {module} import {name}\n"
        "print(sorted(m for m in sys.modules if m.startswith('inbetweener.')))"
    )
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          timeout=120, check=True)  # fmt: skip
    assert done.stdout.strip() == repr(sorted([module, "inbetweener._lazy"])), done.stdout


@pytest.mark.parametrize("trial", range(3))
def test_a_signal_as_soon_as_the_console_script_catches_it_is_one_line(
    tmp_path: Path, trial: int
) -> None:
    """SIGTERM sent the moment the console script's entry point has taken the signals over
    (while the command line is still being imported, or already rendering): exit 143 and
    one line, never a traceback."""
    module, name = _entry_point()
    script = CONSOLE_SCRIPT.format(module=module, name=name)
    scene = tmp_path / "wave.json"
    scene.write_text((EXAMPLES / "wave.json").read_text())
    proc = subprocess.Popen(
        [sys.executable, "-c", script, "render", str(scene), "-o", str(tmp_path / "w.mp4")],
        cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        wait_for(lambda: _catches(proc.pid, signal.SIGTERM) or proc.poll() is not None)
        assert proc.poll() is None, "the render ended before it was signalled"
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 143, err
    assert [line for line in err.splitlines() if line.strip()] == ["terminated"], err
    assert not (tmp_path / "w.mp4").exists()
