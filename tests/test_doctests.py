"""The examples in every module's docstrings run as written.

Every module of the installed ``arena`` namespace is imported headless (no display, no
sound card) and without the optional extras; only a module that needs Ray is skipped.
The top-level folders are mapped into the namespace by setuptools (``sim/`` is
``arena.sim``, ...), so each of those packages is walked from its own ``__path__``.
"""

import doctest
import importlib
import os
import pkgutil
import tomllib
from pathlib import Path

import pytest

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")  # before any module of the namespace is imported
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")

PACKAGES = ["arena", "arena.sim", "arena.server", "arena.vision", "arena.bots", "arena.rl", "arena.levels"]
PYPROJECT = Path(__file__).resolve().parents[1] / "pyproject.toml"


def _modules() -> list[str]:
    names = set(PACKAGES)
    for package in PACKAGES:
        path = importlib.import_module(package).__path__
        names.update(m.name for m in pkgutil.walk_packages(path, package + ".", onerror=_raise))
    return sorted(n for n in names if not n.endswith(".__main__"))  # ``python -m arena`` runs on import


def _raise(name: str) -> None:
    raise ImportError(f"cannot import {name} while walking the arena namespace")


MODULES = _modules()


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    try:
        module = importlib.import_module(name)
    except ModuleNotFoundError as error:
        if error.name != "ray":
            raise
        pytest.importorskip("ray")
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"


def test_every_folder_of_the_namespace_is_walked():
    """Each package mapped from its own folder (pyproject's package-dir) is walked."""
    mapped = tomllib.loads(PYPROJECT.read_text())["tool"]["setuptools"]["package-dir"]
    assert sorted(mapped) == sorted(PACKAGES)
