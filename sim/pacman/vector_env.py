"""``arena/MsPacman-tile-v0`` batched: N games in one numpy engine (docs/pacman.md, section 10).

``gymnasium.make_vec("arena/MsPacman-tile-v0", num_envs=N, vectorization_mode="vector_entry_point")``
builds :class:`MsPacmanTileVectorEnv`, which takes the single env's arguments (symbolic
observations only) and plays its N games with :class:`~arena.sim.pacman.batch.BatchGame`.
Game ``i`` is the single env ``i`` of ``SyncVectorEnv`` on the same seeds: the same
observations, rewards, terminations and truncations step by step, resets included (the
single env draws each game's seed from its ``np_random``; so does game ``i`` from its own).
``autoreset_mode`` is Gymnasium's: ``NEXT_STEP`` (the default), ``SAME_STEP`` (with
``final_obs`` and ``final_info``) or ``DISABLED`` (reset with ``options={"reset_mask": ...}``).
The infos are the single env's as arrays, except ``events``: each game's event bit mask
(``arena.sim.pacman.engine.event_names`` names them). ``copy=False`` returns the maze grid the
env keeps rather than a copy of it.

>>> import gymnasium as gym
>>> import arena.envs
>>> envs = gym.make_vec("arena/MsPacman-tile-v0", num_envs=3, vectorization_mode="vector_entry_point")
>>> obs, info = envs.reset(seed=0)
>>> obs["maze"].shape, envs.action_space
((3, 31, 28), MultiDiscrete([4 4 4]))
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from gymnasium.error import ResetNeeded
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from arena.sim.pacman.batch import BatchGame
from arena.sim.pacman.engine import GAME_TIMEOUT, LEVEL_CLEAR, LEVEL_TIMEOUT, PILL, POWER_PILL
from arena.sim.pacman.env import DOOR, FLOOR, LAIR, MAX_TIMER, WALL, MsPacmanTileEnv
from arena.sim.pacman.env import PILL as PILL_CODE
from arena.sim.pacman.maze import Maze

NEW_MAZE = LEVEL_CLEAR | LEVEL_TIMEOUT


def maze_grid(maze: Maze) -> np.ndarray:
    """The ``maze`` observation at the start of a level: walls, door, lair, the pills and power pills."""
    grid = np.zeros((maze.height, maze.width), np.uint8)
    for tiles, code in ((maze.walls, WALL), (maze.door, DOOR), (maze.lair, LAIR)):
        for c, r in tiles:
            grid[r, c] = code
    for tiles, code in ((maze.pills, PILL_CODE), (maze.power_pills, PILL_CODE + 1)):
        for c, r in tiles:
            grid[r, c] = code
    return grid


class MsPacmanTileVectorEnv(VectorEnv):
    """N games of ``MsPacmanTileEnv`` at once; see the module docstring."""

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int = 1,
        mazes: Sequence[Maze | str | Path] | None = None,
        rules: str = "thesis",
        ghosts: Any = "thesis",
        noop: bool = False,
        observation: str = "dict",
        terminate_on_level_clear: bool = False,
        max_episode_ticks: int | None = 20_000,
        render_mode: str | None = None,
        copy: bool = True,
        autoreset_mode: str | AutoresetMode = AutoresetMode.NEXT_STEP,
        **rules_overrides: Any,
    ):
        if observation != "dict":
            raise ValueError("the vector env has symbolic observations only (observation='dict')")
        if render_mode is not None:
            raise ValueError("the vector env does not render; the single env does (render_mode='rgb_array')")
        single = MsPacmanTileEnv(mazes, rules, ghosts, noop, "dict", terminate_on_level_clear, max_episode_ticks)
        game_mazes = single.game.mazes
        self.num_envs = num_envs
        self.game = BatchGame(game_mazes, num_envs, rules, ghosts, **rules_overrides)
        self.single_observation_space = single.observation_space
        self.single_action_space = single.action_space
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.autoreset_mode = AutoresetMode(autoreset_mode)
        self.metadata = {**self.metadata, "autoreset_mode": self.autoreset_mode}
        self.render_mode = None
        self.copy = copy
        self.terminate_on_level_clear = terminate_on_level_clear
        self.max_episode_ticks = max_episode_ticks
        self._n_actions = int(self.single_action_space.n)  # type: ignore[attr-defined]
        self._grids = np.stack([maze_grid(m) for m in game_mazes])
        self._maze_names = np.array([m.name for m in game_mazes], dtype=object)
        self.maze = np.zeros((num_envs, *self._grids.shape[1:]), np.uint8)
        self._maze_flat = self.maze.reshape(-1)
        self._cells = self._grids[0].size
        self._rngs: list[np.random.Generator | None] = [None] * num_envs
        self._seeds: list[int | None] = [None] * num_envs
        self._autoreset = np.zeros(num_envs, bool)
        self._started = False
        self._all = np.ones(num_envs, bool)
        self._four_ghosts = bool(self.game.stack.active.all())  # no empty ghost slot to clear
        self._ar = np.arange(num_envs)

    @property
    def np_random_seed(self) -> tuple[int | None, ...]:  # type: ignore[override]
        """Each game's ``np_random`` seed, as ``SyncVectorEnv`` gives its envs'."""
        return tuple(self._seeds)

    # -- games ---------------------------------------------------------------------

    def _reset_games(self, games: np.ndarray, seeds: Sequence[int | None]) -> None:
        """As the single env's ``reset(seed=...)`` for each of ``games``: its ``np_random`` draws the game's seed."""
        game_seeds = []
        for g, seed in zip(games.tolist(), seeds):
            rng = self._rngs[g]
            if seed is not None or rng is None:
                rng, self._seeds[g] = seeding.np_random(seed)
                self._rngs[g] = rng
            game_seeds.append(int(rng.integers(2**31 - 1)))
        self.game.reset(games, game_seeds)
        self.maze[games] = self._grids[self.game.maze[games]]

    def _update_maze(self, events: np.ndarray) -> None:
        """The pellets eaten this tick leave the grid; a new level brings its maze's."""
        g = self.game
        ate = np.flatnonzero(events & (PILL | POWER_PILL))
        if len(ate):
            key = g.base[ate] + g.eaten[ate]
            self._maze_flat[ate * self._cells + g.row[key] * g.width + g.col[key]] = FLOOR
        new = np.flatnonzero(events & NEW_MAZE)
        if len(new):
            self.maze[new] = self._grids[g.maze[new]]

    def _observation(self) -> dict[str, np.ndarray]:
        g = self.game
        key = g.base + g.pac
        pacman = np.stack([g.col[key], g.row[key], g.pac_dir], -1)
        node = g.ghost_node
        inside = node < 0
        gkey = g.base[:, None] + np.maximum(node, 0)
        homes = g.stack.homes[g.maze]
        ghosts = np.stack(
            [
                np.where(inside, homes[..., 0], g.col[gkey]),
                np.where(inside, homes[..., 1], g.row[gkey]),
                g.ghost_dir,
                g.edible,
                np.minimum(g.lair, MAX_TIMER),
                inside,
            ],
            -1,
        )
        if not self._four_ghosts:
            ghosts *= g.active[..., None]
        return {
            "maze": self.maze.copy() if self.copy else self.maze,
            "pacman": pacman,
            "ghosts": ghosts,
            "lives": np.minimum(g.lives, MAX_TIMER)[:, None],
        }

    def _info(self, events: np.ndarray, mask: np.ndarray) -> dict[str, Any]:
        g = self.game
        info: dict[str, Any] = {
            "score": g.score.copy(),
            "lives": g.lives.copy(),
            "level": g.level.copy(),
            "maze": self._maze_names[g.maze],
            "tick": g.tick.copy(),
            "events": events,
        }
        for key in list(info):
            info["_" + key] = mask
        return info

    # -- the Gymnasium interface ---------------------------------------------------

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None):
        """Seeds as ``SyncVectorEnv`` takes them (None, an int for ``seed + i``, or one a game);
        ``options={"reset_mask": mask}`` resets only those games."""
        n = self.num_envs
        seeds = [None] * n if seed is None else [seed + i for i in range(n)] if isinstance(seed, int) else list(seed)
        if len(seeds) != n:
            raise ValueError(f"{len(seeds)} seeds for {n} games")
        mask = self._all
        if options and "reset_mask" in options:
            mask = np.asarray(options["reset_mask"], bool)
            if mask.shape != (n,) or not mask.any():
                raise ValueError(f"options['reset_mask'] must be {n} booleans, at least one True")
        games = np.flatnonzero(mask)
        self._reset_games(games, [seeds[i] for i in games.tolist()])
        self._autoreset[games] = False
        self._started = True
        return self._observation(), self._info(np.zeros(n, np.int64), mask.copy())

    def step(self, actions: Any):
        actions = np.asarray(actions)
        n = self.num_envs
        if (
            actions.shape != (n,)
            or actions.dtype.kind not in "iu"
            or actions.min() < 0
            or actions.max() >= self._n_actions
        ):
            raise ValueError(f"actions must be {n} integers in [0, {self._n_actions})")
        if not self._started:
            raise ResetNeeded("call reset before step")
        g = self.game
        if self.autoreset_mode == AutoresetMode.DISABLED and self._autoreset.any():
            raise ValueError("with autoreset disabled, reset finished games (options={'reset_mask': ...}) first")
        before = g.score.copy()
        events = g.step(actions)
        self._update_maze(events)
        reward = (g.score - before).astype(np.float64)
        terminated = g.game_over & ((events & GAME_TIMEOUT) == 0)
        if self.terminate_on_level_clear:
            terminated |= (events & LEVEL_CLEAR) > 0
            limit = (events & (GAME_TIMEOUT | LEVEL_TIMEOUT)) > 0
        else:
            limit = (events & GAME_TIMEOUT) > 0
        if self.max_episode_ticks is not None:
            limit |= g.tick >= self.max_episode_ticks
        truncated = ~terminated & limit
        final: dict[str, Any] = {}
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            again = np.flatnonzero(self._autoreset)
            if len(again):
                self._reset_games(again, [None] * len(again))
                events[again] = 0
                reward[again] = 0.0
                terminated[again] = truncated[again] = False
            self._autoreset = terminated | truncated
        elif self.autoreset_mode == AutoresetMode.SAME_STEP:
            done = np.flatnonzero(terminated | truncated)
            if len(done):
                final = self._final(done, events)
                self._reset_games(done, [None] * len(done))
                events[done] = 0
        else:
            self._autoreset = terminated | truncated
        info = self._info(events, self._all)
        info.update(final)
        return self._observation(), reward, terminated, truncated, info

    def _final(self, done: np.ndarray, events: np.ndarray) -> dict[str, Any]:
        """``final_obs`` and ``final_info`` of the games that ended, as ``SyncVectorEnv`` gives them."""
        n = self.num_envs
        mask = np.zeros(n, bool)
        mask[done] = True
        obs = self._observation()
        final_obs = np.full(n, None, dtype=object)
        for i in done.tolist():
            final_obs[i] = {key: value[i].copy() for key, value in obs.items()}
        return {
            "final_obs": final_obs,
            "_final_obs": mask,
            "final_info": self._info(events.copy(), mask),
            "_final_info": mask,
        }
