"""``arena/MsPacman-tile-v0`` (registered by ``arena.envs``): the tile engine as a Gymnasium environment.

Actions: Discrete(4), north, west, south, east (thesis 6.1: "the four directions");
``noop=True`` adds action 4, keep going. Reward: the score gained in the tick (the
ALE's convention, docs/pacman.md section 10). Observation: a dict of arrays (default) or the
RGB screenshot (``observation="rgb"``)::

    maze     (31, 28) uint8   0 floor, 1 wall, 2 pill, 3 power pill, 4 door, 5 lair
    pacman   (3,)     int64   col, row, direction
    ghosts   (4, 6)   int64   col, row, direction, edible time, lair time, in lair (0/1)
    lives    (1,)     int64

An episode ends (terminated) on game over, or with ``terminate_on_level_clear`` on a
cleared level (the thesis' training episodes: a win, or with ``lives=1`` the first
death). It is truncated at the time limit: the level's with
``terminate_on_level_clear``, else the game's (``max_episode_ticks``).

>>> import gymnasium as gym
>>> import arena.envs  # registers it
>>> env = gym.make("arena/MsPacman-tile-v0")
>>> obs, info = env.reset(seed=1)
>>> obs["maze"].shape, env.action_space
((31, 28), Discrete(4))
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from arena.sim.pacman import bundled_mazes, load_maze
from arena.sim.pacman.engine import GAME_TIMEOUT, LEVEL_CLEAR, LEVEL_TIMEOUT, Game, event_names
from arena.sim.pacman.maze import Maze
from arena.sim.pacman.render import Renderer

FLOOR, WALL, PILL, POWER, DOOR, LAIR = range(6)
MAX_TIMER = 1 << 15


class MsPacmanTileEnv(gym.Env):
    """See the module docstring. ``mazes``: Maze objects or maze files of any format (ours, CS188
    ``.lay``, Essex node files, docs/pacman.md section 5); by default the arcade's four mazes."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}

    def __init__(
        self,
        mazes: Sequence[Maze | str | Path] | None = None,
        rules: str = "thesis",
        ghosts: Any = "thesis",
        noop: bool = False,
        observation: str = "dict",
        terminate_on_level_clear: bool = False,
        max_episode_ticks: int | None = 20_000,
        render_mode: str | None = None,
        tile: int = 8,
        **rules_overrides: Any,
    ):
        mazes = [m if isinstance(m, Maze) else load_maze(m) for m in (bundled_mazes() if mazes is None else mazes)]
        if len({(m.width, m.height) for m in mazes}) != 1:
            raise ValueError("all mazes of an environment must have the same size")
        if observation not in ("dict", "rgb"):
            raise ValueError(f"observation is 'dict' or 'rgb', not {observation!r}")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"unsupported render mode {render_mode!r}")
        self.game = Game(mazes, rules=rules, ghosts=ghosts, **rules_overrides)
        self.observation_mode = observation
        self.terminate_on_level_clear = terminate_on_level_clear
        self.max_episode_ticks = max_episode_ticks
        self.render_mode = render_mode
        self.tile = tile
        self._renderer: Renderer | None = None
        w, h = mazes[0].width, mazes[0].height
        self.action_space = spaces.Discrete(5 if noop else 4)
        if observation == "rgb":
            self.observation_space = spaces.Box(0, 255, (h * tile, w * tile, 3), np.uint8)
        else:
            self.observation_space = spaces.Dict(
                {
                    "maze": spaces.Box(0, LAIR, (h, w), np.uint8),
                    "pacman": spaces.Box(0, max(w, h), (3,), np.int64),
                    "ghosts": spaces.Box(0, MAX_TIMER, (4, 6), np.int64),
                    "lives": spaces.Box(0, MAX_TIMER, (1,), np.int64),
                }
            )
        self._static: dict[int, tuple[Maze, np.ndarray, np.ndarray, np.ndarray]] = {}

    # -- observation ---------------------------------------------------------------

    def _static_grid(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The maze's walls, door and lair, and the (row, col) of each graph node (once per maze)."""
        maze = self.game.maze
        key = id(maze)
        if key not in self._static or self._static[key][0] is not maze:
            grid = np.zeros((maze.height, maze.width), np.uint8)
            for tiles, code in ((maze.walls, WALL), (maze.door, DOOR), (maze.lair, LAIR)):
                for c, r in tiles:
                    grid[r, c] = code
            cols, rows = np.array(self.game.graph.tiles, np.intp).reshape(-1, 2).T
            self._static[key] = (maze, grid, rows, cols)
        return self._static[key][1:]

    def _observation(self) -> Any:
        game = self.game
        if self.observation_mode == "rgb":
            return self.render()
        static, rows, cols = self._static_grid()
        grid = static.copy()
        pellet = np.frombuffer(game.pellet, np.uint8)
        present = pellet > 0
        grid[rows[present], cols[present]] = pellet[present] + (PILL - 1)  # pill 1 -> PILL, power 2 -> POWER
        tiles = game.graph.tiles
        c, r = tiles[game.pac]
        ghosts = np.zeros((4, 6), np.int64)
        for k in range(game.n_ghosts):
            node = game.ghost_node[k]
            gc, gr = game.maze.ghost_homes[k] if node < 0 else tiles[node]
            ghosts[k] = (gc, gr, game.ghost_dir[k], game.edible[k], min(game.lair[k], MAX_TIMER), node < 0)
        return {
            "maze": grid,
            "pacman": np.array([c, r, game.pac_dir], np.int64),
            "ghosts": ghosts,
            "lives": np.array([min(game.lives, MAX_TIMER)], np.int64),
        }

    def _info(self, events: int = 0) -> dict[str, Any]:
        g = self.game
        return {
            "score": g.score,
            "lives": g.lives,
            "level": g.level,
            "maze": g.maze.name,
            "tick": g.tick,
            "events": event_names(events),
        }

    # -- the Gymnasium interface ---------------------------------------------------

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.game.reset(int(self.np_random.integers(2**31 - 1)))
        return self._observation(), self._info()

    def step(self, action):
        if not self.action_space.contains(action):
            raise ValueError(f"action {action!r} is not in {self.action_space}")
        before = self.game.score
        events = self.game.step(int(action))
        reward = float(self.game.score - before)
        cleared = bool(events & LEVEL_CLEAR)
        terminated = (self.game.game_over and not events & GAME_TIMEOUT) or (self.terminate_on_level_clear and cleared)
        truncated = not terminated and bool(
            events & GAME_TIMEOUT
            or (self.terminate_on_level_clear and events & LEVEL_TIMEOUT)
            or (self.max_episode_ticks is not None and self.game.tick >= self.max_episode_ticks)
        )
        return self._observation(), reward, bool(terminated), truncated, self._info(events)

    def render(self):
        if self._renderer is None:
            self._renderer = Renderer(self.tile)
        return self._renderer.render(self.game)
