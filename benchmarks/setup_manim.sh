#!/usr/bin/env bash
# The peer of benchmarks/bench_mp4.py: manim (Cairo renderer) in a virtual environment of
# its own, never in the project's dependencies. Debian packages first (as root):
#   apt-get update && apt-get install -y libcairo2-dev libpango1.0-dev pkg-config ffmpeg
# then:  bash benchmarks/setup_manim.sh [VENV]   (default: benchmarks/.manim-venv)
# bench_mp4.py finds manim in $MANIM_VENV or benchmarks/.manim-venv, and says so if absent.
set -euo pipefail
venv="${1:-$(dirname "$0")/.manim-venv}"
python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet "manim>=0.19"
"$venv/bin/manim" --version
