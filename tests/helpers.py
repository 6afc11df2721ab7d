"""Shared test helpers: geometric distances and random drawings (hypothesis strategies)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
from hypothesis import strategies as st
from numpy.typing import NDArray

from inbetweener import Drawing

FloatArray = NDArray[np.float64]


def point_to_polyline(points: FloatArray, poly: FloatArray) -> FloatArray:
    """Distance of each point to the polyline ``poly`` (chunked to keep memory small)."""
    a, b = poly[:-1], poly[1:]
    if len(a) == 0:
        return np.asarray(np.hypot(*(points - poly[0]).T), dtype=np.float64)
    ab = b - a
    l2 = np.einsum("ij,ij->i", ab, ab)
    out = np.empty(len(points))
    for lo in range(0, len(points), 512):
        p = points[lo : lo + 512, None, :]
        u = np.clip(np.einsum("pij,ij->pi", p - a, ab) / np.where(l2 > 0, l2, 1.0), 0.0, 1.0)
        c = a + u[..., None] * ab
        out[lo : lo + 512] = np.sqrt(((p - c) ** 2).sum(axis=2)).min(axis=1)
    return out


def hausdorff(a: FloatArray, b: FloatArray) -> float:
    return float(max(point_to_polyline(a, b).max(), point_to_polyline(b, a).max()))


# Coordinates on a 0.01 grid: points either coincide or stand well apart. (Points a
# subnormal distance apart turn into one point under a translation by round-off, which
# changes the drawing itself; the degenerate catalogue covers coincident points.)
coords = st.integers(min_value=-10_000, max_value=10_000).map(lambda v: v / 100.0)


@st.composite
def drawings(draw: st.DrawFn, *, max_strokes: int = 3, max_points: int = 8) -> Drawing:
    """Random valid drawings: 1-3 strokes of 2-8 points, smooth and corner inner points."""
    rows: list[tuple[float, float, str]] = []
    closed: list[int] = []
    for s in range(draw(st.integers(1, max_strokes))):
        n = draw(st.integers(2, max_points))
        for i in range(n):
            kind = (
                "start"
                if i == 0
                else "end"
                if i == n - 1
                else draw(st.sampled_from(["smooth", "smooth", "smooth", "corner"]))
            )
            rows.append((draw(coords), draw(coords), kind))
        if n >= 3 and draw(st.booleans()):
            closed.append(s)
    return Drawing.from_rows(rows, closed=closed)


def run_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """Run the real command line in a child process and capture what it says."""
    return subprocess.run(
        [sys.executable, "-m", "inbetweener", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=600,
    )


def unprivileged() -> list[str]:
    """The prefix of a command that runs without the power to ignore file permissions.

    CI runs as root, who reads every file and writes into every folder; the tests of
    unreadable files and read-only folders would then show nothing. As root, the command
    runs under ``setpriv`` with CAP_DAC_OVERRIDE and CAP_DAC_READ_SEARCH dropped (still
    root, so it can read the source and the installed packages; the permissions of files
    apply to it as to anyone). Anyone else needs no prefix. Without setpriv the test is
    skipped, and fails in CI (where it must run)."""
    import os
    import shutil

    import pytest

    if os.geteuid() != 0:
        return []
    setpriv = shutil.which("setpriv")
    if setpriv is None:
        why = "setpriv (util-linux) is needed to run without root's file permissions"
        if os.environ.get("CI"):
            pytest.fail(why)
        pytest.skip(why)
    return [setpriv, "--bounding-set=-dac_override,-dac_read_search"]
