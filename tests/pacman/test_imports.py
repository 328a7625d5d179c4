"""No import circles inside the Ms. Pac-Man packages, type-only imports included: a module
that two others need sits below both (sim/pacman/ghosts.py reads the game as a Board)."""

import ast
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
PACKAGES = {"arena.sim.pacman": ROOT / "sim" / "pacman", "arena.bots.pacman": ROOT / "bots" / "pacman"}


def imports(package: str, folder: pathlib.Path) -> dict[str, set[str]]:
    """Module -> the modules of the same package it imports (anywhere in it)."""
    modules = {p.stem for p in folder.glob("*.py") if p.stem != "__init__"}
    out = {}
    for m in modules:
        found = set()
        for node in ast.walk(ast.parse((folder / f"{m}.py").read_text())):
            if isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            else:
                continue
            found |= {
                n.rsplit(".", 1)[1]
                for n in names
                if n.startswith(package + ".") and n.count(".") == package.count(".") + 1
            }
        out[m] = found & modules - {m}
    return out


def cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """A circle of imports, or None."""
    state: dict[str, int] = {}

    def visit(m, path):
        state[m] = 1
        for n in sorted(graph[m]):
            if state.get(n) == 1:
                return path[path.index(n) :] + [n] if n in path else [m, n]
            if n not in state and (found := visit(n, path + [n])):
                return found
        state[m] = 2
        return None

    for m in sorted(graph):
        if m not in state and (found := visit(m, [m])):
            return found
    return None


@pytest.mark.parametrize("package", PACKAGES)
def test_no_import_circles(package):
    graph = imports(package, PACKAGES[package])
    assert cycle(graph) is None, " -> ".join(cycle(graph))


def test_the_ghosts_sit_below_the_engine():
    graph = imports("arena.sim.pacman", PACKAGES["arena.sim.pacman"])
    assert "ghosts" in graph["engine"] and "engine" not in graph["ghosts"]
    assert cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]  # the check finds circles
