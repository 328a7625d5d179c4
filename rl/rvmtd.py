"""Relevance Vector Machine Temporal Difference learning (thesis Sec. 2.2, Alg. 2.2).

Policy evaluation as regression. With the ALD dictionary, R_{t-1} = H~_t K~_t w~_t + N_t
(Eq. 2.2.7), H~_t = H_t A_t; multiplying by the pseudo-inverse of H~_t gives the linear
model (Eq. 2.2.8)

    y_t = P_t v_t = K~_t w~_t + e_t,   P_t = (H~_t^T H~_t)^-1,   v_t = H~_t^T R_{t-1},

whose weights a sparse Bayesian regression estimates (``rl.rvm``, Eqs. 2.2.22-2.2.36).
P, K~^-1 and v follow the recursions of Alg. 2.2 at a cost of O(|D|^2) per step:

- the dictionary is unchanged (case 1): h~ = alpha_{t-1} - gamma alpha_t,
  P <- P - P h~ h~^T P / (1 + h~^T P h~) (Eq. 2.2.12), v <- v + h~ r (Eq. 2.2.13);
- x_t joins it (case 2): K~^-1 by Eq. 2.2.15, P grown by Eq. 2.2.20,
  h~ = (alpha_{t-1}, -gamma) (Eq. 2.2.18), v <- (v, 0) + h~ r (Eq. 2.2.21).

The RVM re-fit every ``fit_every`` transitions comes on top of that bound: up to
``max_iterations`` iterations of O(|A|^3 + |D| |A|^2) each (see ``rl.rvm``), about 10
iterations per step amortised with the defaults (50 / 5). K~^T K~, which the fit needs,
is kept and grown by its border (O(|D|^2) per new dictionary point).

(Eq. 2.2.18 is printed with +gamma; H~_t = H_t A_t has -gamma there, and Eq. 2.2.20 is
the inverse of Eq. 2.2.19 only with -gamma.)

Episodes (Sec. 2.2.3, Eq. 2.2.37): the transition into an absorbing state has discount
0, i.e. h~ = alpha_{t-1}; the next episode's first point is not linked to the last one.
Alg. 2.2 starts from P_1 = 1 for the first point, a row e_1 (reward 0) prepended to H~;
we do the same for every dictionary point that first appears at the start of an episode
(it has no -gamma entry to make H~^T H~ invertible otherwise). So, exactly,

    P_t = (H~_t^T H~_t)^-1 and v_t = H~_t^T R  with those unit rows included.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from arena.rl.kernels import Dictionary, Kernel, as_point
from arena.rl.rvm import RVMConfig, RVMResult, fast_rvm


@dataclass
class RVMTDConfig:
    nu: float = 0.1  # ALD accuracy threshold
    gamma: float = 0.99
    fit_every: int = 5  # re-fit the RVM after this many transitions (warm-started)
    rvm: RVMConfig = field(default_factory=lambda: RVMConfig(max_iterations=50, tol=1e-3))


def p_case1(P: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Eq. 2.2.12: (P^-1 + h h^T)^-1 by the matrix inversion lemma."""
    Ph = P @ h
    return P - np.outer(Ph, Ph) / (1.0 + h @ Ph)


def p_case2(P: np.ndarray, a_prev: np.ndarray, gamma: float) -> np.ndarray:
    """Eq. 2.2.20: P grown by one row and column when x_t joins the dictionary."""
    n = len(a_prev)
    Pa = P @ a_prev
    out = np.empty((n + 1, n + 1))
    out[:n, :n] = P
    out[:n, n] = out[n, :n] = Pa / gamma
    out[n, n] = (a_prev @ Pa + 1.0) / gamma**2
    return out


def p_anchor(P: np.ndarray) -> np.ndarray:
    """P grown by a unit row (Alg. 2.2's P_1 = 1): a new point at an episode's start."""
    n = len(P)
    out = np.zeros((n + 1, n + 1))
    out[:n, :n] = P
    out[n, n] = 1.0
    return out


class RVMTD:
    """The online model; feed it ``start``, ``transition`` and ``end_truncated``."""

    def __init__(self, kernel: Kernel, config: RVMTDConfig = RVMTDConfig()):
        if not config.gamma > 0:
            raise ValueError(f"RVMTD needs gamma > 0 (Eq. 2.2.20 divides by it), got {config.gamma}")
        self.config = config
        self.dictionary = Dictionary(kernel, config.nu)
        self.P = np.zeros((0, 0))
        self.v = np.zeros(0)
        self.a_prev: np.ndarray | None = None  # alpha of the last point of the running episode
        self.fit: RVMResult | None = None
        self._weights = np.zeros(0)
        self._since_fit = 0
        self._gram = np.zeros((0, 0))  # K~^T K~ as of the last fit

    @property
    def in_episode(self) -> bool:
        return self.a_prev is not None

    @property
    def y(self) -> np.ndarray:
        """The regression targets y_t = P_t v_t (Eq. 2.2.22)."""
        return self.P @ self.v

    # -- Alg. 2.2 ------------------------------------------------------------------------
    def start(self, x) -> None:
        """First point of an episode: ALD test; a new point gets the unit row of P_1 = 1."""
        a, _, added = self.dictionary.observe(as_point(x))
        if added:
            self.P, self.v = p_anchor(self.P), np.append(self.v, 0.0)
            a = np.zeros(self.dictionary.size)
            a[-1] = 1.0
        self.a_prev = a

    def transition(self, reward: float, x_next=None, terminated: bool = False) -> None:
        """Observe r_{t-1} and x_t (lines 2-17 of Alg. 2.2); x_next is None when absorbing."""
        if self.a_prev is None:
            raise RuntimeError("call start(x) before the first transition of an episode")
        g = self.config.gamma
        if terminated:  # Eq. 2.2.37: discount 0 into the absorbing state
            h = self.a_prev
            self.P = p_case1(self.P, h)
            self.v = self.v + h * reward
            self.a_prev = None
        else:
            a, _, added = self.dictionary.observe(as_point(x_next))  # lines 3-4
            if added:  # lines 6-12
                self.P = p_case2(self.P, self.a_prev, g)
                h = np.append(self.a_prev, -g)
                self.v = np.append(self.v, 0.0) + h * reward
                a = np.zeros(self.dictionary.size)
                a[-1] = 1.0
            else:  # lines 14-16
                h = self.a_prev - g * a
                self.P = p_case1(self.P, h)
                self.v = self.v + h * reward
            self.a_prev = a
        self._since_fit += 1
        if self._since_fit >= self.config.fit_every:
            self.refit()

    def end_truncated(self) -> None:
        """The episode stops without an absorbing state: no row for its last point."""
        self.a_prev = None

    # -- Sec. 2.2.2: the sparse Bayesian regression -------------------------------------
    def refit(self) -> RVMResult:
        """Fit y = K~ w~ + e with the fast RVM, warm-started from the last fit."""
        n = self.dictionary.size
        xi0 = beta0 = None
        if self.fit is not None:
            xi0 = np.concatenate([self.fit.xi, np.full(n - len(self.fit.xi), np.inf)])
            beta0 = self.fit.beta
        self.fit = fast_rvm(self.dictionary.K, self.y, self.config.rvm, xi0=xi0, beta0=beta0, gram=self._grown_gram())
        self._weights = self.fit.weights
        self._since_fit = 0
        return self.fit

    def _grown_gram(self) -> np.ndarray:
        """K~^T K~, the RVM's Phi^T Phi, grown by the border of the points added since the last fit.

        With K~ = [[K_o, B], [B^T, K_n]] (the m old points first), K~^T K~ = K~ K~ has the old block
        K_o K_o + B B^T and the new columns K~ [B; K_n]: O(|D|^2) per added point, not O(|D|^3) per fit.
        """
        K, G = self.dictionary.K, self._gram
        n, m = len(K), len(G)
        if m < n:
            grown = np.empty((n, n))
            grown[:m, :m] = G + K[m:, :m].T @ K[m:, :m]
            grown[:, m:] = K.T @ K[:, m:]
            grown[m:, :m] = grown[:m, m:].T
            self._gram = grown
        return self._gram

    @property
    def weights(self) -> np.ndarray:
        """mu_t, the posterior mean of w~ (zero for pruned dictionary points)."""
        return self._weights

    def value(self, x) -> float:
        """The predictive mean mu^T k~(x) (Eq. 2.2.32)."""
        if self.fit is None or not len(self.fit.active):
            return 0.0
        points = self.dictionary.points[self.fit.active]
        return float(self.dictionary.kernel(as_point(x), points) @ self.fit.mu)

    def predictive(self, x) -> tuple[float, float]:
        """Mean and variance of V(x) (Eq. 2.2.32)."""
        if self.fit is None:
            return 0.0, np.inf
        k = self.dictionary.k(as_point(x))
        mean, var = self.fit.predict(k[None, :])
        return float(mean[0]), float(var[0])
