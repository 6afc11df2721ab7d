"""Goal 4 of issue 15: start-up, whole processes.

Run:  python benchmarks/bench_startup.py [--repeat 20] [--against OTHER/src]

``inbetweener --version`` (goal: at most 150 ms) and ``inbetweener render`` of one 1080p
frame of the benchmark shot to a PNG file (goal: at most 250 ms, issue 22), against the floors
measured in the same run: the interpreter starting (``python -c pass``) and importing only the
libraries a render cannot do without (numpy, skia and click; a valid scene is checked without
pydantic since issue 22, see scene/quick_check.py). Best and median of the repeats. Run it
from a virtual environment (``python -m venv V && V/bin/pip install -e .``) to time what a
user's installation does.

``--against OTHER/src`` also times the same one-frame render from another checkout's
``src`` (an older commit: ``git worktree add OTHER COMMIT``), alternating with this one's, so
that a change is measured against its baseline in the same minutes of a noisy machine.

Every process runs with its modules' bytecode cached, as an installed package has it (pip
compiles it): ``PYTHONDONTWRITEBYTECODE`` is dropped and the bytecode goes to a temporary
``PYTHONPYCACHEPREFIX``, written by the warm-up runs. A source tree run with
``PYTHONDONTWRITEBYTECODE=1`` (as on the shared machine) compiles every module of its own
each time; ``--as-is`` keeps the environment as it is, to time that.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

from blobs import scene_doc
from common import ORIGINAL_ENV, Runs, inbetweener_command, load, report, run_process

HERE_SRC = Path(__file__).resolve().parent.parent / "src"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=20)
    parser.add_argument("--against", type=Path, help="another checkout's src folder")
    parser.add_argument(
        "--as-is", action="store_true", help="keep the environment's bytecode settings"
    )
    args = parser.parse_args()
    py = sys.executable
    started = load()
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        scene = tmp / "blobs.json"
        scene.write_text(json.dumps(scene_doc(241)))
        png = tmp / "one.png"
        commands = {
            "python -c pass": [py, "-c", "pass"],
            "import numpy, skia, click": [py, "-c", "import numpy, skia, click"],
            "import inbetweener.scene (numpy, the core, the quick check)": [
                py, "-c", "import inbetweener.scene"],
            "inbetweener --version": [*inbetweener_command(), "--version"],
            "inbetweener render, 1 frame to PNG, -q": [
                *inbetweener_command(), "render", str(scene), "-o", str(png), "--frames",
                "121-121", "-q"],
            "inbetweener render, 1 frame to PNG, progress bar": [
                *inbetweener_command(), "render", str(scene), "-o", str(png), "--frames",
                "121-121"],
        }  # fmt: skip
        base_env = dict(ORIGINAL_ENV)
        if not args.as_is:
            base_env.pop("PYTHONDONTWRITEBYTECODE", None)
            base_env["PYTHONPYCACHEPREFIX"] = str(tmp / "pycache")
        envs = {name: base_env for name in commands}
        if args.against:
            render = commands["inbetweener render, 1 frame to PNG, -q"]
            for label, src in (("this tree", HERE_SRC), ("the other tree", args.against)):
                name = f"render, 1 frame, -q, {label}"
                commands[name] = render
                envs[name] = {**base_env, "PYTHONPATH": str(src.resolve())}
        runs = {name: Runs(name) for name in commands}
        for _ in range(2):  # warm the page cache
            for name, cmd in commands.items():
                run_process(cmd, Runs("warm-up"), env=envs[name])
        for _ in range(args.repeat):
            for name, cmd in commands.items():
                run_process(cmd, runs[name], env=envs[name])
        assert png.stat().st_size > 0
    version = runs["inbetweener --version"]
    one = runs["inbetweener render, 1 frame to PNG, -q"]
    floor = runs["import numpy, skia, click"]
    rows = [
        (name, 1e3 * r.best, f"ms best, {1e3 * r.median:.1f} median, CPU {1e3 * r.best_cpu:.0f}")
        for name, r in runs.items()
    ]
    rows += [
        ("--version: best / goal (150 ms)", version.best / 0.150, "(goal <= 1)"),
        ("render 1 frame: best / goal (250 ms)", one.best / 0.250, "(goal <= 1)"),
        ("render 1 frame / the libraries' import alone", one.best / floor.best, "x"),
    ]
    if args.against:
        ours, other = (runs[f"render, 1 frame, -q, {w}"] for w in ("this tree", "the other tree"))
        rows.append(("render 1 frame: this tree / the other, best", ours.best / other.best, "x"))
    report(
        f"Start-up, whole processes, {args.repeat} runs, "
        f"{'bytecode as the environment has it' if args.as_is else 'bytecode cached'} "
        f"(started at {started}; ended at {load()})",
        rows,
    )


if __name__ == "__main__":
    main()
