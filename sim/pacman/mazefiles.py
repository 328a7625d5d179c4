"""Maze files of every format, and the bundled maze sets (docs/pacman.md, section 5).

A file's format comes from its suffix or its content: ``.lay`` is a Berkeley CS188 layout
(:func:`~arena.sim.pacman.maze.parse_cs188`), a file whose lines are numbers is an Essex node
file (:mod:`arena.sim.pacman.essex`), anything else is our format
(:func:`~arena.sim.pacman.maze.parse_maze`).

Two sets of four mazes ship (pink, light blue, orange, dark blue): ``arcade``, the arcade's
mazes tile for tile (``levels/pacman/``, the default), and ``arena``, our own earlier design
with the arcade's pill counts (``levels/pacman/arena/``), on which the thesis experiments
(Tables 6.3 and 6.4, Figures 6.5 and 6.6, the shipped Q-table) are played. A bundled maze is
named ``pink`` or ``1`` (the default set) or ``arena:pink``, ``arcade:1`` (a set's).
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

from arena.sim.pacman.essex import is_node_file, parse_node_file
from arena.sim.pacman.maze import Maze, MazeError, parse_cs188, parse_maze

MAZES = Path(str(files("arena.levels"))) / "pacman"
MAZE_SETS = {"arcade": MAZES, "arena": MAZES / "arena"}
DEFAULT_SET = "arcade"
MAZE_NAMES = ("pink", "light-blue", "orange", "dark-blue")


def read_maze_file(path: str | Path) -> str:
    """A maze file's text; a :class:`MazeError` if it cannot be read."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise MazeError(f"{path}: cannot read ({e.strerror})") from None


def parse_maze_file(text: str, path: str | Path) -> Maze:
    """The maze in ``text`` read from ``path``: a CS188 layout (``.lay``), an Essex node file (by its
    content) or our format."""
    path = Path(path)
    if path.suffix.lower() == ".lay":
        return parse_cs188(text, name=path.stem, source=str(path))
    if is_node_file(text):
        return parse_node_file(text, source=str(path))
    return parse_maze(text, source=str(path))


def load_maze(path: str | Path) -> Maze:
    """A maze from a file of any of the three formats."""
    return parse_maze_file(read_maze_file(path), path)


def _maze_set(name: str) -> Path:
    if name not in MAZE_SETS:
        raise MazeError(f"{name}: no such maze set ({' or '.join(MAZE_SETS)})")
    return MAZE_SETS[name]


def bundled_maze_paths(maze_set: str = DEFAULT_SET) -> list[Path]:
    """The four maze files of a bundled set in the arcade order (1 pink ... 4 dark blue)."""
    return sorted(_maze_set(maze_set).glob("*.txt"))


def bundled_mazes(maze_set: str = DEFAULT_SET) -> list[Maze]:
    """The four mazes of a bundled set (``arcade``, the default, or ``arena``)."""
    return [load_maze(p) for p in bundled_maze_paths(maze_set)]


def resolve_maze(ref: str) -> Path:
    """A maze file path, or a bundled maze by name (``pink``) or number (``1``), of the default set or
    of a set named before a colon (``arena:pink``)."""
    path = Path(ref)
    if path.exists():
        return path
    maze_set, _, name = ref.rpartition(":")
    if maze_set and maze_set not in MAZE_SETS:
        raise MazeError(f"{ref}: no such maze set {maze_set!r} ({' or '.join(MAZE_SETS)})")
    for k, p in enumerate(bundled_maze_paths(maze_set or DEFAULT_SET)):
        if name in (str(k + 1), p.stem, p.stem.split("-", 1)[-1]):
            return p
    raise MazeError(
        f"{ref}: no such maze file or bundled maze ({', '.join(MAZE_NAMES)} or 1-4, "
        f"optionally after a set: {', '.join(s + ':' for s in MAZE_SETS)})"
    )


def resolve_mazes(refs: list[str] | None) -> list[Path]:
    """Maze files for ``refs``: each a file, a bundled maze, or a set's name (its four mazes);
    none: the default set."""
    if not refs:
        return bundled_maze_paths()
    return [p for ref in refs for p in (bundled_maze_paths(ref) if ref in MAZE_SETS else [resolve_maze(ref)])]
