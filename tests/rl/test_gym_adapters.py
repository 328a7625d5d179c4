"""Gymnasium adapters: wrapping works both ways (every registered domain passes
check_env in tests/arena/test_envs.py, with the project's other environments)."""

import gymnasium
import numpy as np
import pytest

import arena.envs  # noqa: F401  (registers the arena/... ids)
from arena.rl.core import Domain, run_episode, uniform_policy
from arena.rl.domains import GYMNASIUM, BoyanChain, MountainCar
from arena.rl.gym_adapters import DomainEnv, GymDomain


def test_arena_mountain_car_equals_gymnasiums_step_for_step():
    ours = gymnasium.make("arena/MountainCar-v0")
    theirs = gymnasium.make("MountainCar-v0")
    rng = np.random.default_rng(0)
    for episode in range(3):
        start = np.array([rng.uniform(-0.6, -0.4), 0.0])
        obs, _ = ours.reset(seed=episode, options={"state": start})
        theirs.reset(seed=episode)
        theirs.unwrapped.state = start.copy()
        for t in range(200):
            a = int(rng.integers(3))
            o1, r1, term1, trunc1, _ = ours.step(a)
            o2, r2, term2, trunc2, _ = theirs.step(a)
            assert o1 == pytest.approx(o2, abs=1e-6)
            assert (r1, term1, trunc1) == (r2, term2, trunc2)
            if term1 or trunc1:
                break
        assert t == 199 or term1


def test_gym_domain_wraps_a_gymnasium_env():
    domain = GymDomain(gymnasium.make("FrozenLake-v1"), gamma=0.95)
    assert isinstance(domain, Domain) and domain.n_states == 16 and domain.n_actions == 4
    result = run_episode(domain, uniform_policy(4, seed=0), seed=0)
    assert result.steps >= 1
    car = GymDomain(gymnasium.make("MountainCar-v0"))
    assert car.n_states is None and car.low.tolist() == pytest.approx([-1.2, -0.07])
    assert run_episode(car, lambda s: 1, seed=0).steps == 200


def test_round_trip_keeps_the_trajectory():
    direct = run_episode(BoyanChain(13), uniform_policy(2, seed=3), seed=1)
    wrapped = run_episode(GymDomain(DomainEnv(BoyanChain(13)), gamma=1.0), uniform_policy(2, seed=3), seed=1)
    assert direct == wrapped
    env = DomainEnv(MountainCar(GYMNASIUM))
    with pytest.raises(ValueError, match="not in Discrete"):
        env.reset(seed=0) and env.step(7)
