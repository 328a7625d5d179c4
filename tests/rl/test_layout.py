"""The rules of docs/index.md (section 3) for rl/: imports none of the other packages; modules stay small."""

import ast
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2] / "rl"
FILES = sorted(ROOT.rglob("*.py"))
FORBIDDEN = {"sim", "vision", "bots", "server", "levels", "experiments", "cli"}


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_rl_imports_no_other_project_package_and_stays_small(path):
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        names = [a.name for a in node.names] if isinstance(node, ast.Import) else (
            [node.module] if isinstance(node, ast.ImportFrom) and node.module else [])
        for name in names:
            parts = name.split(".")
            assert not (parts[0] == "arena" and (len(parts) == 1 or parts[1] != "rl")), f"{path.name} imports {name}"
            assert parts[0] not in FORBIDDEN, f"{path.name} imports {name}"
    assert len(path.read_text().splitlines()) < 400
