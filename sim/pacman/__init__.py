"""A tile-based Ms. Pac-Man (docs/pacman.md; thesis chapter 6.1).

One tick is one tile step of Ms. Pac-Man. ``Game(mazes, rules="thesis", seed=0)``
plays a full game over a cycle of mazes; ``bundled_mazes()`` are our four mazes
(pink, light blue, orange, dark blue) built after the arcade mazes' facts (docs/pacman.md, section 5).
"""

from importlib.resources import files
from pathlib import Path

from arena.sim.pacman.maze import Maze, MazeError, load_maze, parse_cs188, parse_maze, parse_maze_file, read_maze_file

MAZES = Path(str(files("arena.levels"))) / "pacman"
MAZE_NAMES = ("pink", "light-blue", "orange", "dark-blue")


def bundled_maze_paths() -> list[Path]:
    """The four bundled maze files in the arcade order (1 pink ... 4 dark blue)."""
    return sorted(MAZES.glob("*.txt"))


def bundled_mazes() -> list[Maze]:
    return [load_maze(p) for p in bundled_maze_paths()]


def resolve_maze(ref: str) -> Path:
    """A maze file path, or a bundled maze by name (``pink``) or number (``1``)."""
    path = Path(ref)
    if path.exists():
        return path
    for k, p in enumerate(bundled_maze_paths()):
        if ref in (str(k + 1), p.stem, p.stem.split("-", 1)[-1]):
            return p
    raise MazeError(f"{ref}: no such maze file or bundled maze ({', '.join(MAZE_NAMES)} or 1-4)")


__all__ = [
    "Maze",
    "MazeError",
    "load_maze",
    "parse_maze",
    "parse_cs188",
    "parse_maze_file",
    "read_maze_file",
    "MAZES",
    "MAZE_NAMES",
    "bundled_maze_paths",
    "bundled_mazes",
    "resolve_maze",
]
