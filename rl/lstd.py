"""Least-squares TD (Sec. 1.3.2), LSTD-Q and LSPI (Sec. 1.4.3), online LSPI (Busoniu et al.).

LSTD solves the fixed point of the projected Bellman equation from a batch of
transitions (Eqs. 1.3.7-1.3.9):

    A = sum_i phi(s_i) (phi(s_i) - gamma phi(s'_i))^T,   b = sum_i phi(s_i) r_i,   w = A^-1 b

with phi(s') = 0 when s' is absorbing. LSTD-Q does the same over phi(s, a) with the
next action given by the evaluated policy (Eqs. 1.4.5-1.4.7); LSPI alternates LSTD-Q and
greedy improvement on a fixed batch until the weights stop changing.

    >>> from arena.rl.core import rollout_transitions, uniform_policy
    >>> from arena.rl.domains import BoyanChain, spike_features
    >>> from arena.rl.features import Table
    >>> data = rollout_transitions(BoyanChain(13), uniform_policy(2, seed=0), 200, seed=0)
    >>> w = lstd(data, Table(spike_features(13, 4)), gamma=1.0)
    >>> bool(np.allclose(w, [-24, -16, -8, 0], atol=1.0))
    True
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from arena.rl.core import EpsilonGreedy, State, Transition
from arena.rl.features import FeatureMap, StateAction


def lstd_system(
    phi: np.ndarray, phi_next: np.ndarray, rewards: np.ndarray, gamma: float, weights: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """A and b of Eqs. 1.3.8-1.3.9 from stacked features (rows: samples), optionally weighted."""
    w = np.ones(len(rewards)) if weights is None else np.asarray(weights, float)
    A = (phi * w[:, None]).T @ (phi - gamma * phi_next)
    b = (phi * w[:, None]).T @ rewards
    return A, b


def solve(A: np.ndarray, b: np.ndarray, reg: float = 0.0) -> np.ndarray:
    """w = (A + reg I)^-1 b; a least-squares solution when A is singular."""
    A = A + reg * np.eye(len(b))
    try:
        return np.linalg.solve(A, b)
    except np.linalg.LinAlgError:
        return np.linalg.lstsq(A, b, rcond=None)[0]


def lstd(
    transitions: Sequence[Transition],
    features: FeatureMap,
    gamma: float,
    *,
    reg: float = 0.0,
    weights: np.ndarray | None = None,
) -> np.ndarray:
    """The LSTD weights w = A^-1 b (Eq. 1.3.8) of the policy that generated ``transitions``."""
    phi = np.array([features(t.state) for t in transitions])
    phi_next = np.array([np.zeros(features.dim) if t.terminated else features(t.next_state) for t in transitions])
    rewards = np.array([t.reward for t in transitions], float)
    return solve(*lstd_system(phi, phi_next, rewards, gamma, weights), reg)


@dataclass
class LSPIConfig:
    gamma: float = 0.95
    reg: float = 0.0  # ridge added to A (needed when some phi(s, a) never occur)
    max_iterations: int = 20
    tol: float = 1e-5  # stop when ||w_new - w|| < tol


class _Batch:
    """A batch stacked once: phi(s_i, a_i), phi(s'_i, a) for every a, rewards, absorbing flags."""

    def __init__(self, transitions: Sequence[Transition], features: StateAction):
        self.phi = np.array([features(t.state, t.action) for t in transitions])
        self.phi_next_all = np.array([features.all_actions(t.next_state) for t in transitions])  # (n, A, k)
        self.rewards = np.array([t.reward for t in transitions], float)
        self.live = np.array([not t.terminated for t in transitions], float)


def lstdq(
    transitions: Sequence[Transition],
    features: StateAction,
    policy: Callable[[State], int],
    gamma: float,
    reg: float = 0.0,
    weights: np.ndarray | None = None,
) -> np.ndarray:
    """LSTD-Q (Eqs. 1.4.5-1.4.7): the weights of Q^pi for the policy ``pi``."""
    batch = _Batch(transitions, features)
    actions = np.array([policy(t.next_state) for t in transitions])
    return _lstdq_batch(batch, actions, gamma, reg, weights)


def _lstdq_batch(
    batch: _Batch, next_actions: np.ndarray, gamma: float, reg: float, weights: np.ndarray | None = None
) -> np.ndarray:
    phi_next = batch.phi_next_all[np.arange(len(next_actions)), next_actions] * batch.live[:, None]
    return solve(*lstd_system(batch.phi, phi_next, batch.rewards, gamma, weights), reg)


@dataclass
class LSPIResult:
    w: np.ndarray
    iterations: int
    converged: bool


def lspi(
    transitions: Sequence[Transition],
    features: StateAction,
    config: LSPIConfig = LSPIConfig(),
    w0: np.ndarray | None = None,
) -> LSPIResult:
    """Offline LSPI: LSTD-Q of the greedy policy of the last weights, until they settle.

    As in Lagoudakis & Parr (2003) and the thesis, the *last* iterate is returned, also
    when ``max_iterations`` is reached without convergence (``converged`` is then False).

    On the pendulum (thesis Figs. 4.1 / 5.3(a) protocol: k random rollouts of horizon 40,
    the 30 features of ``pendulum_features``, gamma 0.95, one 3000-step evaluation
    episode; ``benchmarks/lspi_pendulum.py``) this LSPI fails in 16/30 runs at k = 200
    and 6/30 at k = 500 (seeds 0-29), well above the thesis' "around 5 %", and in 9/100
    at k = 1000 (seeds 0-99), close to it. The failures are LSPI's, not this code's:

    - about two thirds of the failing runs never converge: the greedy policies cycle with
      period 3-4 (the weight change does not shrink), and the cycles hold balancing
      policies next to ones that fall within 5-80 steps, so the iterate that happens to be
      last decides the run; the others converge to marginal policies (300-2000 steps);
    - the off-policy LSTD-Q fixed points are unbounded: cond(A) is 1e6-1e8 (the nine RBFs
      overlap strongly and vanish for |theta_dot| > 3, where only the constant remains),
      and Q estimates at the start states reach +24 although every reward is <= 0, so no
      offline criterion picks the good iterate (the best estimated value at the start
      states fails as often as the last iterate);
    - a ridge makes it worse (``reg`` 1e-6: 20/30 failures at k = 200, 1e-2: 23/30,
      1: 30/30): the action preferences live in A's small singular directions;
    - the terminal handling (phi(s') = 0), the basis (sigma^2 = 1), first-maximiser
      ties and the start distribution follow Lagoudakis & Parr; a near-noiseless pendulum
      (force noise 0.01 N, start within 0.01, as in the thesis authors' C++ pendulum) fails
      as often (18/30 at k = 200).
    """
    batch = _Batch(transitions, features)
    w = np.zeros(features.dim) if w0 is None else np.asarray(w0, float)
    for k in range(1, config.max_iterations + 1):
        next_actions = (batch.phi_next_all @ w).argmax(axis=1)  # pi(s') = argmax_a Q(s', a)
        w_new = _lstdq_batch(batch, next_actions, config.gamma, config.reg)
        if np.linalg.norm(w_new - w) < config.tol:
            return LSPIResult(w_new, k, True)
        w = w_new
    return LSPIResult(w, config.max_iterations, False)


class GreedyPolicy:
    """pi(s) = argmax_a phi(s, a)^T w (first maximiser on ties), for one state or many."""

    def __init__(self, features: StateAction, w: np.ndarray):
        if np.shape(w) != (features.dim,):
            raise ValueError(
                f"GreedyPolicy: w must have the features' dimension {features.dim}, got shape {np.shape(w)}"
            )
        self.features, self.w = features, np.asarray(w, float)

    def __call__(self, state: State) -> int:
        return int(np.argmax(self.features.q_values(state, self.w)))

    def actions(self, states: np.ndarray) -> np.ndarray:
        """The greedy action of every row of ``states`` (N x d)."""
        return np.argmax(self.features.q_values_batch(states, self.w), axis=1)


def greedy_policy(features: StateAction, w: np.ndarray) -> GreedyPolicy:
    """pi(s) = argmax_a phi(s, a)^T w (first maximiser on ties); batched by ``.actions(states)``."""
    return GreedyPolicy(features, w)


@dataclass
class OnlineLSPIConfig:
    """Online LSPI (Busoniu et al. 2010): epsilon_t = epsilon0 epsilon_d^t, improve every k steps."""

    gamma: float = 0.95
    epsilon0: float = 1.0
    epsilon_decay: float = 0.997  # epsilon_d
    decay_per: str = "episode"  # t counts episodes ("episode") or steps ("step")
    improve_every: int = 10  # k: policy improvement after every k transitions
    # a constant ridge beta_Gamma I (Busoniu et al.'s Gamma_0 = beta_Gamma I), keeps A invertible early on;
    # a ridge that grows with the samples (1e-3 t) swamps A's small singular directions, which carry
    # the action preferences on the pendulum: no run balanced after 500 episodes (0/3; 3/3 with 1e-8)
    reg: float = 1e-3


class OnlineLSPI(EpsilonGreedy):
    """An Agent: LSTD-Q statistics of every transition under the policy current at that time."""

    def __init__(self, features: StateAction, config: OnlineLSPIConfig = OnlineLSPIConfig(), seed: int | None = None):
        self.phi, self.config = features, config
        self.n_actions = features.n_actions
        k = features.dim
        self.A, self.b, self.w = np.zeros((k, k)), np.zeros(k), np.zeros(k)
        self.steps = self.episodes = 0
        self.rng = np.random.default_rng(seed)

    @property
    def epsilon(self) -> float:  # type: ignore[override]  # read-only here: it follows the decay schedule
        c = self.config
        t = self.episodes if c.decay_per == "episode" else self.steps
        return c.epsilon0 * c.epsilon_decay**t

    def q_values(self, state: State) -> np.ndarray:
        return self.phi.q_values(state, self.w)

    def observe(self, t: Transition) -> None:
        phi = self.phi(t.state, t.action)
        phi_next = (
            np.zeros_like(phi) if t.terminated else self.phi(t.next_state, int(np.argmax(self.q_values(t.next_state))))
        )
        self.A += np.outer(phi, phi - self.config.gamma * phi_next)  # Eq. 1.4.5, one sample
        self.b += phi * t.reward  # Eq. 1.4.6
        self.steps += 1
        if self.steps % self.config.improve_every == 0:
            self.w = solve(self.A, self.b, self.config.reg)  # Eq. 1.4.7
        if t.done:
            self.episodes += 1
