"""Finite MDPs given by their tables, the input of dynamic programming (thesis Sec. 1.4.1).

``P[a, s, s']`` is the transition kernel P(s' | s, a) and ``R[s, a]`` the expected
immediate reward R(s, a). A finite MDP is also a ``Domain`` (it can be played), with
an optional set of absorbing ``terminal`` states that end an episode.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from arena.rl.core import EpisodeMixin, Step


@dataclass
class FiniteMDP(EpisodeMixin):
    """M = {S, A, P, R, gamma} with tables ``P`` (A x S x S) and ``R`` (S x A)."""

    P: np.ndarray
    R: np.ndarray
    gamma: float
    start: np.ndarray | None = None  # start distribution; uniform over non-terminals if None
    terminal: frozenset[int] = field(default_factory=frozenset)
    max_steps: int | None = 1000

    def __post_init__(self) -> None:
        self.P = np.asarray(self.P, dtype=float)
        self.R = np.asarray(self.R, dtype=float)
        n_actions, n_states, n_next = self.P.shape
        if n_states != n_next or self.R.shape != (n_states, n_actions):
            raise ValueError(f"P must be (A, S, S) and R (S, A); got P {self.P.shape}, R {self.R.shape}")
        if not np.allclose(self.P.sum(axis=2), 1.0):
            raise ValueError("every row P[a, s, :] must sum to 1")
        self.n_actions, self.n_states = n_actions, n_states
        self.low, self.high = np.zeros(1), np.array([n_states - 1.0])
        self.state = 0

    def reset(self, seed: int | None = None, state: int | None = None) -> int:
        self._seed(seed)
        if state is None:
            start = self.start
            if start is None:
                start = np.array([s not in self.terminal for s in range(self.n_states)], dtype=float)
            state = int(self.rng.choice(self.n_states, p=start / start.sum()))
        self.state = int(state)
        return self.state

    def step(self, action: int) -> Step:
        s = self.state
        self.state = int(self.rng.choice(self.n_states, p=self.P[action, s]))
        terminated = self.state in self.terminal
        return Step(self.state, float(self.R[s, action]), terminated, self._tick() and not terminated)


def random_mdp(n_states: int, n_actions: int, gamma: float, seed: int, *, branching: int | None = None) -> FiniteMDP:
    """A random dense (or ``branching``-sparse) MDP with rewards in [-1, 1]."""
    rng = np.random.default_rng(seed)
    P = rng.random((n_actions, n_states, n_states))
    if branching is not None:
        for a in range(n_actions):
            for s in range(n_states):
                keep = rng.choice(n_states, size=branching, replace=False)
                mask = np.zeros(n_states, bool)
                mask[keep] = True
                P[a, s, ~mask] = 0.0
    P /= P.sum(axis=2, keepdims=True)
    R = rng.uniform(-1.0, 1.0, size=(n_states, n_actions))
    return FiniteMDP(P, R, gamma)
