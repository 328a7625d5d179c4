"""Boyan's chain (Boyan 2002; thesis Sec. 3.3.1), 13 or 98 states.

States are numbered N-1, ..., 0; an episode starts at N-1 and 0 is terminal. From
s >= 2 the agent moves to s-1 (action 0) or s-2 (action 1) with reward -3; from 1 it
moves to 0 with reward -2 (either action). Under the uniform policy the values are
exactly V(s) = -2 s with gamma = 1.

The thesis words the last two transitions differently (2 -> 1 with reward -2 and
1 -> 0 with reward 0, so V(s) = -2 s + 2 for s >= 2): ``BoyanChain(13, thesis=True)``.

    >>> chain = BoyanChain(13)
    >>> [round(v) for v in chain.true_values()[:4]]
    [0, -2, -4, -6]
"""

from __future__ import annotations

import numpy as np

from arena.rl.core import EpisodeMixin, Step
from arena.rl.domains.mdp import FiniteMDP


class BoyanChain(EpisodeMixin):
    """The chain as a Domain with two actions: step one state down or two."""

    n_actions = 2

    def __init__(self, n_states: int = 13, *, thesis: bool = False, gamma: float = 1.0, max_steps: int | None = None):
        if n_states < 3:
            raise ValueError(f"Boyan's chain needs at least 3 states, got {n_states}")
        self.n_states, self.thesis, self.gamma, self.max_steps = n_states, thesis, gamma, max_steps
        self.low, self.high = np.zeros(1), np.array([n_states - 1.0])
        self.state = n_states - 1

    def successor(self, s: int, action: int) -> tuple[int, float]:
        """The (next state, reward) of ``action`` at ``s`` (the chain is deterministic given the action)."""
        if s <= 0:
            raise ValueError("state 0 is terminal")
        if s == 1:
            return 0, (0.0 if self.thesis else -2.0)
        if s == 2 and self.thesis:
            return 1, -2.0
        return s - 1 - int(action), -3.0

    def reset(self, seed: int | None = None, state: int | None = None) -> int:
        self._seed(seed)
        self.state = self.n_states - 1 if state is None else int(state)
        return self.state

    def step(self, action: int) -> Step:
        self.state, reward = self.successor(self.state, action)
        terminated = self.state == 0
        return Step(self.state, reward, terminated, self._tick() and not terminated)

    def to_mdp(self) -> FiniteMDP:
        """The tables P[a, s, s'], R[s, a]; state 0 absorbing with reward 0."""
        n = self.n_states
        P, R = np.zeros((2, n, n)), np.zeros((n, 2))
        P[:, 0, 0] = 1.0
        for s in range(1, n):
            for a in range(2):
                s2, r = self.successor(s, a)
                P[a, s, s2], R[s, a] = 1.0, r
        start = np.zeros(n)
        start[n - 1] = 1.0
        return FiniteMDP(P, R, self.gamma, start=start, terminal=frozenset({0}))

    def true_values(self) -> np.ndarray:
        """V(s) of the uniform policy, solved from the Bellman equation (Eq. 1.4.1)."""
        mdp = self.to_mdp()
        P = mdp.P.mean(axis=0)[1:, 1:]
        r = mdp.R.mean(axis=1)[1:]
        return np.concatenate([[0.0], np.linalg.solve(np.eye(self.n_states - 1) - self.gamma * P, r)])


def spike_features(n_states: int = 13, n_features: int = 4) -> np.ndarray:
    """Boyan's piecewise-linear "spike" features: a (n_states x n_features) table.

    The features are hat functions centred on ``n_features`` equally spaced states from
    N-1 down to 0; on the 13-state chain (centres 12, 8, 4, 0) they represent V(s) = -2 s
    exactly with weights (-24, -16, -8, 0).
    """
    centres = np.linspace(n_states - 1, 0, n_features)
    width = centres[0] - centres[1]
    s = np.arange(n_states)[:, None]
    return np.clip(1.0 - np.abs(s - centres[None, :]) / width, 0.0, 1.0)


def chain13() -> BoyanChain:
    return BoyanChain(13, max_steps=1000)


def chain98() -> BoyanChain:
    return BoyanChain(98, max_steps=1000)
