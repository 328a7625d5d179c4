"""Cover tree Bayesian reinforcement learning, CTBRL (thesis ch. 5, Alg. 5.1).

The dynamics of each action a are a generalised context tree (Sec. 5.2.2) on the explicit
cover tree T_a of the observed states (Sec. 5.2.1, ``rl.cover_tree``, L1 metric). Every
node i is a context with a stopping weight w_i and a conjugate linear-Gaussian model
s' ~ N(A_i [s, 1], V_i) (Eq. 5.2.2, ``rl.bayes``, the same prior for every node). The
contexts of s are the nodes on its cover-tree path root = n_0, ..., n_L; the context
distribution is a walk from the deepest node towards the root that stops at n_j with
probability w_j (w_root = 1, a new node 2^-depth):

    p_t(c = i | s) = w_i prod_{j below i on the path} (1 - w_j).

The predictive density is the mixture over the path, computed root first (the thesis'
"forward stage") as q_0 = p_0(s'), q_j = w_j p_j(s') + (1 - w_j) q_{j-1}, so that
q_L = p_t(s' | s); every weight is then updated by Bayes' theorem, Eq. 5.2.1,
w_j <- w_j p_j(s') / q_j (and 1 - w_j <- (1 - w_j) q_{j-1} / q_j), and every model of the
path takes the observation (Alg. 5.1 lines 10-11). All of this is in log space.

Notes on the thesis: (1) it writes the denominator of Eq. 5.2.1 as "c in {i} u D(i)" with
D(i) the descendants and a deepest-first recursion; that recursion (context-tree weighting)
needs w_root < 1, since with the thesis' w_root = 1 it collapses to the root's single linear
model. The walk the thesis defines, its w_root = 1, its 2^-depth and its sampling rule
(Eq. 5.2.6: the deepest chosen node) all describe the walk towards the root, and the
authors' code mixes root first, as here. (2) The update is exact Bayesian inference over
the prunings of the tree (each non-root node stops with prior w_i, an observation belongs
to the deepest stopping node of its path) when all observations share one path, as in
Dimitrakakis (2010, Theorem 1); with branching paths the weights of shared nodes are an
approximation (a node's w is updated as if the nodes below it on the current path had
not stopped). The tests check the exact case by brute force.

Sampling (Sec. 5.2.4): w^_i ~ Bernoulli(w_i) (root 1), then (A_i, V_i) from the posterior of
every chosen node (``rl.bayes``); a state's context is the deepest chosen node on its
path (Eq. 5.2.6). ADP on the sampled MDP is LBRL's ``plan`` (Eqs. 5.2.7-5.2.8); the
contexts of a batch of states are found at once (``CoverTree.deepest``) and cached.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from arena.rl.bayes import BayesianLinearRegression, LinearGaussianPrior
from arena.rl.core import Transition
from arena.rl.cover_tree import CoverTree, CoverTreeNode, Metric, l1_distance
from arena.rl.lbrl import EpisodicModelAgent, LBRLConfig, dynamics_input

_LOG2 = math.log(2.0)


def _logaddexp(a: float, b: float) -> float:
    if a == -math.inf:
        return b
    if b == -math.inf:
        return a
    m = max(a, b)
    return m + math.log1p(math.exp(-abs(a - b)))


class ContextTree:
    """The generalised context tree of one action on one cover tree (Sec. 5.2.2).

    ``zeta`` is the cover tree's constant (> 1), ``metric`` its metric (L1, Sec. 5.2.1),
    ``prior`` the (M, C, W, n) of every node's linear model on x = [s, 1].
    """

    def __init__(
        self,
        state_dim: int,
        prior: LinearGaussianPrior,
        zeta: float = 2.0,
        metric: Metric = l1_distance,
        min_observations: int = 0,
    ):
        if int(state_dim) != state_dim or state_dim < 1:
            raise ValueError(f"ContextTree: state_dim must be a positive integer, got {state_dim!r}")
        if not isinstance(prior, LinearGaussianPrior):
            raise ValueError(f"ContextTree: prior must be a LinearGaussianPrior, got {type(prior).__name__}")
        if (prior.n_inputs, prior.n_outputs) != (state_dim + 1, state_dim):
            raise ValueError(
                f"ContextTree: the prior must map x = [s, 1] ({state_dim + 1} inputs) to s' "
                f"({state_dim} outputs), got {prior.n_inputs} inputs and {prior.n_outputs} outputs"
            )
        if not (isinstance(zeta, (int, float)) and math.isfinite(zeta) and zeta > 1.0):
            raise ValueError(f"ContextTree: zeta must be a finite number > 1, got {zeta!r}")
        self.state_dim, self.prior = int(state_dim), prior
        self.min_observations = int(min_observations)  # fewer: never chosen when sampling (0: the thesis)
        self.tree = CoverTree(metric, float(zeta))
        self.models: list[BayesianLinearRegression] = []
        self.log_w: list[float] = []  # log w_i
        self.log_1mw: list[float] = []  # log (1 - w_i), kept apart so that w near 1 keeps its precision
        self.counts: list[int] = []  # observations each node's model has taken
        self._prior_model = prior.model()

    def __len__(self) -> int:
        return len(self.tree)

    def _state(self, s, what: str = "state") -> np.ndarray:
        s = np.asarray(s, float)
        if s.shape != (self.state_dim,) or not np.all(np.isfinite(s)):
            raise ValueError(
                f"ContextTree: {what} must be a finite vector of shape ({self.state_dim},), got shape {s.shape}"
            )
        return s

    def _grow(self) -> None:
        """Statistics for nodes the cover tree created since: the prior, w = 2^-depth (root 1)."""
        for node in self.tree.nodes[len(self.models) :]:
            self.models.append(self._prior_model)
            self.log_w.append(-node.depth * _LOG2)
            self.log_1mw.append(-math.inf if node.depth == 0 else math.log1p(-(2.0**-node.depth)))
            self.counts.append(0)

    def add_point(self, s) -> CoverTreeNode:
        """Grow the cover tree by s without an observation (to run inference on a pre-built tree)."""
        node = self.tree.insert(self._state(s))
        self._grow()
        return node

    def path(self, s) -> list[CoverTreeNode]:
        """The contexts of s: its cover-tree path from the root (Sec. 5.2.1, G_t(s))."""
        return self.tree.path(self._state(s))

    def observe(self, s, s_next, grow: bool = True) -> float:
        """Alg. 5.1 lines 10-11 for one transition; returns log p_t(s' | s) before the update.

        ``grow``: insert s as a node first (the algorithm); False runs inference on the
        current tree's path of s (a pre-built tree)."""
        s, y = self._state(s), self._state(s_next, "next state")
        if grow:
            path = self.tree.insert(s).ancestors()
        elif len(self.tree) == 0:
            raise ValueError("ContextTree.observe: grow=False needs a non-empty tree")
        else:
            path = self.tree.path(s)
        self._grow()
        x = np.append(s, 1.0)
        idx = [node.index for node in path]
        log_p = [self.models[i].predictive(x).logpdf(y) for i in idx]
        log_q = [log_p[0]]  # the root always stops: q_0 = p_0
        for j in range(1, len(idx)):  # forward sweep, the recursion under Eq. 5.2.1
            i = idx[j]
            log_q.append(_logaddexp(self.log_w[i] + log_p[j], self.log_1mw[i] + log_q[j - 1]))
        for j in range(1, len(idx)):  # Eq. 5.2.1, renormalised against rounding
            i = idx[j]
            lw, l1mw = self.log_w[i] + log_p[j] - log_q[j], self.log_1mw[i] + log_q[j - 1] - log_q[j]
            norm = _logaddexp(lw, l1mw)
            self.log_w[i], self.log_1mw[i] = lw - norm, l1mw - norm
        for i in idx:  # the posterior of every node model on the path
            self.models[i] = self.models[i].update(x, y)
            self.counts[i] += 1
        return log_q[-1]

    def _stop_log_probs(self, idx: Sequence[int]) -> np.ndarray:
        """log p_t(c = i | s) for the nodes ``idx`` of one path (root first)."""
        lw = np.array([self.log_w[i] for i in idx])
        l1mw = np.array([self.log_1mw[i] for i in idx] + [0.0])
        below = np.cumsum(l1mw[::-1])[::-1][1:]  # sum of log(1 - w_j) over the nodes below
        return lw + below

    def context_probabilities(self, s) -> list[tuple[CoverTreeNode, float]]:
        """p_t(c = i | s) = w_i prod_{j in D(i)} (1 - w_j) for every node i on the path of s."""
        path = self.path(s)
        return list(zip(path, np.exp(self._stop_log_probs([n.index for n in path])).tolist()))

    def predictive_mean(self, states: np.ndarray) -> np.ndarray:
        """E_{p_t}[s' | s] = sum_i p_t(c = i | s) M_i [s, 1] for every row of ``states`` (N x d)."""
        S = np.atleast_2d(np.asarray(states, float))
        if S.ndim != 2 or S.shape[1] != self.state_dim:
            raise ValueError(f"ContextTree.predictive_mean: states must be N x {self.state_dim}, got {S.shape}")
        if len(self.tree) == 0:
            return (self._prior_model.M @ dynamics_input(S)).T
        out = np.empty_like(S)
        for row, deepest in enumerate(self.tree.deepest(S)):
            idx = [n.index for n in self.tree.nodes[deepest].ancestors()]
            p = np.exp(self._stop_log_probs(idx))
            x = np.append(S[row], 1.0)
            out[row] = sum(pi * (self.models[i].M @ x) for pi, i in zip(p, idx))
        return out

    def sample(self, rng: np.random.Generator) -> SampledTree:
        """One piecewise-linear model (Sec. 5.2.4): w^_i ~ Bernoulli(w_i), then (A_i, V_i) per chosen node."""
        if len(self.tree) == 0:
            return SampledTree(self, np.zeros(1, dtype=int), {0: self._prior_model.sample(rng)})
        chosen = np.log(rng.random(len(self.models))) < np.array(self.log_w)
        chosen &= np.array(self.counts) >= self.min_observations
        chosen[0] = True
        context = np.zeros(len(self.models), dtype=int)
        for node in self.tree.nodes[1:]:  # parents are created before their children
            parent = node.parent
            assert parent is not None  # only the root has none
            context[node.index] = node.index if chosen[node.index] else context[parent.index]
        return SampledTree(self, context, {int(i): self.models[i].sample(rng) for i in np.flatnonzero(chosen)})


class SampledTree:
    """One sampled piecewise-linear-Gaussian model: s' ~ N(A_f(s) [s, 1], V_f(s)) (Eq. 5.2.6).

    ``context[i]`` is the deepest chosen node on node i's path; nodes the tree grows after
    the sample count as not chosen. Contexts of states are cached by their bytes."""

    CACHE = 200_000  # states whose contexts are remembered

    def __init__(self, tree: ContextTree, context: np.ndarray, models: dict[int, tuple[np.ndarray, np.ndarray]]):
        self.tree, self.context = tree, context
        slot = {i: k for k, i in enumerate(sorted(models))}
        self._slot = np.array([slot.get(int(c), 0) for c in context])
        self.designs = np.array([models[i][0] for i in sorted(models)])
        self._chols = np.array([np.linalg.cholesky(models[i][1]) for i in sorted(models)])
        self._cache: dict[bytes, int] = {}

    def _slots(self, states: np.ndarray) -> np.ndarray:
        """The row of ``designs`` / ``_chols`` holding the context of every row of ``states``."""
        slots = np.zeros(len(states), dtype=int)
        if len(self.tree.tree) == 0:
            return slots
        keys = [row.tobytes() for row in states]
        missing = []
        for k, key in enumerate(keys):
            slot = self._cache.get(key)
            if slot is None:
                missing.append(k)
            else:
                slots[k] = slot
        if missing:
            for k, node in zip(missing, self.tree.tree.deepest(states[missing]).tolist()):
                while node >= len(self.context):  # a node grown after sampling
                    node = self.tree.tree.nodes[node].parent.index
                slots[k] = self._slot[node]
                if len(self._cache) < self.CACHE:
                    self._cache[keys[k]] = int(slots[k])
        return slots

    def mean(self, states: np.ndarray) -> np.ndarray:
        """A_f(s) [s, 1] for every row of ``states`` (N x d)."""
        S = np.atleast_2d(np.asarray(states, float))
        return np.einsum("nij,nj->ni", self.designs[self._slots(S)], dynamics_input(S).T)

    def next_states(self, states: np.ndarray, samples: int, rng: np.random.Generator) -> np.ndarray:
        """``samples`` draws of s' for every row of ``states``: an array samples x N x d."""
        S = np.atleast_2d(np.asarray(states, float))
        slots = self._slots(S)
        mean = np.einsum("nij,nj->ni", self.designs[slots], dynamics_input(S).T)
        noise = np.einsum("nij,snj->sni", self._chols[slots], rng.standard_normal((samples, *S.shape)))
        return mean[None] + noise


@dataclass(frozen=True)
class CTBRLConfig(LBRLConfig):
    """CTBRL's hyper-parameters: LBRL's ADP fields with Sec. 5.3's defaults, the tree constant
    and the prior of every node (see the module notes and the report for the chosen values)."""

    api_iterations: int = 25  # Sec. 5.3
    zeta: float = 2.0  # measured: 1.1 fits no better and makes every cover-tree insert ~10x slower
    # C = W = 1e-6 I, the authors' a = N0: a node's sampled V is about (W + residuals) / its count,
    # so W must be small next to the domain's noise. Offline from 20 rollouts (4 seeds): mountain car
    # 65 steps at 1e-6, 71 at 1e-4, 363 at 1e-2 (LBRL 127); pendulum 6 of 10 balanced at 1e-6.
    # Fig. 5.2's sine (noise variance 0.1) fits best at 1e-2 (MSE 0.009 against 0.036 at 1e-6).
    prior_precision: float = 1e-6
    prior_scale: float = 1e-6
    prior_dof: float | None = None
    min_observations: int = 0  # a node needs this many observations to be sampled (the authors' code: 30)

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (math.isfinite(self.zeta) and self.zeta > 1.0):
            raise ValueError(f"CTBRLConfig.zeta must be a finite number > 1, got {self.zeta}")
        if not (self.prior_precision > 0 and self.prior_scale > 0):
            raise ValueError(
                f"CTBRLConfig: prior_precision and prior_scale must be > 0, "
                f"got {self.prior_precision}, {self.prior_scale}"
            )

    def prior(self, state_dim: int) -> LinearGaussianPrior:
        return LinearGaussianPrior(state_dim + 1, state_dim, self.prior_precision, self.prior_scale, self.prior_dof)


class DynamicsTrees:
    """One context tree per action (Sec. 5.2.1), the bounding box of the observed states."""

    def __init__(self, state_dim: int, n_actions: int, config: CTBRLConfig):
        prior = config.prior(state_dim)
        self.state_dim, self.n_actions = state_dim, n_actions
        self.trees = [
            ContextTree(state_dim, prior, config.zeta, min_observations=config.min_observations)
            for _ in range(n_actions)
        ]
        self.low = np.full(state_dim, np.inf)
        self.high = np.full(state_dim, -np.inf)

    def update(self, transitions: Sequence[Transition]) -> None:
        """Alg. 5.1 lines 10-11 for every transition, in order."""
        for t in transitions:
            if not 0 <= t.action < self.n_actions:
                raise ValueError(f"DynamicsTrees.update: actions must be in 0..{self.n_actions - 1}, got {t.action}")
            s, s_next = np.asarray(t.state, float), np.asarray(t.next_state, float)
            self.trees[t.action].observe(s, s_next)
            self.low = np.minimum(self.low, np.minimum(s, s_next))
            self.high = np.maximum(self.high, np.maximum(s, s_next))

    def sample(self, rng: np.random.Generator) -> SampledPiecewiseMDP:
        """mu ~ p_t: one sampled tree per action (Sec. 5.2.4)."""
        return SampledPiecewiseMDP([tree.sample(rng) for tree in self.trees])


class SampledPiecewiseMDP:
    """The sampled MDP mu of Eq. 5.2.6 (an ``rl.lbrl.Model`` for ``plan``)."""

    def __init__(self, trees: list[SampledTree]):
        self.trees, self.n_actions = trees, len(trees)

    def next_states(self, states: np.ndarray, action: int, samples: int, rng: np.random.Generator) -> np.ndarray:
        return self.trees[action].next_states(states, samples, rng)


class CTBRLAgent(EpisodicModelAgent[CTBRLConfig]):
    """Online CTBRL (Alg. 5.1): episodic Thompson sampling; the first episode is uniform.

    Every step updates the action's tree (lines 10-11, O(path length)); every episode end
    samples mu_k and plans pi_k with ADP (lines 2-5). Offline CTBRL (Sec. 5.3, ``offline_policy``):
    the trees from a fixed batch, one sampled MDP, its ADP policy."""

    def init_model(self, state_dim: int) -> None:
        self.posterior = DynamicsTrees(state_dim, self.n_actions, self.config)

    def learn(self, transitions: Sequence[Transition]) -> None:
        self.posterior.update(transitions)

    def observe(self, transition: Transition) -> None:
        self.learn([transition])
        if transition.done:
            self.end_episode()

    def end_episode(self) -> None:
        """Sample mu_k from the trees and plan pi_k (Alg. 5.1 lines 2-5)."""
        if np.all(np.isfinite(self.posterior.low)):
            self.replan(self.posterior.sample(self.rng), self.posterior.low, self.posterior.high)
