"""The output benchmarks of issue 15, one after the other (each can be run alone).

Run:  python benchmarks/bench_render.py [--quick]

- bench_png.py: a 1080p PNG sequence, whole processes, against Synfig (goal 1);
- bench_mp4.py: a 1080p24 MP4, whole processes, against manim (goal 2);
- bench_analog.py: live analog figures against the ALS-2000's rate (goal 3);
- bench_startup.py: start-up of whole processes (goal 4);
- bench_memory.py: the peak memory of a 10,000-frame 1080p film (goal 5).

``--quick`` runs each with fewer repeats and a 1,000-frame film; INBETWEENER_QUICK=1 (the
README test) runs each once on a few frames, to check that the commands still work. Run
them from a virtual environment (``python -m venv V && V/bin/pip install -e .``) to time
what a user's installation does; see benchmarks/RESULTS.md for the figures and the peers' setup.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).parent


def main() -> None:
    if os.environ.get("INBETWEENER_QUICK"):
        runs = [
            ["bench_png.py", "--frames", "6", "--repeat", "1"],
            ["bench_mp4.py", "--frames", "6", "--repeat", "1"],
            ["bench_startup.py", "--repeat", "1"],
            ["bench_memory.py", "--frames", "30", "--size", "320x180"],
        ]
        for name, *args in runs:
            subprocess.run([sys.executable, str(HERE / name), *args], check=True)
        return
    quick = "--quick" in sys.argv[1:]
    runs = [
        ["bench_png.py", "--breakdown", *(["--repeat", "1"] if quick else [])],
        ["bench_mp4.py", *(["--repeat", "1"] if quick else [])],
        ["bench_analog.py"],
        ["bench_startup.py", *(["--repeat", "5"] if quick else [])],
        ["bench_memory.py", *(["--frames", "1000"] if quick else [])],
    ]
    for name, *args in runs:
        subprocess.run([sys.executable, str(HERE / name), *args], check=True)


if __name__ == "__main__":
    main()
