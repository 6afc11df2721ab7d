"""The bundled examples rendered as a user renders them, whole processes, against a baseline.

Run:  python benchmarks/bench_examples.py [--rounds 5] [--against OTHER/src] [NAME ...]

For each example (default: walk, wave, glide, obaq, rabbit_car) and each output (a PNG
sequence folder, an MP4 film) the whole ``inbetweener render EXAMPLE -o OUT -q`` process, at
the scene's own size and rate, start-up included; then the same command again into the
sequence folder it has just filled (a rerun: every frame is already there, so it only checks
them). ``--against OTHER/src`` (``git worktree add OTHER COMMIT``) runs another checkout's
tree in the same rounds, the two alternating, and gives this tree's time over the other's.
Best and median of the rounds, wall and CPU (the machine is shared: the best is the figure
least disturbed by other work, the ratio in the same round the one to read).
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import tempfile
from pathlib import Path

from common import (
    QUICK,
    Runs,
    bytecode_env,
    inbetweener_command,
    load,
    report,
    run_process,
    warm_up,
)

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
HERE_SRC = Path(__file__).resolve().parent.parent / "src"
DEFAULT = ["walk", "wave", "glide", "obaq", "rabbit_car"]
RERUN = "rerun into the full sequence"  # into the folder the PNG sequence has just filled
OUTPUTS = {"PNG sequence": "seq", "MP4": "film.mp4", RERUN: "seq"}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", default=DEFAULT, help="examples (file stems)")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--against", type=Path, help="another checkout's src folder")
    args = parser.parse_args()
    if QUICK:  # the README test: that the command works, one small example once
        args.names, args.rounds = ["wave"], 1
    started = load()
    trees = {"this tree": HERE_SRC, **({"the other tree": args.against} if args.against else {})}
    rows: list[tuple[str, float, str]] = []
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        envs = {label: bytecode_env(tmp, src) for label, src in trees.items()}
        for name in args.names:
            scene = EXAMPLES / f"{name}.json"
            for env in envs.values():
                warm_up(scene, env, tmp)
            runs = {(label, kind): Runs(f"{label} {kind}") for label in trees for kind in OUTPUTS}
            for _ in range(args.rounds):
                for label, env in envs.items():
                    for kind, target in OUTPUTS.items():
                        out = tmp / label.replace(" ", "_") / target
                        if kind != RERUN and out.is_dir():
                            shutil.rmtree(out)
                        elif kind != RERUN:
                            out.unlink(missing_ok=True)
                        out.parent.mkdir(parents=True, exist_ok=True)
                        cmd = [*inbetweener_command(), "render", str(scene), "-o", str(out), "-q"]
                        run_process(cmd, runs[label, kind], env=env)
            for kind in OUTPUTS:
                ours = runs["this tree", kind]
                tail = f"s (median {ours.median:.2f}); CPU {ours.best_cpu:.2f} s"
                if args.against:
                    other = runs["the other tree", kind]
                    pairs = [a / b for a, b in zip(ours.wall, other.wall, strict=True)]
                    tail += (
                        f"; the other tree {other.best:.2f} s (median {other.median:.2f}), CPU "
                        f"{other.best_cpu:.2f} s: this tree {ours.best / other.best:.2f}x best, "
                        f"{statistics.median(pairs):.2f}x median of the rounds"
                    )
                rows.append((f"{name}: {kind}", ours.best, tail))
    report(
        f"Bundled examples rendered, whole processes, {args.rounds} rounds (started at "
        f"{started}; ended at {load()})",
        rows,
    )


if __name__ == "__main__":
    main()
