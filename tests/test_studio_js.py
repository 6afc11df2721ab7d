"""The studio's JavaScript is type-checked: ``tsc --checkJs --noEmit --allowJs`` over
static/js with its JSDoc types (tests/js/tsconfig.json), and linted by ESLint's recommended
rules (tests/js/eslint.config.cjs), as CI does. The page ships as plain ES modules; the tools
only read them. Skipped only where npm is not installed.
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
TOOLS = json.loads((HERE / "package.json").read_text())["devDependencies"]
VERSION = TOOLS["typescript"]
LINT_PACKAGES = ("eslint", "@eslint/js", "globals")
STATIC = Path(__file__).parent.parent / "src" / "inbetweener" / "studio" / "static" / "js"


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


@pytest.fixture(scope="module")
def eslint() -> Path:
    """ESLint and its recommended rules, installed from npm into the test cache once."""
    prefix = CACHE / "eslint"
    modules = prefix / "node_modules"

    def installed(name: str) -> str | None:
        meta = modules / name / "package.json"
        return json.loads(meta.read_text())["version"] if meta.exists() else None

    if any(installed(n) != TOOLS[n] for n in LINT_PACKAGES):
        if shutil.which("npm") is None:
            pytest.skip("npm is not installed: the JavaScript lint needs eslint from npm")
        prefix.mkdir(parents=True, exist_ok=True)
        done = subprocess.run(["npm", "install", "--no-audit", "--no-fund", "--prefix",
                               str(prefix), *(f"{n}@{TOOLS[n]}" for n in LINT_PACKAGES)],
                              capture_output=True, text=True, timeout=300)  # fmt: skip
        assert done.returncode == 0, done.stderr[-2000:]
    return modules / ".bin" / "eslint"


def lint(eslint: Path, folder: Path) -> subprocess.CompletedProcess[str]:
    """ESLint over ``folder``, run from it (files outside the working folder are ignored)."""
    env = {**os.environ, "NODE_PATH": str(eslint.parent.parent)}
    return subprocess.run([str(eslint), "--config", str(HERE / "eslint.config.cjs"),
                           "--format", "json", "."], cwd=folder,
                          capture_output=True, text=True, timeout=300, env=env)  # fmt: skip


def test_the_studio_javascript_passes_the_lint(eslint: Path) -> None:
    done = lint(eslint, STATIC)
    problems = [
        f"{f['filePath']}:{m['line']}: {m['message']} ({m['ruleId']})"
        for f in json.loads(done.stdout or "[]") for m in f["messages"]
    ]  # fmt: skip
    assert done.returncode == 0 and not problems, "\n".join(problems) + done.stderr[-2000:]


def test_the_lint_finds_what_it_is_for(eslint: Path, tmp_path: Path) -> None:
    """The same rules catch a variable never used and a name never defined."""
    bad = tmp_path / "bad.js"
    bad.write_text("export function f() {\n  const left = 1;\n  return undefinedName;\n}\n")
    done = lint(eslint, tmp_path)
    assert done.returncode != 0
    found = {(m["line"], m["ruleId"]) for f in json.loads(done.stdout) for m in f["messages"]}
    # and the studio's own files are read, not ignored as outside the folder
    assert all(not m.get("message", "").startswith("File ignored")
               for f in json.loads(lint(eslint, STATIC).stdout) for m in f["messages"])  # fmt: skip
    assert found == {(2, "no-unused-vars"), (3, "no-undef")}, done.stdout
