"""Real-world clip art must import: a fixed sample of Debian's openclipart-svg package.

The corpus is not in the repository. Fetch it once and point INBETWEENER_SVG_CORPUS at it::

    apt-get download openclipart-svg
    dpkg-deb -x openclipart-svg_*.deb /path/to/corpus
    INBETWEENER_SVG_CORPUS=/path/to/corpus python3 -m pytest tests/test_svg_corpus.py

INBETWEENER_SVG_CORPUS_SAMPLE sets the sample size (150 by default, every 54th file, to keep
CI within its time; the same files on every machine). benchmarks/svg_corpus.py runs a sample
of 300 or more and prints the shares.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent.parent / "benchmarks"))

from svg_corpus import corpus_files, run

CORPUS = os.environ.get("INBETWEENER_SVG_CORPUS")

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(
        not CORPUS or not Path(CORPUS).is_dir(),
        reason="no SVG corpus: run `apt-get download openclipart-svg && dpkg-deb -x "
        "openclipart-svg_*.deb DIR` and set INBETWEENER_SVG_CORPUS=DIR",
    ),
]


# The sample in parts, so that pytest-xdist's workers share it (each part one process).
PARTS = 3


@pytest.mark.parametrize("part", range(PARTS))
def test_clip_art_imports_without_crashes_or_hangs(part: int) -> None:
    assert CORPUS is not None
    sample = int(os.environ.get("INBETWEENER_SVG_CORPUS_SAMPLE", "150"))
    every = corpus_files(Path(CORPUS), sample)
    assert len(every) >= min(sample, 50), f"only {len(every)} SVG files under {CORPUS}"
    files = every[part::PARTS]
    workers = 1 if os.environ.get("PYTEST_XDIST_WORKER") else os.cpu_count() or 2
    outcomes = run(files, workers=workers, limit=60.0, tolerance=1.0, memory=3000)
    crashes = [f"{o.path}: {o.message}" for o in outcomes if o.status in ("crash", "hang")]
    assert not crashes, "\n".join(crashes)
    imported = sum(o.status == "ok" for o in outcomes) / len(outcomes)
    assert imported >= 0.9, f"only {imported:.0%} imported"
    for o in outcomes:
        if o.status == "refused":  # a clear one-line message naming the file
            assert o.message.startswith(o.path) and "\n" not in o.message, o.message
        else:
            assert o.error <= 1.0 + 1e-9 or o.status != "ok", f"{o.path}: error {o.error}"
