"""Adapters both ways between ``rl`` domains and Gymnasium.

``DomainEnv`` exposes a Domain as a ``gymnasium.Env`` (it passes
``gymnasium.utils.env_checker.check_env``), ``GymDomain`` wraps a Gymnasium env with a
discrete action space as a Domain, and ``DOMAIN_IDS`` names every bundled domain's
Gymnasium id (``arena.envs`` registers them with the project's other environments):

    >>> env = DomainEnv(factory=DOMAIN_IDS["arena/BoyanChain13-v0"])
    >>> env.reset(seed=0)[0]
    12
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from arena.rl.core import Step

# id -> factory 'module:callable'; every domain applies its own time limit (truncation)
DOMAIN_IDS: dict[str, str] = {
    "arena/MountainCarThesis-v0": "arena.rl.domains.mountain_car:thesis_car",
    "arena/MountainCar-v0": "arena.rl.domains.mountain_car:gymnasium_car",
    "arena/InvertedPendulum-v0": "arena.rl.domains.pendulum:InvertedPendulum",
    "arena/BoyanChain13-v0": "arena.rl.domains.boyan:chain13",
    "arena/BoyanChain98-v0": "arena.rl.domains.boyan:chain98",
    "arena/PuddleWorld-v0": "arena.rl.domains.puddle:PuddleWorld",
}


def _load(path: str) -> Callable[[], Any]:
    module, name = path.split(":")
    return getattr(importlib.import_module(module), name)


class DomainEnv(gymnasium.Env):
    """A Domain seen as a Gymnasium environment (Discrete actions; Box or Discrete states)."""

    metadata = {"render_modes": []}

    def __init__(self, domain: Any = None, *, factory: str | None = None):
        if domain is None:
            if factory is None:
                raise ValueError("DomainEnv needs a domain or a factory path 'module:name'")
            domain = _load(factory)()
        self.domain = domain
        self.action_space = spaces.Discrete(domain.n_actions)
        if domain.n_states is not None:
            self.observation_space = spaces.Discrete(domain.n_states)
        else:
            self.observation_space = spaces.Box(
                np.asarray(domain.low, np.float64), np.asarray(domain.high, np.float64), dtype=np.float64
            )

    def _obs(self, state):
        return int(state) if self.domain.n_states is not None else np.asarray(state, dtype=np.float64)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is None and not hasattr(self.domain, "rng"):
            seed = int(self.np_random.integers(2**31))
        state = (options or {}).get("state")
        return self._obs(self.domain.reset(seed=seed, state=state)), {}

    def step(self, action):
        if not self.action_space.contains(action):
            raise ValueError(f"action {action!r} is not in {self.action_space}")
        step = self.domain.step(int(action))
        return self._obs(step.state), float(step.reward), bool(step.terminated), bool(step.truncated), {}


class GymDomain:
    """A Gymnasium env with a ``Discrete`` action space seen as a Domain."""

    def __init__(self, env: gymnasium.Env, gamma: float = 0.99):
        if not isinstance(env.action_space, spaces.Discrete):
            raise ValueError(f"GymDomain needs a Discrete action space, got {env.action_space}")
        self.env, self.gamma = env, gamma
        self.n_actions = int(env.action_space.n)
        obs = env.observation_space
        self.n_states: int | None  # None for a continuous (Box) observation
        if isinstance(obs, spaces.Discrete):
            self.n_states = int(obs.n)
            self.low, self.high = np.zeros(1), np.array([obs.n - 1.0])
        elif isinstance(obs, spaces.Box):
            self.n_states = None
            self.low, self.high = obs.low.astype(float).ravel(), obs.high.astype(float).ravel()
        else:
            raise ValueError(f"GymDomain needs a Discrete or Box observation space, got {obs}")

    def _state(self, obs):
        return int(obs) if self.n_states is not None else np.asarray(obs, dtype=float).ravel()

    def reset(self, seed: int | None = None, state=None):
        options = None if state is None else {"state": state}
        obs, _ = self.env.reset(seed=seed, options=options)
        return self._state(obs)

    def step(self, action: int) -> Step:
        obs, reward, terminated, truncated, _ = self.env.step(action)
        return Step(self._state(obs), float(reward), bool(terminated), bool(truncated))
