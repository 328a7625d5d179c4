"""The layout's rules (docs/index.md, section 3), read from every module's imports (AST):

- the packages pyproject.toml installs are exactly the folders with an ``__init__.py``, all
  under the one ``arena`` namespace, and no module imports a bare ``sim``, ``bots``, ...;
- the dependency direction between the packages;
- no import circle anywhere (imports under ``if TYPE_CHECKING:`` are type-only and left out);
- argparse only in the command line (``arena.cli``); no service imports the command line;
- imports at the top of a module: inside a function only an optional extra (Ray);
- no file of the project points outside the repository.
"""

from __future__ import annotations

import ast
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CONFIG = tomllib.loads((ROOT / "pyproject.toml").read_text())
FOLDERS = CONFIG["tool"]["setuptools"]["package-dir"]  # import name -> folder
MAPPED = {name.split(".")[1] for name in FOLDERS if "." in name}  # sim, server, vision, bots, rl, levels

# package -> the packages it may import (besides itself and the standard library)
MAY_IMPORT = {
    "arena.vision": set(),
    "arena.rl": set(),
    "arena.levels": set(),
    "arena.sim": {"arena.vision"},
    "arena.server": {"arena.sim", "arena.vision"},
    "arena.bots": {
        "arena.vision",
        "arena.rl",
        "arena.server.protocol",
        "arena.server.sb_protocol",
        "arena.server.pacman_protocol",
    },
}
OPTIONAL = {"ray"}  # the only imports allowed inside a function: an optional extra
LONG_MODULES = {  # over 400 lines, and why
    "sim/birds/world.py": "the world's one shot loop: launch, step, abilities, damage and scoring, read as one",
    "sim/birds/render.py": "every sprite of the AIBIRDS look, each a few lines, in one palette's module",
    "sim/birds/science_birds.py": "the whole Science Birds XML format, both directions, beside its checks",
    "sim/birds/generator.py": "the level generator's structures and its acceptance test together",
    "arena/birds/solver.py": "the beam search and its candidate shots, one algorithm",
    "server/birds.py": "the birds server's connection: one handler per message of both dialects",
    "rl/cover_tree.py": "the cover tree (Beygelzimer et al.) and its batched walk, one data structure",
}


def module_name(path: Path) -> str:
    rel = path.relative_to(ROOT)
    top = rel.parts[0]
    parts = ["arena"] if top == "arena" else ["arena", top]
    parts += list(rel.with_suffix("").parts[1:])
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


FILES = sorted(p for folder in FOLDERS.values() for p in (ROOT / folder).rglob("*.py"))
MODULES = {module_name(p): p for p in FILES}


def _type_checking(node: ast.AST) -> bool:
    return isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test)


def imports(path: Path) -> list[tuple[str, int, bool]]:
    """(module imported, line, inside a function) for every import of ``path`` that runs."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    name = module_name(path)
    out: list[tuple[str, int, bool]] = []

    def visit(node: ast.AST, in_function: bool) -> None:
        for child in ast.iter_child_nodes(node):
            if _type_checking(child):
                continue
            inside = in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef))
            if isinstance(child, ast.Import):
                out.extend((a.name, child.lineno, inside) for a in child.names)
            elif isinstance(child, ast.ImportFrom):
                if child.level:  # relative: resolve against this module's package
                    base = name.split(".")[: len(name.split(".")) - child.level + (path.name == "__init__.py")]
                    module = ".".join(base + ([child.module] if child.module else []))
                else:
                    module = child.module or ""
                submodules = [f"{module}.{a.name}" for a in child.names if f"{module}.{a.name}" in MODULES]
                if len(submodules) < len(child.names):  # names from the module itself, not only its submodules
                    out.append((module, child.lineno, inside))
                out.extend((sub, child.lineno, inside) for sub in submodules)
            visit(child, inside)

    visit(tree, False)
    return out


def project_module(imported: str) -> str | None:
    """The project module an import names (the longest known prefix), or None."""
    while imported and imported not in MODULES:
        imported = imported.rpartition(".")[0]
    return imported or None


def package_of(module: str) -> str:
    """The layer a module belongs to: arena.sim, arena.bots, ..., or arena (the uses)."""
    parts = module.split(".")
    return f"arena.{parts[1]}" if len(parts) > 1 and parts[1] in MAPPED else "arena"


def test_pyproject_installs_every_package_folder():
    listed = set(CONFIG["tool"]["setuptools"]["packages"])
    found = {module_name(p) for p in FILES if p.name == "__init__.py"}
    assert listed == found, f"listed but missing: {listed - found}; folders not listed: {found - listed}"
    assert all(name == "arena" or name.startswith("arena.") for name in listed)


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_imports_follow_the_layers(path):
    name = module_name(path)
    layer = package_of(name)
    for imported, line, inside in imports(path):
        where = f"{path.relative_to(ROOT)}:{line} imports {imported}"
        top = imported.split(".")[0]
        assert top not in MAPPED | {"tests"}, f"{where}: the installed name is arena.{imported}"
        if top == "argparse":
            assert name.startswith("arena.cli"), f"{where}: argparse belongs to the command line (arena.cli)"
        if inside:
            assert top in OPTIONAL, f"{where} inside a function: imports go at the top of the module"
        target = project_module(imported)
        if target is None:
            continue
        if layer == "arena":
            command_line = name.startswith("arena.cli") or name == "arena.__main__"
            assert command_line or not target.startswith("arena.cli"), (
                f"{where}: a service never imports the command line"
            )
            continue
        other = package_of(target)
        allowed = other == layer or any(target == a or target.startswith(a + ".") for a in MAY_IMPORT[layer])
        assert allowed, f"{where}: {layer} may import only {sorted(MAY_IMPORT[layer]) or 'itself'}"


def test_no_import_circles():
    graph = {name: set() for name in MODULES}
    for name, path in MODULES.items():
        for imported, _, _ in imports(path):
            target = project_module(imported)
            if target and target != name and not name.startswith(target + "."):  # a module needs its package
                graph[name].add(target)
    circles, index, low, stack, on_stack = [], {}, {}, [], set()

    def strong(v: str) -> None:  # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph[v]:
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                circles.append(sorted(component))

    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10 * len(graph)))
    for v in graph:
        if v not in index:
            strong(v)
    assert not circles, f"import circles: {circles}"


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_modules_stay_small(path):
    rel = str(path.relative_to(ROOT))
    assert rel in LONG_MODULES or len(path.read_text(encoding="utf-8").splitlines()) <= 400, (
        f"{rel} is over 400 lines: split it, or say why in LONG_MODULES"
    )


def test_nothing_points_outside_the_repository():
    tracked = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True).stdout.split()
    texts = [ROOT / t for t in tracked if t.endswith((".py", ".md", ".toml", ".txt", ".cfg")) or t.startswith(".ci/")]
    if not texts:  # not a git checkout (an sdist): read the folders themselves
        texts = [p for p in ROOT.rglob("*") if p.suffix in (".py", ".md", ".toml") and ".venv" not in p.parts]
    bad = [
        f"{p.relative_to(ROOT)}:{n}"
        for p in texts
        if p.is_file() and p != Path(__file__)
        for n, line in enumerate(p.read_text(encoding="utf-8", errors="replace").splitlines(), 1)
        if "shared/" in line or "/work/" in line
    ]
    assert not bad, f"these lines point outside the repository (cite docs/ instead): {bad}"


def test_the_installed_package_imports_from_anywhere(tmp_path):
    """Nothing relies on the checkout being the working folder (a bare ``levels`` or ``sim``)."""
    code = "import arena.cli, arena.envs; arena.cli.build_parser(); arena.envs.register(); print('ok')"
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr
