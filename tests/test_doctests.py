"""Every example in the core's docstrings is run (as fontTools and shapely do)."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import inbetweener.core

MODULES = sorted(
    m.name for m in pkgutil.iter_modules(inbetweener.core.__path__, "inbetweener.core.")
)
# The modules whose public functions show examples; every other core module is run too.
WITH_EXAMPLES = {
    "inbetweener.core.drawing",
    "inbetweener.core.similarity",
    "inbetweener.core.timing",
}


@pytest.mark.parametrize("name", MODULES)
def test_the_docstring_examples_hold(name: str) -> None:
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0
    if name in WITH_EXAMPLES:
        assert result.attempted > 0, f"{name} shows no example"
