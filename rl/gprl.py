"""GP-RL, the Gaussian-process baseline of thesis Sec. 5.3: LBRL / CTBRL with the dynamics
model replaced by a Gaussian process, planned on the GP's mean.

The model. One GP per action a over states, each output dimension j independent
(Sec. 5.2.5), one Gaussian kernel (one variance per state dimension, unit amplitude
k(s, s) = 1) and one ALD dictionary D (Sec. 2.1.1) shared by the outputs. By default the
GP models the increment s' - s (``increments``), i.e. a GP on s' with prior mean s: a
zero-mean GP on s' reverts to s' = 0 away from the data, which on the pendulum is the
upright equilibrium, a model that "catches" every unexplored state. Measured on the
pendulum from 20 random rollouts (seeds 0-4, 300 uniform states per action, against the
noise-free step): RMSE of (theta', theta_dot') 0.045 / 0.72 for increments and 0.68 / 0.69
for s' on |theta_dot| <= 1 (PENDULUM_BOX), 0.22 / 0.71 against 0.58 / 2.1 on
|theta_dot| <= 6; offline policies balance in 10 of 10 seeds against 0 of 10 (10 and 20
rollouts). On the mountain car, whose uniform starts cover the state space, the two are
close (position RMSE 0.005 against 0.023).

The sparse posterior mean. ALD writes k_t(s) ~ A_t k~(s) and K_t ~ A_t K~ A_t^T
(Eqs. 2.1.15-2.1.16), the row alpha_i of A_t being the ALD coefficients of the i-th input
on the dictionary of its time (Eq. 2.1.11; e_i for a point that joined it). Putting them
in the exact GP mean k_t(s)^T (K_t + s_j^2 I)^-1 y_j gives (push-through identity)

    m_j(s) = alpha(s)^T W_j A^T y_j,   W_j = (A^T A + s_j^2 K~^-1)^-1,   alpha(s) = K~^-1 k~(s),

which is the exact GP mean when every input is in D (A = I), and the subset-of-regressors
mean k~(s)^T (K_DX K_XD + s_j^2 K~)^-1 K_DX y_j when every alpha_i is taken on the final
dictionary. Online, W_j is kept by Sherman-Morrison updates (a point outside D:
W_j^-1 += alpha alpha^T) and grown by the partitioned formula of ``rl.kernels``
(a new member: W_j^-1 -> blockdiag(W_j^-1, 1) + s_j^2 / delta u u^T, u = [alpha; -1],
from Eq. 2.2.15 for K~^-1), so a step costs O(|D|^2) whatever the number of inputs.

Planning (Sec. 5.3): "since Thompson sampling cannot be performed on GP models, we use the
mean GP instead": ``GPMeanMDP`` (a ``rl.lbrl.Model``) returns the mean next state, with no
added noise (the thesis draws its transitions "from ... the mean model in the GP case"),
so its K_L draws coincide and the defaults take K_L = 1. ADP is ``rl.lbrl.plan``: 25 API
iterations on single-step transitions from 3000 uniform states, LSTD with 1e-2 I.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from arena.rl.core import Transition
from arena.rl.kernels import Dictionary, GaussianKernel
from arena.rl.lbrl import EpisodicModelAgent, LBRLConfig


def cross_kernel(inv_variances: np.ndarray, X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """K(X, Y)_ik = exp(-1/2 sum_d (x_id - y_kd)^2 / v_d) for the rows of X (N x d) and Y (M x d)."""
    Xs, Ys = X * np.sqrt(inv_variances), Y * np.sqrt(inv_variances)
    sq = (Xs * Xs).sum(1)[:, None] + (Ys * Ys).sum(1)[None, :] - 2.0 * Xs @ Ys.T
    return np.exp(-0.5 * np.maximum(sq, 0.0))


def _positive(name: str, values, n: int | None = None) -> np.ndarray:
    v = np.atleast_1d(np.asarray(values, float))
    if v.ndim != 1 or len(v) == 0 or (n is not None and len(v) != n):
        raise ValueError(f"{name} must be {n or 'one or more'} numbers, got {values!r}")
    if not np.all(np.isfinite(v) & (v > 0)):
        raise ValueError(f"{name} must be positive and finite, got {values!r}")
    return v


class GPMean:
    """A frozen GP mean m(s) = k~(s)^T c (c = K~^-1 W A^T y, |D| x outputs)."""

    def __init__(self, points: np.ndarray, inv_variances: np.ndarray, coef: np.ndarray):
        self.points, self.inv_variances, self.coef = points, inv_variances, coef

    def __call__(self, X: np.ndarray) -> np.ndarray:
        """The mean at every row of ``X`` (N x d): an N x outputs array (zeros before any data)."""
        X = np.atleast_2d(np.asarray(X, float))
        if len(self.points) == 0:
            return np.zeros((len(X), self.coef.shape[1]))
        return cross_kernel(self.inv_variances, X, self.points) @ self.coef


class SparseGP:
    """GP regression R^d_in -> R^d_out with an ALD dictionary, updated one input at a time.

    ``kernel_variances``: the Gaussian kernel's variance per input dimension;
    ``noise_variances``: s_j^2 per output (in units of the unit prior variance);
    ``nu``: the ALD threshold (Eq. 2.1.12). See the module docstring for the mean.

        >>> gp = SparseGP([1.0], [0.01], nu=1e-3)
        >>> for x in np.linspace(-2, 2, 21):
        ...     gp.update([x], [2 * x])
        >>> gp.size, gp.mean([[0.5], [1.5]]).round(1).tolist()
        (11, [[1.0], [3.0]])
    """

    def __init__(self, kernel_variances: Sequence[float], noise_variances: Sequence[float], nu: float):
        variances = _positive("SparseGP: kernel_variances", kernel_variances)
        self.noise = _positive("SparseGP: noise_variances", noise_variances)
        if not (np.isfinite(nu) and nu >= 0):
            raise ValueError(f"SparseGP: nu must be a number >= 0, got {nu!r}")
        self.in_dim, self.out_dim = len(variances), len(self.noise)
        self.inv_variances = 1.0 / variances
        self.dictionary = Dictionary(GaussianKernel(variances), nu)
        self.W = np.zeros((self.out_dim, 0, 0))  # W_j = (A^T A + s_j^2 K~^-1)^-1, one per output
        self.b = np.zeros((0, self.out_dim))  # A^T Y
        self.w = np.zeros((0, self.out_dim))  # column j: W_j b_j, so m_j(s) = alpha(s)^T w_j
        self.n = 0
        self._mean: GPMean | None = None

    @property
    def size(self) -> int:
        """|D|, the number of dictionary points."""
        return self.dictionary.size

    def update(self, x, y) -> None:
        """Condition on one input ``x`` (d_in) and its noisy output ``y`` (d_out): O(|D|^2)."""
        x = np.atleast_1d(np.asarray(x, float))
        y = np.atleast_1d(np.asarray(y, float))
        if x.shape != (self.in_dim,) or y.shape != (self.out_dim,):
            raise ValueError(
                f"SparseGP.update: x must have shape ({self.in_dim},) and y ({self.out_dim},), "
                f"got {x.shape} and {y.shape}"
            )
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
            raise ValueError(f"SparseGP.update: x and y must be finite, got {x} and {y}")
        alpha, delta, added = self.dictionary.observe(x)
        if added:  # W_j^-1 -> blockdiag(W_j^-1, 1) + (s_j^2 / delta) u u^T, u = [alpha; -1]
            m = len(alpha)
            W = np.zeros((self.out_dim, m + 1, m + 1))
            W[:, :m, :m], W[:, m, m] = self.W, 1.0
            self.W = _sherman_morrison(W, np.append(alpha, -1.0), self.noise / delta)
            self.b = np.vstack([self.b, y])
            self.w = np.einsum("jmk,kj->mj", self.W, self.b)
        else:  # W_j^-1 += alpha alpha^T; w_j += g_j (y_j - alpha^T w_j) (recursive least squares)
            Wa = self.W @ alpha  # out x m
            g = Wa / (1.0 + Wa @ alpha)[:, None]
            self.W -= g[:, :, None] * Wa[:, None, :]
            self.b += np.outer(alpha, y)
            self.w += (g * (y - alpha @ self.w)[:, None]).T
        self.n += 1
        self._mean = None

    def predictor(self) -> GPMean:
        """The current posterior mean as a frozen function of the inputs (later updates leave it be)."""
        if self._mean is None:
            d = self.dictionary
            if d.size:
                self._mean = GPMean(d.points.copy(), self.inv_variances, d.K_inv @ self.w)
            else:
                self._mean = GPMean(np.zeros((0, self.in_dim)), self.inv_variances, np.zeros((0, self.out_dim)))
        return self._mean

    def mean(self, X: np.ndarray) -> np.ndarray:
        """The posterior mean at every row of ``X`` (N x d_in): N x d_out, vectorised."""
        X = np.atleast_2d(np.asarray(X, float))
        if X.shape[1] != self.in_dim:
            raise ValueError(f"SparseGP.mean: inputs must have {self.in_dim} columns, got shape {X.shape}")
        return self.predictor()(X)


def _sherman_morrison(W: np.ndarray, u: np.ndarray, c: np.ndarray) -> np.ndarray:
    """(W_j^-1 + c_j u u^T)^-1 from W_j for every j (W: outputs x m x m, c: outputs)."""
    Wu = W @ u
    return W - (c / (1.0 + c * (Wu @ u)))[:, None, None] * Wu[:, :, None] * Wu[:, None, :]


@dataclass(frozen=True)
class GPRLConfig(LBRLConfig):
    """GP-RL's hyper-parameters: LBRL's ADP fields (Sec. 5.3: 25 API iterations, 3000 uniform
    states, LSTD with 1e-2 I) and the GP's. ``prior_precision`` / ``prior_scale`` are unused.

    ``kernel_variances``: one per state dimension; ``noise_variances``: one per state
    dimension (output); ``nu``: ALD threshold; ``increments``: model s' - s (else s').
    ``next_samples`` / ``act_samples`` default to 1: the mean model's draws coincide.
    """

    api_iterations: int = 25
    next_samples: int = 1
    act_samples: int = 1
    kernel_variances: tuple[float, ...] = ()
    noise_variances: tuple[float, ...] = ()
    nu: float = 0.1
    increments: bool = True

    def __post_init__(self) -> None:
        super().__post_init__()
        n = len(self.kernel_variances)
        _positive("GPRLConfig.kernel_variances", self.kernel_variances)
        _positive("GPRLConfig.noise_variances", self.noise_variances, n)
        if not (np.isfinite(self.nu) and 0.0 <= self.nu < 1.0):
            raise ValueError(f"GPRLConfig.nu must be in [0, 1) (the ALD residual of a unit kernel), got {self.nu}")

    @classmethod
    def pendulum(cls, **changes) -> GPRLConfig:
        """The pendulum (theta, theta_dot), gamma 0.95. Tuned offline on seeds 0-4 from 5 random
        rollouts: kernel (0.25, 4) balances 4/5, (1, 4) 4/5, (0.1, 1) 0/5; nu 0.01 3/5."""
        return cls(
            **{
                **dict(gamma=0.95, kernel_variances=PENDULUM_KERNEL, noise_variances=PENDULUM_NOISE, nu=PENDULUM_NU),
                **changes,
            }
        )

    @classmethod
    def mountain_car(cls, **changes) -> GPRLConfig:
        """The thesis' mountain car (p, u), gamma 0.999. Tuned offline on seeds 0-4 from 100
        random rollouts of horizon 40, 20 uniform starts each: mean 60 steps with nu 0.01, 78
        with nu 0.05 (an optimal policy: about 50); kernels (0.02, 5e-4) and (0.1, 2e-3) worse."""
        return cls(
            **{
                **dict(
                    gamma=0.999,
                    kernel_variances=MOUNTAIN_CAR_KERNEL,
                    noise_variances=MOUNTAIN_CAR_NOISE,
                    nu=MOUNTAIN_CAR_NU,
                ),
                **changes,
            }
        )


PENDULUM_KERNEL, PENDULUM_NOISE, PENDULUM_NU = (0.25, 4.0), (1e-4, 1e-2), 0.05
MOUNTAIN_CAR_KERNEL, MOUNTAIN_CAR_NOISE, MOUNTAIN_CAR_NU = (0.05, 0.001), (1e-6, 1e-6), 0.01


class GPMeanMDP:
    """The mean GP model as a ``rl.lbrl.Model``: s' = m_a(s) (+ s when modelling increments)."""

    def __init__(self, means: Sequence[GPMean], increments: bool = True):
        self.means, self.increments = list(means), increments
        self.n_actions = len(self.means)

    def next_states(self, states: np.ndarray, action: int, samples: int, rng: np.random.Generator) -> np.ndarray:
        """``samples`` copies of the mean next state of every row of ``states`` (samples x N x d)."""
        states = np.atleast_2d(np.asarray(states, float))
        s_next = self.means[action](states) + (states if self.increments else 0.0)
        return np.broadcast_to(s_next, (samples, *s_next.shape))


class GPDynamics:
    """One ``SparseGP`` per action on the observed transitions, and their bounding box."""

    def __init__(self, state_dim: int, n_actions: int, config: GPRLConfig):
        if len(config.kernel_variances) != state_dim:
            raise ValueError(
                f"GPDynamics: config.kernel_variances needs one variance per state dimension "
                f"({state_dim}), got {config.kernel_variances}"
            )
        if n_actions < 1:
            raise ValueError(f"GPDynamics: n_actions must be >= 1, got {n_actions}")
        self.state_dim, self.n_actions, self.increments = state_dim, n_actions, config.increments
        self.gps = [SparseGP(config.kernel_variances, config.noise_variances, config.nu) for _ in range(n_actions)]
        self.low = np.full(state_dim, np.inf)
        self.high = np.full(state_dim, -np.inf)

    def observe(self, transition: Transition) -> None:
        """Condition action a's GP on (s, s' - s) or (s, s'): O(|D_a|^2)."""
        s = np.atleast_1d(np.asarray(transition.state, float))
        s_next = np.atleast_1d(np.asarray(transition.next_state, float))
        a = transition.action
        if s.shape != (self.state_dim,) or s_next.shape != s.shape:
            raise ValueError(
                f"GPDynamics.observe: states must have shape ({self.state_dim},), got {s.shape} and {s_next.shape}"
            )
        if not (isinstance(a, (int, np.integer)) and 0 <= a < self.n_actions):
            raise ValueError(f"GPDynamics.observe: the action must be in 0..{self.n_actions - 1}, got {a!r}")
        self.gps[a].update(s, s_next - s if self.increments else s_next)
        self.low = np.minimum(self.low, np.minimum(s, s_next))
        self.high = np.maximum(self.high, np.maximum(s, s_next))

    def mean_mdp(self) -> GPMeanMDP:
        """The mean model of the current posterior (frozen: later observations leave it be)."""
        return GPMeanMDP([gp.predictor() for gp in self.gps], self.increments)


class GPRLAgent(EpisodicModelAgent[GPRLConfig]):
    """Online GP-RL: the GPs updated at every step, the mean model planned at every episode end.

    The first episode acts uniformly at random; every later one follows the ADP policy of the
    mean model given all earlier episodes (LBRLAgent's loop with the mean for the sample).
    Offline GP-RL (Sec. 5.3, ``offline_policy``): the GPs from a fixed batch, ADP on their mean model."""

    def init_model(self, state_dim: int) -> None:
        self.dynamics = GPDynamics(state_dim, self.n_actions, self.config)

    def learn(self, transitions: Sequence[Transition]) -> None:
        for t in transitions:
            self.dynamics.observe(t)

    def observe(self, transition: Transition) -> None:
        self.dynamics.observe(transition)
        if transition.done:
            self.end_episode()

    def end_episode(self) -> None:
        """Plan on the mean model of everything observed so far."""
        if np.all(np.isfinite(self.dynamics.low)):
            self.replan(self.dynamics.mean_mdp(), self.dynamics.low, self.dynamics.high)
