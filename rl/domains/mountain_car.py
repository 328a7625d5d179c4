"""Mountain car (Sutton & Barto; thesis Sec. 2.3.1), in two named variants.

State (p, u): position in [-1.2, 0.5], velocity in [-0.07, 0.07]; actions 0, 1, 2
are reverse, zero and forward throttle (a = -1, 0, +1). One step:

    u <- clip(u + 0.001 a - 0.0025 cos(3 p), -0.07, 0.07);   p <- p + u

``THESIS``: uniform noise in [-0.2, 0.2] added to a, start uniform over the whole
state space, reward -1 per step and 0 on the step that reaches p >= 0.5, a 1000-step
cap, the car stops (u = 0) at the left wall p = -1.2.
``GYMNASIUM``: Gymnasium's MountainCar-v0 step for step (no noise, start
p ~ U[-0.6, -0.4], u = 0, reward -1 on every step, goal p >= 0.5 with u >= 0,
position clipped to [-1.2, 0.6], 200-step cap).

    >>> car = MountainCar(GYMNASIUM)
    >>> s = car.reset(state=(-0.5, 0.0))
    >>> car.step(2).state.round(6).tolist()
    [-0.499177, 0.000823]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from arena.rl.core import EpisodeMixin, Step, check_batch, uniform_noise
from arena.rl.domains.ops import SCALAR


@dataclass(frozen=True)
class MountainCarConfig:
    name: str
    action_noise: float  # half-width of the uniform noise added to a
    start: str  # "uniform" over the state space or "gymnasium"
    goal_reward: float  # reward of the step that reaches the goal
    max_steps: int
    max_position: float  # upper clip of the position
    goal_velocity: float | None  # None: any velocity at the goal
    gamma: float


THESIS = MountainCarConfig("thesis", 0.2, "uniform", 0.0, 1000, 0.5, None, 0.99)
GYMNASIUM = MountainCarConfig("gymnasium", 0.0, "gymnasium", -1.0, 200, 0.6, 0.0, 0.99)

MIN_POSITION, GOAL_POSITION, MAX_SPEED = -1.2, 0.5, 0.07
FORCE, GRAVITY = 0.001, 0.0025


def car_dynamics(p, u, a, config: MountainCarConfig, xp=SCALAR):
    """(p, u) after one step under the throttle ``a`` (noise included), with the velocity clip,
    the position clip and the stop at the left wall. Floats with ``xp=SCALAR`` (the default), or
    arrays of N states with ``xp=numpy``."""
    u = xp.clip(u + FORCE * a - GRAVITY * xp.cos(3.0 * p), -MAX_SPEED, MAX_SPEED)
    p = xp.clip(p + u, MIN_POSITION, config.max_position)
    u = xp.where((p == MIN_POSITION) & (u < 0), 0.0, u)  # the car stops at the left wall
    return p, u


def at_goal(p, u, config: MountainCarConfig):
    """p >= 0.5 (and u >= the goal velocity, if the variant has one): the episode ends; floats or arrays."""
    if config.goal_velocity is None:
        return p >= GOAL_POSITION
    return (p >= GOAL_POSITION) & (u >= config.goal_velocity)


class MountainCar(EpisodeMixin):
    """The car as a Domain; ``config`` picks the variant, ``gamma`` overrides its discount."""

    n_actions = 3
    n_states = None

    def __init__(self, config: MountainCarConfig = THESIS, *, gamma: float | None = None):
        self.config = config
        self.gamma = config.gamma if gamma is None else gamma
        self.max_steps = config.max_steps
        self.low = np.array([MIN_POSITION, -MAX_SPEED])
        self.high = np.array([max(GOAL_POSITION, config.max_position), MAX_SPEED])
        self.state = np.array([-0.5, 0.0])

    def reset(self, seed: int | None = None, state=None) -> np.ndarray:
        self._seed(seed)
        if state is not None:
            self.state = np.array(state, dtype=float)
        elif self.config.start == "uniform":
            self.state = np.array(
                [self.rng.uniform(MIN_POSITION, GOAL_POSITION), self.rng.uniform(-MAX_SPEED, MAX_SPEED)]
            )
        else:
            self.state = np.array([self.rng.uniform(-0.6, -0.4), 0.0])
        return self.state.copy()

    def step(self, action: int) -> Step:
        a = float(action) - 1.0
        if self.config.action_noise:
            a += self.rng.uniform(-self.config.action_noise, self.config.action_noise)
        p, u = car_dynamics(float(self.state[0]), float(self.state[1]), a, self.config)
        terminated = at_goal(p, u, self.config)
        self.state = np.array([p, u])
        reward = self.config.goal_reward if terminated else -1.0
        return Step(self.state.copy(), reward, terminated, self._tick() and not terminated)

    # batched: N independent episodes at once (rl.core.BatchDomain), the same formulas and draws

    def start_states(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """``n`` start states (N x 2) from the variant's start distribution, as in ``reset``."""
        if self.config.start == "uniform":
            return rng.uniform([MIN_POSITION, -MAX_SPEED], [GOAL_POSITION, MAX_SPEED], size=(n, 2))
        return np.column_stack([rng.uniform(-0.6, -0.4, size=n), np.zeros(n)])

    def step_batch(
        self, states: np.ndarray, actions: np.ndarray, rng: np.random.Generator, noise: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One step of every row of ``states`` (N x 2) under ``actions`` (N): (next states, rewards,
        terminated). The action noise is drawn from ``rng`` as in ``step`` unless given as ``noise`` (N)."""
        c = self.config
        states, actions = check_batch("MountainCar.step_batch", states, actions, 2, self.n_actions)
        if noise is None:
            noise = uniform_noise(rng, c.action_noise, len(actions))
        p, u = car_dynamics(states[:, 0], states[:, 1], actions - 1.0 + noise, c, np)
        terminated = at_goal(p, u, c)
        return np.column_stack([p, u]), np.where(terminated, c.goal_reward, -1.0), terminated


def thesis_car() -> MountainCar:
    return MountainCar(THESIS)


def gymnasium_car() -> MountainCar:
    return MountainCar(GYMNASIUM)
