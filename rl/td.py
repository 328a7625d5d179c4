"""Temporal-difference learning with linear function approximation (thesis Secs. 1.3.1, 1.4.2).

Tabular methods are the special case ``OneHot`` features. Every class here is an
``Agent``: ``act`` (behaviour), ``observe`` (one TD update), ``greedy``.

- ``TDLambda``: policy evaluation, Eqs. 1.3.1, 1.3.4, 1.3.5, accumulating or
  replacing eligibility traces.
- ``SarsaLambda``: on-policy control with traces over phi(s, a).
- ``QLearning``: off-policy control, the gradient-descent rule of Eq. 1.4.4.
- ``WatkinsQLambda``: Q-learning with traces cut after exploratory actions.

    >>> from arena.rl.core import run_episode
    >>> from arena.rl.domains import BoyanChain
    >>> from arena.rl.features import OneHot
    >>> chain = BoyanChain(13)
    >>> td = TDLambda(OneHot(13), TDConfig(alpha=0.1, lam=0.5, gamma=1.0), seed=0)
    >>> for _ in range(300):
    ...     _ = run_episode(chain, td)
    >>> bool(abs(td.value(12) + 24) < 3)
    True
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from arena.rl.core import EpsilonGreedy, State, Transition, epsilon_greedy
from arena.rl.features import FeatureMap, StateAction


@dataclass
class TDConfig:
    """Hyper-parameters of the TD family.

    ``alpha`` is the learning rate eta of Eq. 1.3.2; with ``alpha_decay = N0`` it follows
    Boyan's schedule eta_k = alpha (N0 + 1) / (N0 + k) over episodes k, which meets the
    Robbins-Monro conditions (Eq. 1.3.3). ``lam`` is the trace decay lambda of Eq. 1.3.4.
    """

    alpha: float = 0.1
    lam: float = 0.0
    gamma: float = 0.99
    trace: str = "accumulating"  # or "replacing"
    alpha_decay: float | None = None
    epsilon: float = 0.1  # control: epsilon-greedy exploration
    epsilon_decay: float = 1.0  # control: epsilon <- epsilon * decay after every episode


def decay_trace(e: np.ndarray, phi: np.ndarray, gamma_lambda: float, kind: str) -> np.ndarray:
    """Eq. 1.3.4, e <- gamma lambda e + phi; replacing traces take max(gamma lambda e, phi) instead.

    With binary features the replacing form sets the active components to 1.
    """
    if kind == "accumulating":
        return gamma_lambda * e + phi
    if kind == "replacing":
        return np.maximum(gamma_lambda * e, phi)
    raise ValueError(f"trace must be 'accumulating' or 'replacing', got {kind!r}")


def td_error(reward: float, v: float, v_next: float, gamma: float, terminated: bool) -> float:
    """Eq. 1.3.1: delta = r + gamma V(s') - V(s), with V(s') = 0 at an absorbing state."""
    return reward + (0.0 if terminated else gamma * v_next) - v


class _Linear:
    """Shared bookkeeping: weights, trace, the learning-rate schedule, a generator."""

    def __init__(self, dim: int, config: TDConfig, seed: int | None):
        self.config = config
        self.w = np.zeros(dim)
        self.e = np.zeros(dim)
        self.episodes = 0
        self.rng = np.random.default_rng(seed)

    @property
    def alpha(self) -> float:
        c = self.config
        if c.alpha_decay is None:
            return c.alpha
        return c.alpha * (c.alpha_decay + 1) / (c.alpha_decay + self.episodes + 1)

    def _end_of_transition(self, t: Transition) -> None:
        if t.done:
            self.e[:] = 0.0
            self.episodes += 1


class TDLambda(_Linear):
    """TD(lambda) evaluation of ``policy`` (uniform over ``n_actions`` when not given)."""

    def __init__(
        self,
        features: FeatureMap,
        config: TDConfig = TDConfig(),
        *,
        policy: Callable[[State], int] | None = None,
        n_actions: int = 2,
        seed: int | None = None,
    ):
        super().__init__(features.dim, config, seed)
        self.phi, self.n_actions = features, n_actions
        self.policy = policy

    def value(self, state: State) -> float:
        """V(s) = phi(s)^T w (Eq. 1.2.6)."""
        return float(self.phi(state) @ self.w)

    def act(self, state: State) -> int:
        return self.policy(state) if self.policy else int(self.rng.integers(self.n_actions))

    greedy = act

    def observe(self, t: Transition) -> None:
        c = self.config
        phi = self.phi(t.state)
        delta = td_error(t.reward, phi @ self.w, self.phi(t.next_state) @ self.w, c.gamma, t.terminated)
        self.e = decay_trace(self.e, phi, c.gamma * c.lam, c.trace)  # Eq. 1.3.4
        self.w += self.alpha * delta * self.e  # Eq. 1.3.5
        self._end_of_transition(t)


class _LinearQ(EpsilonGreedy, _Linear):
    """Q(s, a) = phi(s, a)^T w (Eq. 1.4.3) with epsilon-greedy behaviour."""

    def __init__(self, features: StateAction, config: TDConfig = TDConfig(), seed: int | None = None):
        super().__init__(features.dim, config, seed)
        self.phi = features
        self.n_actions = features.n_actions
        self.epsilon = config.epsilon
        self._next_action: int | None = None

    def q_values(self, state: State) -> np.ndarray:
        return self.phi.q_values(state, self.w)

    def _end_of_transition(self, t: Transition) -> None:
        if t.done:
            self._next_action = None
            self.epsilon *= self.config.epsilon_decay
        super()._end_of_transition(t)


class SarsaLambda(_LinearQ):
    """SARSA(lambda): delta = r + gamma Q(s', a') - Q(s, a) with a' the next behaviour action."""

    def observe(self, t: Transition) -> None:
        c = self.config
        phi = self.phi(t.state, t.action)
        delta = td_error(t.reward, phi @ self.w, self.sarsa_next_value(t), c.gamma, t.terminated)
        self.e = decay_trace(self.e, phi, c.gamma * c.lam, c.trace)
        self.w += self.alpha * delta * self.e
        self._end_of_transition(t)


class QLearning(_LinearQ):
    """Q-learning, Eq. 1.4.4: w <- w + eta (r + gamma max_a Q(s', a) - Q(s, a)) phi(s, a)."""

    def observe(self, t: Transition) -> None:
        phi = self.phi(t.state, t.action)
        delta = td_error(t.reward, phi @ self.w, self.q_values(t.next_state).max(), self.config.gamma, t.terminated)
        self.w += self.alpha * delta * phi
        self._end_of_transition(t)


class WatkinsQLambda(_LinearQ):
    """Watkins' Q(lambda): the Q-learning target, traces decayed while a' is greedy, cut otherwise."""

    def observe(self, t: Transition) -> None:
        c = self.config
        phi = self.phi(t.state, t.action)
        q_next_all = self.q_values(t.next_state)
        delta = td_error(t.reward, phi @ self.w, q_next_all.max(), c.gamma, t.terminated)
        self.e = decay_trace(self.e, phi, 1.0, c.trace)  # the decay (or cut) happened after the last step
        self.w += self.alpha * delta * self.e
        if not t.done:
            self._next_action = epsilon_greedy(q_next_all, self.epsilon, self.rng)
            greedy = q_next_all[self._next_action] == q_next_all.max()
            self.e = c.gamma * c.lam * self.e if greedy else np.zeros_like(self.e)
        self._end_of_transition(t)


class TabularSarsaLambda(EpsilonGreedy):
    """Tabular SARSA(lambda), thesis Eqs. 6.3.2-6.3.5 and Algorithm 6.1.

    Q is an ``(n_states, n_actions)`` table and e its eligibility trace. On each
    transition (s, a, r, s'), with a' drawn epsilon-greedily from Q(s', .):

    - delta = r + gamma Q(s', a') - Q(s, a) (Eq. 6.3.3; Q(s', a') = 0 when s' is absorbing),
    - the trace (Eq. 6.3.5): e(s, a) = 1, e(s, b) = 0 for b != a, every other entry
      decayed by gamma lambda (replacing traces with the other actions of s cleared,
      Singh & Sutton 1996); ``trace="accumulating"`` adds 1 instead,
    - Q <- Q + alpha delta e for all entries (Eqs. 6.3.2, 6.3.4),
    - after the update every other entry's trace decays by gamma lambda for the next step.

    A truncated episode bootstraps from max_a Q(s', a), as :class:`SarsaLambda` does.
    The trace is cleared at the end of an episode.

    >>> agent = TabularSarsaLambda(2, 2, TDConfig(alpha=0.5, gamma=1.0, lam=0.0, epsilon=0.0), seed=0)
    >>> agent.observe(Transition(0, 1, 1.0, 1, terminated=True))
    >>> agent.q.tolist()
    [[0.0, 0.5], [0.0, 0.0]]
    """

    def __init__(
        self,
        n_states: int,
        n_actions: int,
        config: TDConfig = TDConfig(trace="replacing"),
        seed: int | None = None,
        q: np.ndarray | None = None,
    ):
        if config.trace not in ("replacing", "accumulating"):
            raise ValueError(f"trace must be 'accumulating' or 'replacing', got {config.trace!r}")
        self.config = config
        self.n_states, self.n_actions = n_states, n_actions
        self.q = np.zeros((n_states, n_actions)) if q is None else np.array(q, dtype=float)
        if self.q.shape != (n_states, n_actions):
            raise ValueError(f"a Q-table of shape {self.q.shape}, expected {(n_states, n_actions)}")
        self.e = np.zeros_like(self.q)
        self.epsilon = config.epsilon
        self.episodes = 0
        self.rng = np.random.default_rng(seed)
        self._next_action: int | None = None

    def q_values(self, state: State) -> np.ndarray:
        return self.q[int(state)]

    def observe(self, t: Transition) -> None:
        c = self.config
        s, a = int(t.state), int(t.action)
        delta = td_error(t.reward, self.q[s, a], self.sarsa_next_value(t), c.gamma, t.terminated)  # Eq. 6.3.3
        if c.trace == "replacing":  # Eq. 6.3.5
            self.e[s] = 0.0
            self.e[s, a] = 1.0
        else:
            self.e[s, a] += 1.0
        self.q += (c.alpha * delta) * self.e  # Eqs. 6.3.2, 6.3.4
        if t.done:
            self.e[:] = 0.0
            self._next_action = None
            self.episodes += 1
            self.epsilon *= c.epsilon_decay
        else:
            self.e *= c.gamma * c.lam
