"""The floors of docs/architecture.md, as import-linter's contracts in pyproject.toml.

CI runs ``lint-imports`` on the tree; here the contracts are shown to have teeth: the same
contracts on a copy of the package with one import running up a floor are broken, naming it.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).parent.parent
SRC = ROOT / "src" / "inbetweener"


def lint_imports(src: Path) -> subprocess.CompletedProcess[str]:
    """``lint-imports`` with the project's contracts (pyproject.toml, found in the working
    folder), on the package found in ``src``."""
    env = dict(os.environ, PYTHONPATH=str(src))
    script = "from importlinter.cli import lint_imports_command; lint_imports_command()"
    return subprocess.run(
        [sys.executable, "-c", script, "--no-cache"],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_the_package_keeps_its_floors() -> None:
    done = lint_imports(ROOT / "src")
    assert done.returncode == 0, done.stdout + done.stderr
    assert "0 broken" in done.stdout


def test_an_import_running_up_a_floor_breaks_the_contract(tmp_path: Path) -> None:
    shutil.copytree(SRC, tmp_path / "inbetweener", ignore=shutil.ignore_patterns("__pycache__"))
    similarity = tmp_path / "inbetweener" / "core" / "similarity.py"
    similarity.write_text(similarity.read_text() + "\nfrom ..scene import Scene  # up\n")
    records = tmp_path / "inbetweener" / "records.py"
    records.write_text(records.read_text() + "\nimport numpy  # the records stay numpy-free\n")
    done = lint_imports(tmp_path)
    assert done.returncode == 1, done.stdout + done.stderr
    assert "inbetweener.core.similarity -> inbetweener.scene" in done.stdout
    assert "inbetweener.records -> numpy" in done.stdout
    assert "floors: each imports only from the floors below it BROKEN" in done.stdout
