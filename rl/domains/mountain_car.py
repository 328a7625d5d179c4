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

import math
from dataclasses import dataclass

import numpy as np

from rl.core import EpisodeMixin, Step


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
            self.state = np.array([self.rng.uniform(MIN_POSITION, GOAL_POSITION), self.rng.uniform(-MAX_SPEED, MAX_SPEED)])
        else:
            self.state = np.array([self.rng.uniform(-0.6, -0.4), 0.0])
        return self.state.copy()

    def step(self, action: int) -> Step:
        p, u = self.state
        a = float(action) - 1.0
        if self.config.action_noise:
            a += self.rng.uniform(-self.config.action_noise, self.config.action_noise)
        u = min(max(u + FORCE * a - GRAVITY * math.cos(3.0 * p), -MAX_SPEED), MAX_SPEED)
        p = min(max(p + u, MIN_POSITION), self.config.max_position)
        if p == MIN_POSITION and u < 0:  # the car stops at the left wall
            u = 0.0
        goal_velocity = self.config.goal_velocity
        terminated = p >= GOAL_POSITION and (goal_velocity is None or u >= goal_velocity)
        self.state = np.array([p, u])
        reward = self.config.goal_reward if terminated else -1.0
        return Step(self.state.copy(), reward, terminated, self._tick() and not terminated)


def thesis_car() -> MountainCar:
    return MountainCar(THESIS)


def gymnasium_car() -> MountainCar:
    return MountainCar(GYMNASIUM)
