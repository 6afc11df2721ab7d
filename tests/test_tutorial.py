"""The tutorial notebook runs, top to bottom, in a real Jupyter kernel, and shows pictures.

docs/tutorial.ipynb is executed by nbclient with an ipykernel kernel in docs/ (where
Jupyter runs it); any error fails the test. Every code cell must then show something, and
what the project's objects show must be their rich displays (SVG pictures, HTML videos,
widgets), never a plain repr such as ``Drawing(7 points, 1 strokes)``. The notebook is
stored without outputs, so that it stays small and its diffs readable.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")
pytest.importorskip("ipywidgets")

DOCS = Path(__file__).parent.parent / "docs"
TUTORIAL = DOCS / "tutorial.ipynb"
WIDGET = "application/vnd.jupyter.widget-view+json"


@pytest.fixture(scope="module")
def executed() -> tuple[Any, float]:
    nb = nbformat.read(TUTORIAL, as_version=4)
    client = nbclient.NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(DOCS)}}
    )
    began = time.perf_counter()
    client.execute()  # raises CellExecutionError on the first cell that fails
    return nb, time.perf_counter() - began


def outputs(nb: Any) -> list[tuple[int, Any]]:
    return [
        (k, out) for k, cell in enumerate(nb.cells) if cell.cell_type == "code"
        for out in cell.outputs
    ]  # fmt: skip


def test_the_stored_notebook_has_no_outputs() -> None:
    nb = nbformat.read(TUTORIAL, as_version=4)
    nbformat.validate(nb)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code and all(not c.outputs and c.execution_count is None for c in code)


def test_every_cell_runs_and_shows_something(executed: tuple[Any, float]) -> None:
    nb, seconds = executed
    for k, cell in enumerate(nb.cells):
        if cell.cell_type == "code":
            assert cell.outputs, f"cell {k} shows nothing:\n{cell.source}"
    for k, out in outputs(nb):
        assert out.output_type != "error", f"cell {k}: {out.get('ename')}"
        assert not (out.output_type == "stream" and out.name == "stderr"), (
            f"cell {k} wrote to stderr: {out.text}"
        )
    assert seconds < 120


def test_the_outputs_are_rich_displays_not_reprs(executed: tuple[Any, float]) -> None:
    nb, _ = executed
    counts = {"image/svg+xml": 0, "text/html": 0, WIDGET: 0}
    for k, out in outputs(nb):
        if out.output_type not in ("execute_result", "display_data"):
            continue
        data = out["data"]
        rich = [m for m in counts if m in data]
        assert rich, f"cell {k} shows only a plain repr: {data.get('text/plain')!r}"
        for m in rich:
            counts[m] += 1
        if "image/svg+xml" in data:
            assert data["image/svg+xml"].lstrip().startswith("<?xml")
            assert "<path " in data["image/svg+xml"]
        if "text/html" in data:
            assert "<video" in data["text/html"] and "base64," in data["text/html"]
    assert counts["image/svg+xml"] >= 10
    assert counts["text/html"] >= 4  # inbetweens and scenes, playing
    assert counts[WIDGET] == 2  # Oba-Q's pots, the head's yaw, pitch and roll
