"""Makes the README's picture of the tutorial notebook (run: python docs/make_notebook_picture.py).

The tutorial is executed with a real kernel, rendered to HTML by nbconvert and photographed
in headless Chromium: docs/images/notebook.png shows Oba-Q's sliders and a scene playing
inline with its frame slider, as a reader of the notebook sees them. Before the picture is
taken, one cell that is not in the tutorial turns three of Oba-Q's sliders, in the kernel,
so the figure shown is the one the sliders really redrew; each video is paused on one frame.

Needs, besides the test extras: ``pip install nbconvert playwright``, Debian's chromium
(``apt-get install chromium``) and npm, which fetches the two scripts that nbconvert's page
would load from a CDN (the widgets' HTML manager and require.js): the page loads nothing
from the internet.
"""

from __future__ import annotations

import subprocess
import tarfile
import tempfile
from pathlib import Path
from typing import Any

import nbformat
from nbclient import NotebookClient
from nbconvert import HTMLExporter
from playwright.sync_api import sync_playwright

ROOT = Path(__file__).parent.parent
DOCS = ROOT / "docs"
OUT = DOCS / "images" / "notebook.png"
CHROMIUM = "/usr/bin/chromium"
PACKAGES = {"html-manager": "@jupyter-widgets/html-manager@1", "requirejs": "requirejs@2"}
TURN_SLIDERS = """\
_panel = _
for _slider, _value in zip(_panel.children[1].children[1:5], (0, 1.0, 0.5, -1.0), strict=True):
    _slider.value = _value
"""
FRAME_AT = 0.5  # each video is paused this far through its frames


def execute() -> Any:
    """The tutorial, executed in docs/ (as Jupyter runs it), Oba-Q's sliders turned."""
    nb = nbformat.read(DOCS / "tutorial.ipynb", as_version=4)
    at = next(
        k for k, c in enumerate(nb.cells) if c.cell_type == "code" and "interact()" in c.source
    )
    nb.cells.insert(at + 1, nbformat.v4.new_code_cell(TURN_SLIDERS))
    NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(DOCS)}}
    ).execute()
    del nb.cells[at + 1]
    for cell in nb.cells[at + 1 :]:  # numbered as if the extra cell had not run
        if cell.cell_type == "code" and cell.execution_count:
            cell.execution_count -= 1
            for output in cell.outputs:
                if "execution_count" in output:
                    output.execution_count -= 1
    return nb


def scripts(folder: Path) -> dict[str, Path]:
    """The widgets' HTML manager and require.js, from the npm registry, unpacked here."""
    found = {}
    for name, spec in PACKAGES.items():
        done = subprocess.run(
            ["npm", "pack", spec, "--silent"], cwd=folder, check=True, capture_output=True,
            text=True,
        )  # fmt: skip
        archive = folder / done.stdout.strip().splitlines()[-1]
        with tarfile.open(archive) as tar:
            tar.extractall(folder / name, filter="data")
        found[name] = folder / name / "package"
    return {
        "embed": found["html-manager"] / "dist" / "embed-amd.js",
        "require": found["requirejs"] / "require.js",
    }


def page(nb: Any, folder: Path) -> Path:
    js = scripts(folder)
    exporter = HTMLExporter(template_name="lab")
    exporter.widget_renderer_url = js["embed"].as_uri()
    exporter.require_js_url = js["require"].as_uri()
    body, _ = exporter.from_notebook_node(nb)
    html = folder / "tutorial.html"
    html.write_text(body, encoding="utf-8")
    return html


PAUSE_VIDEOS = """(at) => {
  for (const input of document.querySelectorAll(".ib-bar input")) {
    input.value = Math.round(at * Number(input.max));
    input.dispatchEvent(new Event("input"));
  }
}"""
# The region photographed: from the paragraph before Oba-Q's sliders to the end of the
# scene that follows them.
REGION = """() => {
  const cells = [...document.querySelectorAll(".jp-Cell")];
  const first = cells.findIndex((c) => c.innerText.includes("obaq.interact()"));
  const last = cells.findIndex((c) => c.innerText.includes("examples/obaq.json"));
  const top = cells[first - 1].getBoundingClientRect().top + window.scrollY;
  const bottom = cells[last].getBoundingClientRect().bottom + window.scrollY;
  return {x: 0, y: top - 8, width: document.body.clientWidth, height: bottom - top + 16};
}"""
WIDGET_FONT = ".jupyter-widgets, .widget-html-content { font-family: system-ui, sans-serif; }"


def photograph(html: Path) -> None:
    with sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=CHROMIUM,
            headless=True,
            args=["--no-sandbox", "--disable-gpu", "--disable-background-networking",
                  "--no-first-run"],
        )  # fmt: skip
        tab = browser.new_page(viewport={"width": 1000, "height": 900})
        tab.goto(html.as_uri())
        tab.wait_for_selector(".widget-slider", timeout=20_000)
        tab.add_style_tag(content=WIDGET_FONT)
        tab.evaluate(PAUSE_VIDEOS, FRAME_AT)
        tab.wait_for_timeout(1500)
        OUT.parent.mkdir(parents=True, exist_ok=True)
        tab.screenshot(path=str(OUT), clip=tab.evaluate(REGION), full_page=True)
        browser.close()


def main() -> None:
    nb = execute()
    with tempfile.TemporaryDirectory() as folder:
        photograph(page(nb, Path(folder)))
    print(OUT)


if __name__ == "__main__":
    main()
