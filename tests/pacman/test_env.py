"""The Gymnasium environment arena/MsPacman-tile-v0."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import arena.envs  # noqa: F401  (registers arena/MsPacman-tile-v0)
from arena.sim.pacman import parse_cs188
from arena.sim.pacman.env import MsPacmanTileEnv


@pytest.mark.parametrize("kwargs", [{}, {"noop": True, "observation": "rgb"}, {"terminate_on_level_clear": True}])
def test_check_env(kwargs):
    env = MsPacmanTileEnv(**kwargs)
    check_env(env, skip_render_check=True)


def test_registered_and_spaces():
    env = gym.make("arena/MsPacman-tile-v0", noop=True)
    assert env.action_space == gym.spaces.Discrete(5)
    obs, info = env.reset(seed=0)
    assert obs["maze"].shape == (31, 28)
    assert (obs["maze"] == 2).sum() == 220 and (obs["maze"] == 3).sum() == 4
    assert list(obs["pacman"]) == [13, 23, 1] and info["lives"] == 3


def test_reward_is_score_gained_and_level_clear_terminates():
    maze = parse_cs188("%%%%%%\n%P.o.%\n%%%%%%")
    env = MsPacmanTileEnv(mazes=[maze], terminate_on_level_clear=True)
    env.reset(seed=0)
    rewards = [env.step(3)[1] for _ in range(2)]
    obs, reward, terminated, truncated, info = env.step(3)
    assert rewards == [10.0, 50.0] and reward == 10.0
    assert terminated and not truncated and "level_clear" in info["events"]


def test_truncated_at_the_level_time_limit():
    maze = parse_cs188("%%%%%%\n%P..G%\n%.%%%%\n%....%\n%%%%%%")
    env = MsPacmanTileEnv(mazes=[maze], terminate_on_level_clear=True, level_time_limit=3, lair_base=(500,) * 4)
    env.reset(seed=0)
    results = [env.step(2) for _ in range(3)]
    assert [r[3] for r in results] == [False, False, True] and not results[-1][2]


def test_rgb_observation():
    env = MsPacmanTileEnv(observation="rgb")
    obs, _ = env.reset(seed=0)
    assert obs.shape == (248, 224, 3) and obs.dtype == np.uint8


def test_maze_grid_is_the_pills_present_on_the_static_maze():
    """Tile by tile the obvious way: 2 on a pill, 3 on a power pill, else wall 1, door 4, lair 5, floor 0."""
    env = MsPacmanTileEnv()
    obs, _ = env.reset(seed=4)
    fewest = 220
    for t in range(300):
        game = env.game
        expected = np.zeros((31, 28), np.uint8)
        for tiles, code in ((game.maze.walls, 1), (game.maze.door, 4), (game.maze.lair, 5)):
            for c, r in tiles:
                expected[r, c] = code
        for (c, r), kind in zip(game.graph.tiles, game.pellet):
            if kind:
                expected[r, c] = kind + 1
        assert np.array_equal(obs["maze"], expected), t
        fewest = min(fewest, (expected == 2).sum())
        obs, _, terminated, truncated, _ = env.step(t % 3 and 1 or 2)
        if terminated or truncated:
            obs, _ = env.reset()
    assert fewest < 210  # pills were eaten
