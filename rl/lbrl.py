"""Linear Bayesian reinforcement learning, LBRL (thesis ch. 4, Alg. 4.1).

The dynamics model (Eqs. 4.2.1-4.2.3): one conjugate multivariate linear regression per
action a on the basis x = phi(s) = [s, 1] (Sec. 4.3),

    s' | s, a ~ N(A_a phi(s), V_a),

with the matrix-normal / inverse-Wishart posterior of ``rl.bayes`` (Eqs. 4.2.4-4.2.7).
The thesis models the dynamics only; the reward is a known function of the next state
(Sec. 5.2.4's rho(s)), given here as an ``Outcome`` (reward and whether s' is absorbing).

Thompson sampling (Sec. 4.2.2, Eq. 4.2.9 with K = 1): every episode one MDP mu_k is drawn
from the posterior, V_a and then A_a for every action (Sec. 4.2.3). ADP on mu_k
(Sec. 4.2.3, made precise in Sec. 5.2.4, Eqs. 5.2.7-5.2.8): approximate policy iteration
on single-step transitions of mu_k from ``n_states`` uniformly drawn states, K_L
next-state samples each; policy evaluation of the state value v_w(s) = psi(s)^T w by
LSTD or fitted value iteration, both regularised by ``reg`` I (1e-2 in Sec. 4.3); policy
improvement by q_w(s, a) = mean_i [r(s'_i) + gamma v_w(s'_i)] over K_L samples
s'_i ~ mu_k(. | s, a) (Eq. 5.2.8), the greedy policy of q_{w_{j-1}} being evaluated at
iteration j. The first policy is uniform (Sec. 4.2.3).

Offline mode: a posterior from a fixed batch (e.g. uniformly random rollouts), one sample,
one ADP (``LBRLAgent.offline_policy``). Online mode (Alg. 4.1): ``LBRLAgent`` acts with the policy
of the MDP sampled at the start of the episode and updates the posterior with the
episode's transitions when it ends (the closed-form update makes this identical to
updating after every step, line 6, since the policy changes only between episodes).

The uniform states are drawn from the live (non-absorbing) part of a box: given, or by
default the bounding box of the observed states. The thesis does not state the box; the
pendulum's nominal +-30 rad/s, and even the observed +-7 rad/s of random rollouts, leave
most states far from the 3 x 3 RBF grid and LSTD then returns positive values for
non-positive rewards, so ``PENDULUM_BOX`` keeps theta_dot within the grid's span.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Generic, Protocol, TypeVar

import numpy as np

from arena.rl.bayes import BayesianLinearRegression, LinearGaussianPrior
from arena.rl.core import State, Transition
from arena.rl.features import RBFGrid
from arena.rl.lstd import lstd_system, solve

# outcome(next_states (N x d)) -> (rewards (N,), absorbing (N,) bool): the known reward rho
Outcome = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]


def pendulum_outcome(next_states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The pendulum's reward: -1 and the end of the episode when |theta| >= pi/2, else 0."""
    fallen = np.abs(next_states[:, 0]) >= math.pi / 2
    return -fallen.astype(float), fallen


def mountain_car_outcome(next_states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The thesis' mountain car reward: 0 and the end at the goal p >= 0.5, else -1."""
    goal = next_states[:, 0] >= 0.5
    return goal.astype(float) - 1.0, goal


def pendulum_value_features() -> RBFGrid:
    """Sec. 4.3's pendulum basis for v_w: a constant and the 3 x 3 RBF grid of LSPI (sigma^2 = 1)."""
    return RBFGrid.grid([(-math.pi / 4, math.pi / 4), (-1.0, 1.0)], [3, 3], sigma=1.0, constant=True)


def mountain_car_value_features() -> RBFGrid:
    """Sec. 4.3's mountain car basis for v_w: an equidistant 4 x 4 RBF grid plus a constant
    (widths: the grid spacing)."""
    return RBFGrid.grid([(-1.2, 0.5), (-0.07, 0.07)], [4, 4], sigma=[1.7 / 3, 0.14 / 3], constant=True)


def dynamics_input(states: np.ndarray) -> np.ndarray:
    """phi(s) = [s, 1] for every row of ``states`` (N x d), as the k x N matrix X of rl.bayes."""
    return np.vstack([np.asarray(states, float).T, np.ones(len(states))])


@dataclass(frozen=True)
class LBRLConfig:
    """LBRL's hyper-parameters (Sec. 4.3 and the authors' code, docs/rl.md section 5)."""

    gamma: float
    evaluation: str = "lstd"  # "lstd" or "fvi": API's policy-evaluation step
    n_states: int = 3000  # uniformly drawn start states of the single-step transitions
    next_samples: int = 1  # K_L of Eq. 5.2.8 (during ADP)
    act_samples: int = 10  # K_L when acting in the real environment
    api_iterations: int = 10
    fvi_iterations: int = 30
    reg: float = 1e-2  # the regularisation 1e-2 I of Sec. 4.3
    prior_precision: float = 1e-3  # C = 1e-3 I, the authors' LBRL value
    prior_scale: float = 1e-3  # W = 1e-3 I

    def __post_init__(self) -> None:
        if self.evaluation not in ("lstd", "fvi"):
            raise ValueError(f"LBRLConfig.evaluation must be 'lstd' or 'fvi', got {self.evaluation!r}")
        if not 0.0 <= self.gamma < 1.0:
            raise ValueError(f"LBRLConfig.gamma must be in [0, 1), got {self.gamma}")
        for name in ("n_states", "next_samples", "act_samples", "api_iterations", "fvi_iterations"):
            if getattr(self, name) < 1:
                raise ValueError(f"LBRLConfig.{name} must be >= 1, got {getattr(self, name)}")


class DynamicsPosterior:
    """The per-action posteriors p_t = (N_t, W_t) of Eqs. 4.2.4-4.2.5 on phi(s) = [s, 1]."""

    def __init__(self, state_dim: int, n_actions: int, precision: float = 1e-3, scale: float = 1e-3):
        prior = LinearGaussianPrior(n_inputs=state_dim + 1, n_outputs=state_dim, precision=precision, scale=scale)
        self.state_dim = state_dim
        self.models: list[BayesianLinearRegression] = [prior.model() for _ in range(n_actions)]
        self.low = np.full(state_dim, np.inf)
        self.high = np.full(state_dim, -np.inf)

    def update(self, transitions: Sequence[Transition]) -> None:
        """p_{t+1} = p_t(. | s_{t+1}, a_t, s_t) for all ``transitions`` (Alg. 4.1 line 6)."""
        if not transitions:
            return
        S = np.array([np.asarray(t.state, float) for t in transitions])
        S_next = np.array([np.asarray(t.next_state, float) for t in transitions])
        actions = np.array([t.action for t in transitions])
        if S.shape[1:] != (self.state_dim,) or S_next.shape != S.shape:
            raise ValueError(
                f"DynamicsPosterior.update: states must have shape ({self.state_dim},), "
                f"got {S.shape[1:]} and {S_next.shape[1:]}"
            )
        if actions.min() < 0 or actions.max() >= len(self.models):
            raise ValueError(
                f"DynamicsPosterior.update: actions must be in 0..{len(self.models) - 1}, "
                f"got {sorted(set(actions.tolist()))}"
            )
        for a in np.unique(actions):
            rows = actions == a
            self.models[a] = self.models[a].update(dynamics_input(S[rows]), S_next[rows].T)
        self.low = np.minimum(self.low, np.vstack([S, S_next]).min(axis=0))
        self.high = np.maximum(self.high, np.vstack([S, S_next]).max(axis=0))

    def sample(self, rng: np.random.Generator) -> SampledMDP:
        """mu ~ p_t: V_a, then A_a given V_a, for every action (Sec. 4.2.3)."""
        return SampledMDP([m.sample(rng) for m in self.models])


class Model(Protocol):
    """What ADP needs of a dynamics model: its actions and draws of next states.

    LBRL's sampled MDP, CTBRL's sampled piecewise-linear MDP (``rl.ctbrl``) and GP-RL's
    mean model (``rl.gprl``) all provide it, so the three share one ADP (Sec. 5.3)."""

    n_actions: int

    def next_states(self, states: np.ndarray, action: int, samples: int, rng: np.random.Generator) -> np.ndarray:
        """``samples`` draws of s' for every row of ``states`` (N x d): an array samples x N x d."""
        ...


class SampledMDP:
    """One linear-Gaussian MDP mu: s' ~ N(A_a [s, 1], V_a)."""

    def __init__(self, models: list[tuple[np.ndarray, np.ndarray]]):
        self.n_actions = len(models)
        self.designs = [A for A, _ in models]
        self.covariances = [V for _, V in models]
        self._chols = [np.linalg.cholesky(V) for V in self.covariances]

    def next_states(self, states: np.ndarray, action: int, samples: int, rng: np.random.Generator) -> np.ndarray:
        """``samples`` draws of s' for every row of ``states`` (N x d): an array samples x N x d."""
        mean = (self.designs[action] @ dynamics_input(states)).T
        noise = rng.standard_normal((samples, *mean.shape)) @ self._chols[action].T
        return mean[None] + noise


class ModelPolicy:
    """The greedy policy of q_w(s, a) = mean_i [r(s'_i) + gamma v_w(s'_i)] on a model (Eq. 5.2.8)."""

    def __init__(
        self,
        mdp: Model,
        features: RBFGrid,
        w: np.ndarray | None,
        outcome: Outcome,
        gamma: float,
        samples: int,
        rng: np.random.Generator,
    ):
        self.mdp, self.features, self.w, self.outcome = mdp, features, w, outcome
        self.gamma, self.samples, self.rng = gamma, samples, rng

    def q_values(self, states: np.ndarray) -> np.ndarray:
        """q_w for every row of ``states`` (N x d) and every action: an N x |A| matrix."""
        q = np.zeros((len(states), self.mdp.n_actions))
        for a in range(self.mdp.n_actions):
            S_next = self.mdp.next_states(states, a, self.samples, self.rng)
            flat = S_next.reshape(-1, S_next.shape[-1])
            r, absorbing = self.outcome(flat)
            v = np.where(absorbing, 0.0, self.features.batch(flat) @ self.w)
            q[:, a] = (r + self.gamma * v).reshape(self.samples, -1).mean(axis=0)
        return q

    def actions(self, states: np.ndarray) -> np.ndarray:
        """The greedy action of every row (uniformly random while there is no value function)."""
        if self.w is None:
            return self.rng.integers(self.mdp.n_actions, size=len(states))
        q = self.q_values(states)
        noise = self.rng.random(q.shape) * 1e-12  # random tie-breaking
        return np.argmax(q + noise, axis=1)

    def __call__(self, state: State) -> int:
        return int(self.actions(np.asarray(state, float)[None])[0])


def evaluate_policy(
    transitions: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray], features: RBFGrid, config: LBRLConfig
) -> np.ndarray:
    """v_w of the policy that generated (S, S', r, absorbing): regularised LSTD or FVI (Eq. 5.2.7)."""
    S, S_next, r, absorbing = transitions
    K = len(S_next) // len(S)
    psi = np.tile(features.batch(S), (K, 1))
    psi_next = features.batch(S_next) * (~absorbing)[:, None]
    if config.evaluation == "lstd":
        return solve(*lstd_system(psi, psi_next, r, config.gamma), config.reg)
    G = psi.T @ psi + config.reg * np.eye(features.dim)
    w = np.zeros(features.dim)
    for _ in range(config.fvi_iterations):  # w <- argmin sum (psi w - r - gamma psi' w_old)^2 + reg |w|^2
        w = np.linalg.solve(G, psi.T @ (r + config.gamma * psi_next @ w))
    return w


def uniform_live_states(
    outcome: Outcome, low: np.ndarray, high: np.ndarray, n: int, rng: np.random.Generator
) -> np.ndarray:
    """``n`` states uniform on the non-absorbing part of the box [low, high] (by rejection)."""
    out: list[np.ndarray] = []
    for _ in range(100):
        S = rng.uniform(low, high, size=(2 * n, len(low)))
        out.append(S[~outcome(S)[1]])
        if sum(map(len, out)) >= n:
            return np.vstack(out)[:n]
    raise ValueError(f"uniform_live_states: almost all of the box [{low}, {high}] is absorbing")


def plan(
    mdp: Model,
    outcome: Outcome,
    features: RBFGrid,
    low: np.ndarray,
    high: np.ndarray,
    config: LBRLConfig,
    rng: np.random.Generator,
) -> ModelPolicy:
    """ADP(mu, P) of Alg. 4.1 line 3: approximate policy iteration on single-step transitions of
    ``mdp`` from ``config.n_states`` states drawn uniformly from the box [low, high]."""
    S = uniform_live_states(outcome, low, high, config.n_states, rng)
    policy = ModelPolicy(mdp, features, None, outcome, config.gamma, config.next_samples, rng)
    for _ in range(config.api_iterations):
        actions = policy.actions(S)
        S_next = np.empty((config.next_samples, *S.shape))
        for a in np.unique(actions):
            rows = actions == a
            S_next[:, rows] = mdp.next_states(S[rows], a, config.next_samples, rng)
        S_next = S_next.reshape(-1, S.shape[1])
        r, absorbing = outcome(S_next)
        w = evaluate_policy((S, S_next, r, absorbing), features, config)
        policy = ModelPolicy(mdp, features, w, outcome, config.gamma, config.next_samples, rng)
    return ModelPolicy(mdp, features, policy.w, outcome, config.gamma, config.act_samples, rng)


Box = tuple[np.ndarray, np.ndarray]

#: the pendulum's planning box: the live angles and |theta_dot| <= 1 (the span of the RBF grid)
PENDULUM_BOX: Box = (np.array([-math.pi / 2, -1.0]), np.array([math.pi / 2, 1.0]))


ConfigT = TypeVar("ConfigT", bound=LBRLConfig)


class EpisodicModelAgent(ABC, Generic[ConfigT]):
    """The loop LBRL, CTBRL and GP-RL share (Alg. 4.1, Alg. 5.1): the first episode acts
    uniformly at random (pi_0); at every episode end a model (sampled, or GP-RL's mean) is
    planned by ADP and its policy acts for the next episode. The last policy is the one
    evaluated (``greedy``; Secs. 4.3 and 5.3, online case). A subclass gives ``init_model(state_dim)``
    (the prior), ``learn(transitions)`` (update the model, no planning) and ``end_episode()``
    (choose a model, ``replan`` on it).

    ``box`` bounds the uniform ADP states; by default the bounding box of the observed states."""

    def __init__(
        self,
        state_dim: int,
        n_actions: int,
        outcome: Outcome,
        features: RBFGrid,
        config: ConfigT,
        seed: int | None = None,
        box: Box | None = None,
    ):
        self.config, self.outcome, self.features, self.box = config, outcome, features, box
        self.n_actions = n_actions
        self.rng = np.random.default_rng(seed)
        self.policy: ModelPolicy | None = None
        self.init_model(state_dim)

    @classmethod
    def offline_policy(
        cls,
        transitions: Sequence[Transition],
        n_actions: int,
        outcome: Outcome,
        features: RBFGrid,
        config: ConfigT,
        seed: int | None = None,
        box: Box | None = None,
    ) -> ModelPolicy:
        """The offline mode (Secs. 4.2.3 and 5.3): the model learns the whole batch, then one model
        (sampled, or the mean) is planned, as at the end of an episode."""
        if not transitions:
            raise ValueError("offline_policy: needs at least one transition")
        agent = cls(len(np.atleast_1d(transitions[0].state)), n_actions, outcome, features, config, seed, box)
        agent.learn(transitions)
        agent.end_episode()
        if agent.policy is None:
            raise ValueError("offline_policy: the batch's states are not finite, so there is no box to plan on")
        return agent.policy

    def act(self, state: State) -> int:
        return int(self.rng.integers(self.n_actions)) if self.policy is None else self.policy(state)

    greedy = act

    @abstractmethod
    def init_model(self, state_dim: int) -> None:
        """Set up the prior model of the dynamics of ``state_dim``-dimensional states."""

    @abstractmethod
    def learn(self, transitions: Sequence[Transition]) -> None:
        """Update the model with ``transitions`` (no planning)."""

    @abstractmethod
    def end_episode(self) -> None:
        """Choose a model and ``replan`` on it."""

    def replan(self, model: Model, low: np.ndarray, high: np.ndarray) -> None:
        """pi_k = ADP(model) on the uniform states of ``box`` (by default [low, high], the observed box)."""
        low, high = self.box or (low, high)
        self.policy = plan(model, self.outcome, self.features, low, high, self.config, self.rng)


class LBRLAgent(EpisodicModelAgent[LBRLConfig]):
    """Online LBRL (Alg. 4.1): Thompson sampling of one MDP per episode, ADP, act, update.

    The first episode acts uniformly at random (pi_0); every later episode follows the ADP
    policy of an MDP sampled from the posterior given all earlier episodes. Offline LBRL
    (Sec. 4.2.3, ``offline_policy``): the posterior from a fixed batch, one sampled MDP, its ADP policy.
    """

    def init_model(self, state_dim: int) -> None:
        config = self.config
        self.posterior = DynamicsPosterior(state_dim, self.n_actions, config.prior_precision, config.prior_scale)
        self._episode: list[Transition] = []

    def observe(self, transition: Transition) -> None:
        self._episode.append(transition)
        if transition.done:
            self.end_episode()

    def learn(self, transitions: Sequence[Transition]) -> None:
        self.posterior.update(transitions)

    def end_episode(self) -> None:
        """Update the posterior with the episode's transitions, sample mu_k and plan (lines 2-3, 6)."""
        self.learn(self._episode)
        self._episode = []
        if np.all(np.isfinite(self.posterior.low)):
            self.replan(self.posterior.sample(self.rng), self.posterior.low, self.posterior.high)
