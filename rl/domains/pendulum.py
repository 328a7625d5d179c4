"""The inverted pendulum on a cart of Lagoudakis & Parr (2003), LSPI's benchmark.

State (theta, theta_dot); actions 0, 1, 2 push with -50, 0, +50 N, plus uniform noise
in [-10, 10] N. The dynamics (integrated with RK4 over the 0.1 s step):

    theta_ddot = (g sin(theta) - alpha m l theta_dot^2 sin(2 theta) / 2 - alpha cos(theta) u)
                 / (4 l / 3 - alpha m l cos^2(theta)),   alpha = 1 / (m + M)

with g = 9.8, m = 2.0, M = 8.0, l = 0.5. Reward 0 per step and -1 when |theta| >= pi/2,
which ends the episode; 3000 steps count as balanced (truncation). gamma = 0.95.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from arena.rl.core import EpisodeMixin, Step, check_batch, uniform_noise
from arena.rl.domains.ops import SCALAR

MAX_THETA_DOT = 30.0


@dataclass(frozen=True)
class PendulumConfig:
    g: float = 9.8
    m: float = 2.0  # pendulum mass
    M: float = 8.0  # cart mass
    l: float = 0.5  # noqa: E741 (the half length: the thesis' l)
    dt: float = 0.1
    substeps: int = 10  # RK4 steps inside one 0.1 s step
    forces: tuple[float, ...] = (-50.0, 0.0, 50.0)
    force_noise: float = 10.0
    start_noise: float = 0.1  # start theta, theta_dot ~ U[-start_noise, start_noise]
    max_steps: int = 3000
    gamma: float = 0.95


def angular_acceleration(theta, theta_dot, u, c: PendulumConfig = PendulumConfig(), xp=SCALAR):
    """theta_ddot of Lagoudakis & Parr's pendulum under the horizontal force ``u``.

    Floats with ``xp=SCALAR`` (the default), or arrays of N states with ``xp=numpy``."""
    alpha = 1.0 / (c.m + c.M)
    num = c.g * xp.sin(theta) - alpha * c.m * c.l * theta_dot**2 * xp.sin(2 * theta) / 2 - alpha * xp.cos(theta) * u
    return num / (4 * c.l / 3 - alpha * c.m * c.l * xp.cos(theta) ** 2)


def rk4_step(theta, theta_dot, u, h: float, c: PendulumConfig, xp=SCALAR):
    """One classical Runge-Kutta step of (theta, theta_dot)' = (theta_dot, theta_ddot) (floats or arrays)."""
    k1 = (theta_dot, angular_acceleration(theta, theta_dot, u, c, xp))
    k2 = (theta_dot + h / 2 * k1[1], angular_acceleration(theta + h / 2 * k1[0], theta_dot + h / 2 * k1[1], u, c, xp))
    k3 = (theta_dot + h / 2 * k2[1], angular_acceleration(theta + h / 2 * k2[0], theta_dot + h / 2 * k2[1], u, c, xp))
    k4 = (theta_dot + h * k3[1], angular_acceleration(theta + h * k3[0], theta_dot + h * k3[1], u, c, xp))
    return (
        theta + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]),
        theta_dot + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]),
    )


def integrate(theta, theta_dot, u, c: PendulumConfig, xp=SCALAR):
    """The state after one time step ``c.dt`` under the constant force ``u``: ``c.substeps`` RK4 steps."""
    h = c.dt / c.substeps
    for _ in range(c.substeps):
        theta, theta_dot = rk4_step(theta, theta_dot, u, h, c, xp)
    return theta, theta_dot


def fallen(theta):
    """|theta| >= pi/2: the pendulum has fallen (reward -1, the episode ends); floats or arrays."""
    return abs(theta) >= math.pi / 2


class InvertedPendulum(EpisodeMixin):
    """The pendulum as a Domain."""

    n_actions = 3
    n_states = None

    def __init__(self, config: PendulumConfig = PendulumConfig()):
        self.config = config
        self.gamma, self.max_steps = config.gamma, config.max_steps
        # |theta_dot| stays far below 30 rad/s before the pendulum falls (about 13.5 from
        # any start with |theta_dot| <= 10 under full force)
        self.low = np.array([-math.pi, -MAX_THETA_DOT])
        self.high = np.array([math.pi, MAX_THETA_DOT])
        self.state = np.zeros(2)

    def reset(self, seed: int | None = None, state=None) -> np.ndarray:
        self._seed(seed)
        w = self.config.start_noise
        self.state = np.array(state, dtype=float) if state is not None else self.rng.uniform(-w, w, size=2)
        return self.state.copy()

    def step(self, action: int) -> Step:
        c = self.config
        u = c.forces[action] + (self.rng.uniform(-c.force_noise, c.force_noise) if c.force_noise else 0.0)
        theta, theta_dot = integrate(float(self.state[0]), float(self.state[1]), u, c)
        self.state = np.array([theta, theta_dot])
        down = fallen(theta)
        return Step(self.state.copy(), -1.0 if down else 0.0, down, self._tick() and not down)

    # batched: N independent episodes at once (rl.core.BatchDomain), the same formulas and draws

    def start_states(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """``n`` start states (N x 2), each theta, theta_dot ~ U[-start_noise, start_noise] as in ``reset``."""
        w = self.config.start_noise
        return rng.uniform(-w, w, size=(n, 2))

    def step_batch(
        self, states: np.ndarray, actions: np.ndarray, rng: np.random.Generator, noise: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One step of every row of ``states`` (N x 2) under ``actions`` (N): (next states, rewards,
        terminated). The force noise is drawn from ``rng`` as in ``step`` unless given as ``noise`` (N)."""
        c = self.config
        states, actions = check_batch("InvertedPendulum.step_batch", states, actions, 2, self.n_actions)
        if noise is None:
            noise = uniform_noise(rng, c.force_noise, len(actions))
        u = np.asarray(c.forces)[actions] + noise
        theta, theta_dot = integrate(states[:, 0], states[:, 1], u, c, np)
        down = fallen(theta)
        return np.column_stack([theta, theta_dot]), np.where(down, -1.0, 0.0), down
