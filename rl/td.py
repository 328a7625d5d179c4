"""Temporal-difference learning with linear function approximation (thesis Secs. 1.3.1, 1.4.2).

Tabular methods are the special case ``OneHot`` features. Every class here is an
``Agent``: ``act`` (behaviour), ``observe`` (one TD update), ``greedy``.

- ``TDLambda``: policy evaluation, Eqs. 1.3.1, 1.3.4, 1.3.5, accumulating or
  replacing eligibility traces.
- ``SarsaLambda``: on-policy control with traces over phi(s, a).
- ``QLearning``: off-policy control, the gradient-descent rule of Eq. 1.4.4.
- ``WatkinsQLambda``: Q-learning with traces cut after exploratory actions.
- ``TabularSarsaLambda``: tabular SARSA(lambda), Eqs. 6.3.2-6.3.5 (RL-PacMan's);
  ``ParallelTabularSarsaLambda``: N of its learners on one table, each with its own trace.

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


class ParallelTabularSarsaLambda:
    """N learners of ``learner`` (a :class:`TabularSarsaLambda`) on its one table, each with its
    own eligibility trace: N episodes played at once, one transition each a step.

    A step's deltas (Eq. 6.3.3) are all taken from the table as it was before the step, then
    Q <- Q + alpha sum_i delta_i e_i (Eqs. 6.3.2, 6.3.4): synchronous parallel learners, so
    the table differs from N episodes learned one after the other. Each learner's a' is drawn
    epsilon-greedily (ties at random) from that table too, with ``learner``'s generator; the
    episodes and epsilon's decay count every learner's episodes (``learner.episodes``).

    A trace is kept sparse: the (state, action) pairs its episode touched, in slots, with their
    values, so a step costs the pairs touched, not the table (a pair of the replacing trace's
    cleared actions stays at 0). Its values are Eq. 6.3.5's, as :class:`TabularSarsaLambda`'s
    dense trace, and it is cleared at the end of the learner's episode.

    >>> base = TabularSarsaLambda(2, 2, TDConfig(alpha=0.5, gamma=1.0, lam=0.0, epsilon=0.0), seed=0)
    >>> both = ParallelTabularSarsaLambda(base, 2)
    >>> both.observe(np.array([0, 1]), np.array([0, 0]), np.array([1, 1]), np.array([1.0, 3.0]),
    ...              np.array([1, 1]), np.array([True, True]), np.array([False, False]))
    >>> base.q.tolist(), base.episodes
    ([[0.0, 2.0], [0.0, 0.0]], 2)
    """

    def __init__(self, learner: TabularSarsaLambda, n: int):
        self.learner, self.n = learner, n
        self.pairs = learner.n_states * learner.n_actions
        self.slot = np.full((n, self.pairs), -1, np.int64)  # per learner and (s, a): its slot, -1 none
        self.pair = np.zeros((n, 16), np.int64)  # per learner and slot: the pair s * n_actions + a
        self.trace = np.zeros((n, 16))
        self.used = np.zeros(n, np.int64)
        self.next_action = np.full(n, -1, np.int64)  # SARSA's a', drawn while the last transition was learned

    def behaviour(self, states: np.ndarray) -> np.ndarray:
        """Epsilon-greedy actions for ``states`` from the shared table (exact ties at random)."""
        learner = self.learner
        q = learner.q[states]
        best = q == q.max(1, keepdims=True)
        actions = best.argmax(1)
        tied = np.flatnonzero(best.sum(1) > 1)
        if len(tied):
            actions[tied] = np.where(best[tied], learner.rng.random((len(tied), q.shape[1])), -1.0).argmax(1)
        if learner.epsilon > 0.0:
            explore = np.flatnonzero(learner.rng.random(len(states)) < learner.epsilon)
            actions[explore] = learner.rng.integers(q.shape[1], size=len(explore))
        return actions

    def act(self, learners: np.ndarray, states: np.ndarray) -> np.ndarray:
        """The actions of ``learners`` in ``states``: each one's a' if drawn, else a new draw."""
        actions = self.next_action[learners]
        fresh = actions < 0
        if fresh.any():
            actions[fresh] = self.behaviour(states[fresh])
        self.next_action[learners] = -1
        return actions

    def observe(
        self,
        learners: np.ndarray,
        states: np.ndarray,
        actions: np.ndarray,
        rewards: np.ndarray,
        next_states: np.ndarray,
        terminated: np.ndarray,
        truncated: np.ndarray,
    ) -> None:
        """One transition of each of ``learners`` (distinct), learned together (see the class)."""
        learner, c = self.learner, self.learner.config
        q = learner.q
        done = terminated | truncated
        v_next = np.zeros(len(learners))
        going = np.flatnonzero(~done)
        a_next = self.behaviour(next_states[going])
        v_next[going] = q[next_states[going], a_next]
        v_next[truncated] = q[next_states[truncated]].max(1)
        delta = rewards + np.where(terminated, 0.0, c.gamma * v_next) - q[states, actions]  # Eq. 6.3.3
        self._touch(learners, states, actions, c.trace == "replacing")
        width = int(self.used[learners].max())
        live = np.arange(width) < self.used[learners][:, None]
        pairs = self.pair[learners, :width][live]
        step = ((c.alpha * delta)[:, None] * self.trace[learners, :width])[live]
        np.add.at(q.reshape(-1), pairs, step)  # Eqs. 6.3.2, 6.3.4, every learner's trace
        self.trace[learners[going]] *= c.gamma * c.lam
        self.next_action[learners[going]] = a_next
        for i in learners[done].tolist():
            self.slot[i, self.pair[i, : self.used[i]]] = -1
            self.trace[i] = 0.0
            self.used[i] = 0
            learner.episodes += 1
            learner.epsilon *= c.epsilon_decay

    def _touch(self, learners: np.ndarray, states: np.ndarray, actions: np.ndarray, replacing: bool) -> None:
        """Eq. 6.3.5 on each learner's (s, a): replacing, e(s, .) = 0 then e(s, a) = 1; else e(s, a) += 1."""
        n_actions = self.learner.n_actions
        pairs = states * n_actions + actions
        slots = self.slot[learners, pairs]
        new = np.flatnonzero(slots < 0)
        if len(new):
            slots[new] = self.used[learners[new]]
            self.used[learners[new]] += 1
            if self.used.max() > self.pair.shape[1]:
                grow = self.pair.shape[1]
                self.pair = np.concatenate([self.pair, np.zeros((self.n, grow), np.int64)], 1)
                self.trace = np.concatenate([self.trace, np.zeros((self.n, grow))], 1)
            self.slot[learners[new], pairs[new]] = slots[new]
            self.pair[learners[new], slots[new]] = pairs[new]
        if replacing:
            same = self.slot[learners[:, None], states[:, None] * n_actions + np.arange(n_actions)]
            rows, cols = np.nonzero(same >= 0)
            self.trace[learners[rows], same[rows, cols]] = 0.0
            self.trace[learners, slots] = 1.0
        else:
            self.trace[learners, slots] += 1.0
