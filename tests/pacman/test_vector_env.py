"""The batched env (docs/pacman.md, section 10): game by game the single env's results on the same seeds."""

import random
from collections import Counter

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import arena.envs  # noqa: F401  (registers arena/MsPacman-tile-v0 and its vector entry point)
from arena.sim.pacman import parse_cs188
from arena.sim.pacman.batch_ghosts import Draws
from arena.sim.pacman.engine import event_names
from arena.sim.pacman.ghosts import GhostPolicy
from arena.sim.pacman.vector_env import MsPacmanTileVectorEnv

ENV = "arena/MsPacman-tile-v0"
# two mazes of the same size, with two ghosts and with one: levels clear and ghosts get eaten
SMALL = [
    parse_cs188("%%%%%%%%\n%P.o..G%\n%.%%%%.%\n%o....G%\n%%%%%%%%", name="two"),
    parse_cs188("%%%%%%%%\n%P...oG%\n%.%%%%.%\n%.....o%\n%%%%%%%%", name="one"),
]


def lockstep(n: int, steps: int, mode: str = "NextStep", seed: int = 11, **kwargs) -> Counter:
    """Random actions through the vector env and through SyncVectorEnv of the single env, compared
    at every step; the events seen and the episodes ended."""
    batched = gym.make_vec(ENV, num_envs=n, vectorization_mode="vector_entry_point", autoreset_mode=mode, **kwargs)
    single = gym.vector.SyncVectorEnv([lambda: gym.make(ENV, **kwargs) for _ in range(n)], autoreset_mode=mode)
    obs_b, _ = batched.reset(seed=seed)
    obs_s, _ = single.reset(seed=seed)
    rng = np.random.default_rng(seed)
    seen: Counter = Counter()
    for t in range(steps):
        for key in obs_s:
            assert np.array_equal(obs_b[key], obs_s[key]), (t, key)
        actions = rng.integers(batched.single_action_space.n, size=n)
        obs_b, reward_b, term_b, trunc_b, info_b = batched.step(actions)
        obs_s, reward_s, term_s, trunc_s, info_s = single.step(actions)
        assert np.array_equal(reward_b, reward_s) and np.array_equal(term_b, term_s), t
        assert np.array_equal(trunc_b, trunc_s), t
        for key in ("score", "lives", "level", "tick", "maze"):
            assert np.array_equal(info_b[key], info_s[key]), (t, key)
        names = [event_names(e) for e in info_b["events"]]
        assert names == list(info_s["events"]), t
        seen.update(name for row in names for name in row)
        seen["ended"] += int((term_b | trunc_b).sum())
        if mode == "SameStep" and "final_obs" in info_s:
            ended = info_s["_final_obs"]
            assert np.array_equal(info_b["_final_obs"], ended)
            for i in np.flatnonzero(ended):
                for key in obs_s:
                    assert np.array_equal(info_b["final_obs"][i][key], info_s["final_obs"][i][key])
            assert np.array_equal(info_b["final_info"]["score"][ended], info_s["final_info"]["score"][ended])
        if mode == "Disabled" and (term_b | trunc_b).any():
            mask = term_b | trunc_b
            obs_b, _ = batched.reset(options={"reset_mask": mask})
            obs_s, _ = single.reset(options={"reset_mask": mask.copy()})
    return seen


@pytest.mark.parametrize("rules", ["thesis", "essex"])
@pytest.mark.parametrize(
    "ghosts", ["thesis", "shortest-path", "random", "essex", "cs188", ["thesis", "random", "essex", "cs188"]]
)
def test_every_profile_and_ghost_kind_plays_the_single_games(rules, ghosts):
    seen = lockstep(8, 400, rules=rules, ghosts=ghosts)
    assert seen["death"] >= 8 and seen["ended"] >= 2 and seen["pill"] > 500


def test_rare_events_on_small_mazes():
    """Level clears, ghosts eaten, extra lives, one- and two-ghost mazes in one cycle."""
    seen = lockstep(16, 500, mazes=SMALL, extra_life_every=500)
    for name in ("level_clear", "ghost_eaten", "extra_life", "power_pill", "game_over"):
        assert seen[name] > 0, name


@pytest.mark.parametrize("ghosts", ["essex", "cs188", "shortest-path"])
def test_small_mazes_with_the_other_ghosts(ghosts):
    seen = lockstep(16, 300, mazes=SMALL, rules="essex", ghosts=ghosts)
    assert seen["level_clear"] > 0 and seen["ghost_eaten"] > 0


def test_level_and_game_time_limits():
    seen = lockstep(16, 400, level_time_limit=80, extra_life_every=300, game_time_limit=300, lives=20, life_bonus=100)
    assert seen["level_timeout"] > 0 and seen["game_timeout"] > 0 and seen["extra_life"] > 0


def test_same_step_autoreset_with_noop():
    assert lockstep(16, 400, mode="SameStep", noop=True)["ended"] >= 10


def test_disabled_autoreset_and_terminate_on_level_clear():
    seen = lockstep(16, 300, mode="Disabled", mazes=SMALL, terminate_on_level_clear=True, lives=1)
    assert seen["level_clear"] > 0 and seen["ended"] >= 16


def test_disabled_autoreset_refuses_a_finished_game():
    envs = MsPacmanTileVectorEnv(2, mazes=SMALL[:1], lives=1, autoreset_mode=AutoresetMode.DISABLED)
    envs.reset(seed=0)
    for _ in range(200):
        _, _, terminated, truncated, _ = envs.step(np.array([3, 0]))
        if (terminated | truncated).any():
            break
    with pytest.raises(ValueError, match="reset finished games"):
        envs.step(np.array([3, 0]))


def test_make_vec_builds_the_batched_env():
    envs = gym.make_vec(ENV, num_envs=5, vectorization_mode="vector_entry_point")
    assert isinstance(envs.unwrapped, MsPacmanTileVectorEnv)
    assert envs.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    obs, info = envs.reset(seed=0)
    assert obs["maze"].shape == (5, 31, 28) and obs["ghosts"].shape == (5, 4, 6)
    assert ((obs["maze"] == 2).sum(axis=(1, 2)) == 220).all() and list(obs["pacman"][0]) == [13, 23, 1]
    assert envs.action_space == gym.spaces.MultiDiscrete([4] * 5) and list(info["lives"]) == [3] * 5


def test_copy_false_returns_the_kept_grid():
    envs = MsPacmanTileVectorEnv(2, copy=False)
    first, _ = envs.reset(seed=0)
    second, *_ = envs.step(np.array([1, 1]))
    assert second["maze"] is first["maze"]
    copying = MsPacmanTileVectorEnv(2)
    obs, _ = copying.reset(seed=0)
    assert obs["maze"] is not copying.maze and np.array_equal(obs["maze"], copying.maze)


def test_what_is_not_batched_is_refused():
    class Custom:
        name = "custom"

        def choose(self, game, ghost, node, options, rng):
            return options[0]

    policy: GhostPolicy = Custom()
    with pytest.raises(ValueError, match="no batched form"):
        MsPacmanTileVectorEnv(2, ghosts=policy)
    with pytest.raises(ValueError, match="symbolic"):
        MsPacmanTileVectorEnv(2, observation="rgb")
    envs = MsPacmanTileVectorEnv(2)
    with pytest.raises(gym.error.ResetNeeded):
        envs.step(np.array([0, 1]))
    envs.reset(seed=0)
    for actions in ([0, 4], [0.0, 1.0], [0, 1, 2]):
        with pytest.raises(ValueError, match="actions"):
            envs.step(np.array(actions))


@pytest.mark.parametrize("seed", [0, 1, 2**31 - 2, 2**32 + 7, -5])
def test_draws_are_random_random_streams(seed):
    """Each game's numbers are ``random.Random(seed).random()`` in order, across refills."""
    draws = Draws(2, size=16)
    draws.seed(1, seed)
    expected = random.Random(seed)
    got = []
    for _ in range(40):
        draws.refill()
        take = np.array([False, True])
        for _ in range(3):
            got.append(draws.draw(take)[1])
    assert got == [expected.random() for _ in range(120)]
