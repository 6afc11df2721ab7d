"""The studio's JavaScript is type-checked: ``tsc --checkJs --noEmit --allowJs`` over
static/js with its JSDoc types (tests/js/tsconfig.json), as CI does. The page ships as plain
ES modules; TypeScript only reads them. Skipped only where npm is not installed.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

HERE = Path(__file__).parent / "js"
CACHE = Path(os.environ.get("INBETWEENER_TEST_CACHE", Path.home() / ".cache/inbetweener-tests"))
VERSION = json.loads((HERE / "package.json").read_text())["devDependencies"]["typescript"]


@pytest.fixture(scope="module")
def tsc() -> Path:
    """TypeScript's compiler, installed from npm into the test cache once."""
    prefix = CACHE / "typescript"
    binary = prefix / "node_modules" / ".bin" / "tsc"
    installed = prefix / "node_modules" / "typescript" / "package.json"
    if installed.exists() and json.loads(installed.read_text())["version"] == VERSION:
        return binary
    if shutil.which("npm") is None:
        pytest.skip("npm is not installed: the JavaScript check needs typescript from npm")
    prefix.mkdir(parents=True, exist_ok=True)
    done = subprocess.run(["npm", "install", "--no-audit", "--no-fund", "--prefix", str(prefix),
                           f"typescript@{VERSION}"], capture_output=True, text=True,
                          timeout=300)  # fmt: skip
    assert done.returncode == 0 and binary.exists(), done.stderr[-2000:]
    return binary


def check(tsc: Path, project: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(tsc), "-p", str(project), "--pretty", "false"],
                          capture_output=True, text=True, timeout=300)  # fmt: skip


def test_the_studio_javascript_type_checks(tsc: Path) -> None:
    done = check(tsc, HERE / "tsconfig.json")
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-2000:]


def test_the_check_finds_a_type_error(tsc: Path, tmp_path: Path) -> None:
    """The same options catch what they are there for (so the check above can fail)."""
    (tmp_path / "bad.js").write_text(
        "/** @type {number} */\nexport const frames = 'thirteen';\n"
        "class Stage {\n  constructor() { this.view = 1; }\n}\nexport const v = new Stage().veiw;\n"
    )
    (tmp_path / "tsconfig.json").write_text(
        json.dumps({"extends": str(HERE / "tsconfig.json"), "include": ["bad.js"]})
    )
    done = check(tsc, tmp_path / "tsconfig.json")
    assert done.returncode != 0
    assert "bad.js(2," in done.stdout and "TS2322" in done.stdout, done.stdout
    assert "bad.js(6," in done.stdout and "'veiw' does not exist" in done.stdout, done.stdout
