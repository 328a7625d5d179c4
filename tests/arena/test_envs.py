"""arena.envs registers every environment of the project; each passes Gymnasium's checker.
arena/AngryBirds-v0: one step is one shot from the level's reference point."""

import json
import math
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import arena.envs
from arena.rl.gym_adapters import DOMAIN_IDS
from arena.sim.birds import LEVELS
from arena.sim.birds.env import AngryBirdsEnv
from arena.sim.birds.shapes import BLOCKS

EVERY_ENV = [
    ("arena/AngryBirds-v0", {}),
    ("arena/AngryBirds-v0", {"observation": "symbolic"}),
    ("arena/MsPacman-tile-v0", {}),
] + [(env_id, {}) for env_id in sorted(DOMAIN_IDS)]


def test_one_module_registers_every_environment():
    assert gym.register_envs(arena.envs) is None  # the Gymnasium 1.x idiom: a no-op that keeps the import
    assert set(arena.envs.ENV_IDS) == {"arena/AngryBirds-v0", "arena/MsPacman-tile-v0", *DOMAIN_IDS}
    assert all(env_id in gym.registry for env_id in arena.envs.ENV_IDS)
    arena.envs.register()  # idempotent


@pytest.mark.parametrize("env_id, kwargs", EVERY_ENV, ids=[f"{i}{'-' + str(k) if k else ''}" for i, k in EVERY_ENV])
def test_every_registered_environment_passes_check_env(env_id, kwargs):
    env = gym.make(env_id, **kwargs)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a warning of the checker fails the test too ...
        # ... but the advice to normalise actions: AngryBirds' angle is in radians, +-pi/2
        warnings.filterwarnings("ignore", message=".*symmetric and normalized space")
        check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    env.close()


def test_the_solution_shot_wins_the_first_tutorial_level_with_the_bird_bonus():
    """The level's recorded solution, one full drag at atan2(258, 508) from (119, 389), wins
    with 31,470 points: the shot's reward, with 2 x 10,000 for the two birds left."""
    solution = json.loads((LEVELS / "tutorial" / "solutions" / "01-first-shot.json").read_text())
    (wire,) = solution["shots"]
    env = gym.make("arena/AngryBirds-v0")
    env.reset(seed=0)
    shot = env.unwrapped.shot([math.atan2(258, 508), 1.0, 0.0])
    assert (shot.fx, shot.fy) == (wire["fx"], wire["fy"]) and shot.t2 == 0
    assert math.hypot(shot.dx, shot.dy) == pytest.approx(0.4 * 69)  # full stretch: 0.4 s, s = 12 + 57
    assert math.atan2(shot.dy, -shot.dx) == pytest.approx(math.atan2(wire["dy"], -wire["dx"]))
    obs, reward, terminated, truncated, info = env.step(np.array([math.atan2(258, 508), 1.0, 0.0], np.float32))
    assert (reward, terminated, truncated) == (solution["score"], True, False)
    assert info["state"] == "WON" and info["birds"] == ["red", "red"] and info["score"] == 31470
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(env.action_space.sample())


def test_rewards_add_up_to_the_score_and_a_lost_level_terminates():
    env = AngryBirdsEnv(observation="symbolic")
    obs, info = env.reset(seed=3)
    assert obs["count"] == 5 and list(obs["birds"][:4]) == [1, 1, 1, 0]  # 3 blocks, 2 pigs; three red birds
    # the first pig: kind 2 (pig), type 4 (small), shape "pig", at (15, 1.25) x 40 px per unit (21 x 12 units
    # in 840 x 480), y down; a small pig's radius is 0.25 units: 20 x 20 px
    assert obs["objects"][3].tolist() == [2, 4, len(BLOCKS) + 1, 600, 430, 0, 20, 20]
    assert obs["objects"][:3, 0].tolist() == [1, 1, 1] and not obs["objects"][5:].any()
    rewards, terminated = [], False
    while not terminated:
        obs, reward, terminated, truncated, info = env.step(np.array([-1.2, 1.0, 0.0], np.float32))  # into the ground
        rewards.append(reward)
    assert len(rewards) == 3 and info["state"] == "LOST" and sum(rewards) == info["score"]


def test_the_tap_is_a_fraction_of_the_flight_and_bad_levels_are_named():
    """Flight time to the reference height: 2 v sin(phi) units of 815 ms; the tap clock
    starts pullback_ms = 0.4 * 815 / v before the reference point (docs/vision.md, section 6)."""
    from arena.vision import planner_model as pm

    env = AngryBirdsEnv()
    theta = math.radians(45)
    phi = pm.flight_angle(theta)
    v = pm.speed(phi)
    shot = env.shot([theta, 1.0, 0.5])
    assert shot.t2 == round(0.4 * 815 / v + 0.5 * 815 * 2 * v * math.sin(phi))
    with pytest.raises(ValueError, match="pack 'tutorial' has 7 levels: no index 9"):
        AngryBirdsEnv(index=9)
