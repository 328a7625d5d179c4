"""Agents around the online kernel models (GPTD, RVMTD): evaluation and SARSA-style control.

An *engine* is a ``GPTD`` or ``RVMTD`` object: ``start(x)``, ``transition(r, x', terminated)``,
``end_truncated()``, ``value(x)``. ``KernelEvaluation`` feeds it states visited by a
fixed policy (value of V^pi); ``KernelSarsa`` feeds it state-action points
(s, a) and acts epsilon-greedily on Q(s, a) = value((s, a)) (Sec. 2.2.4): on-policy, the
transitions are between consecutive state-action pairs.

    >>> from arena.rl.core import run_episode
    >>> from arena.rl.domains import BoyanChain
    >>> from arena.rl.kernels import DeltaKernel
    >>> from arena.rl.gptd import GPTD, GPTDConfig
    >>> agent = KernelEvaluation(GPTD(DeltaKernel(), GPTDConfig(nu=0.1, sigma2=0.1, gamma=1.0)), n_actions=2, seed=0)
    >>> for _ in range(200):
    ...     _ = run_episode(BoyanChain(13), agent)
    >>> bool(abs(agent.value(12) + 24) < 2)
    True
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from arena.rl.core import EpsilonGreedy, State, Transition, epsilon_greedy
from arena.rl.kernels import as_point, sa_point


class KernelEvaluation:
    """Policy evaluation of ``policy`` (uniform when None) with a kernel engine over states."""

    def __init__(
        self, engine: Any, *, policy: Callable[[State], int] | None = None, n_actions: int = 2, seed: int | None = None
    ):
        self.engine, self.policy, self.n_actions = engine, policy, n_actions
        self.rng = np.random.default_rng(seed)

    def value(self, state: State) -> float:
        return self.engine.value(as_point(state))

    def act(self, state: State) -> int:
        return self.policy(state) if self.policy else int(self.rng.integers(self.n_actions))

    greedy = act

    def observe(self, t: Transition) -> None:
        if not self.engine.in_episode:
            self.engine.start(as_point(t.state))
        self.engine.transition(t.reward, None if t.terminated else as_point(t.next_state), t.terminated)
        if t.truncated and not t.terminated:
            self.engine.end_truncated()


class KernelSarsa(EpsilonGreedy):
    """Control (Sec. 2.2.4): the engine learns Q over (s, a); epsilon-greedy behaviour.

    ``epsilon`` is multiplied by ``epsilon_decay`` after every episode ("slowly
    decreasing epsilon toward zero", Sec. 2.3).
    """

    def __init__(
        self, engine: Any, n_actions: int, *, epsilon: float = 0.1, epsilon_decay: float = 1.0, seed: int | None = None
    ):
        self.engine, self.n_actions = engine, n_actions
        self.epsilon, self.epsilon_decay = epsilon, epsilon_decay
        self.rng = np.random.default_rng(seed)
        self._next_action: int | None = None
        self.episodes = 0

    def q_values(self, state: State) -> np.ndarray:
        return np.array([self.engine.value(sa_point(state, a)) for a in range(self.n_actions)])

    def observe(self, t: Transition) -> None:
        if not self.engine.in_episode:
            self.engine.start(sa_point(t.state, t.action))
        if t.terminated:
            self.engine.transition(t.reward, None, True)
        else:
            a_next = epsilon_greedy(self.q_values(t.next_state), self.epsilon, self.rng)
            self.engine.transition(t.reward, sa_point(t.next_state, a_next), False)
            self._next_action = None if t.truncated else a_next
        if t.done:
            if not t.terminated:
                self.engine.end_truncated()
            self.episodes += 1
            self.epsilon *= self.epsilon_decay
