"""The examples in the docstrings of ``rl`` run as written."""

import doctest
import importlib
import pkgutil

import pytest

import arena.rl

MODULES = sorted(m.name for m in pkgutil.walk_packages(arena.rl.__path__, "arena.rl."))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0
