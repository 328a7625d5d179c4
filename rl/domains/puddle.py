"""Puddle world (Sutton 1996, RL-Glue's version; thesis Sec. 3.3.1).

The state is a point of [0, 1]^2; actions 0..3 move 0.05 up, down, right, left plus
Gaussian noise (sigma 0.01 per coordinate), clipped to the square. The episode ends at
the top-right corner (x + y >= 1.9). Reward -1 per step, and inside a puddle (radius
0.1 around the segments (0.1, 0.75)-(0.45, 0.75) and (0.45, 0.4)-(0.45, 0.8)) an extra
-400 (0.1 - distance to the segment) per puddle, so at most -40 more per puddle.
Starts are uniform outside the goal.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from arena.rl.core import EpisodeMixin, Step

MOVES = np.array([[0.0, 1.0], [0.0, -1.0], [1.0, 0.0], [-1.0, 0.0]])  # up, down, right, left


@dataclass(frozen=True)
class PuddleConfig:
    step_size: float = 0.05
    noise: float = 0.01
    goal: float = 1.9  # x + y >= goal ends the episode
    radius: float = 0.1
    penalty: float = 400.0
    puddles: tuple[tuple[tuple[float, float], tuple[float, float]], ...] = (
        ((0.1, 0.75), (0.45, 0.75)),
        ((0.45, 0.4), (0.45, 0.8)),
    )
    max_steps: int = 1000
    gamma: float = 0.999


def segment_distance(p: np.ndarray, a, b) -> float:
    """Euclidean distance from point ``p`` to the segment [a, b]."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    ab = b - a
    t = np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + t * ab)))


def puddle_penalty(p: np.ndarray, c: PuddleConfig = PuddleConfig()) -> float:
    """The (non-positive) puddle part of the reward at ``p``."""
    return -sum(c.penalty * max(0.0, c.radius - segment_distance(p, a, b)) for a, b in c.puddles)


class PuddleWorld(EpisodeMixin):
    """The puddle world as a Domain."""

    n_actions = 4
    n_states = None

    def __init__(self, config: PuddleConfig = PuddleConfig()):
        self.config = config
        self.gamma, self.max_steps = config.gamma, config.max_steps
        self.low, self.high = np.zeros(2), np.ones(2)
        self.state = np.zeros(2)

    def reset(self, seed: int | None = None, state=None) -> np.ndarray:
        self._seed(seed)
        if state is not None:
            self.state = np.array(state, dtype=float)
        else:
            while True:
                self.state = self.rng.uniform(0.0, 1.0, size=2)
                if self.state.sum() < self.config.goal:
                    break
        return self.state.copy()

    def step(self, action: int) -> Step:
        c = self.config
        move = c.step_size * MOVES[action]
        if c.noise:
            move = move + self.rng.normal(0.0, c.noise, size=2)
        self.state = np.clip(self.state + move, 0.0, 1.0)
        terminated = bool(self.state.sum() >= c.goal)
        reward = -1.0 + puddle_penalty(self.state, c)
        return Step(self.state.copy(), reward, terminated, self._tick() and not terminated)
