"""Fixtures shared by the tests, and the catalogue of degenerate drawings."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from hypothesis import HealthCheck, settings

sys.path.insert(0, str(Path(__file__).parent))

settings.register_profile(
    "ci", max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("dev", max_examples=30, deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")

import pytest  # noqa: E402


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--update-goldens",
        action="store_true",
        default=False,
        help="re-store the golden images instead of comparing against them",
    )


@pytest.fixture
def update_goldens(request: pytest.FixtureRequest) -> bool:
    return bool(request.config.getoption("--update-goldens"))


EXAMPLES = Path(__file__).parent.parent / "examples"


@pytest.fixture
def examples_dir() -> Path:
    return EXAMPLES


def pytest_sessionstart(session: pytest.Session) -> None:
    """In CI, what the browser tests need must be there: a skip there would hide a failure."""
    if not os.environ.get("CI"):
        return
    import importlib.util

    cache = Path(os.environ.get("INBETWEENER_TEST_CACHE", Path.home() / ".cache/inbetweener-tests"))
    missing = [
        what
        for what, ok in (
            ("/usr/bin/chromium", Path("/usr/bin/chromium").exists()),
            ("playwright", importlib.util.find_spec("playwright") is not None),
            ("lottie-web", (cache / "lottie/node_modules/lottie-web").exists()),
            (
                "the SVG corpus",
                Path(os.environ.get("INBETWEENER_SVG_CORPUS", "/nonexistent")).is_dir(),
            ),
        )
        if not ok
    ]
    if missing:
        raise pytest.UsageError(f"CI needs {', '.join(missing)} (see .ci/run)")


@pytest.fixture(scope="module")
def chromium() -> Iterator[Any]:
    """Debian's chromium (headless, through Playwright), one per test module; the studio's
    browser tests open their pages in it (see studio_browser.py)."""
    from studio_browser import browser

    with browser() as b:
        yield b
