"""A tile-based Ms. Pac-Man (docs/pacman.md; thesis chapter 6.1).

One tick is one tile step of Ms. Pac-Man. ``Game(mazes, rules="thesis", seed=0)``
plays a full game over a cycle of mazes; ``bundled_mazes()`` are the arcade's four mazes
(pink, light blue, orange, dark blue), ``bundled_mazes("arena")`` our own earlier four with the
arcade's pill counts (docs/pacman.md, section 5).
"""

from arena.sim.pacman.maze import Maze, MazeError, parse_cs188, parse_maze
from arena.sim.pacman.mazefiles import (
    DEFAULT_SET,
    MAZE_NAMES,
    MAZE_SETS,
    MAZES,
    bundled_maze_paths,
    bundled_mazes,
    load_maze,
    parse_maze_file,
    read_maze_file,
    resolve_maze,
    resolve_mazes,
)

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
    "MAZE_SETS",
    "DEFAULT_SET",
    "bundled_maze_paths",
    "bundled_mazes",
    "resolve_maze",
    "resolve_mazes",
]
