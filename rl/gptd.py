"""Sparse online Gaussian Process Temporal Difference learning (thesis Sec. 2.1, Alg. 2.1).

The generative model (Eqs. 2.1.1-2.1.5): R_{t-1} = H_t V_t + N_t with V ~ N(0, K) and
the Monte-Carlo noise N_t ~ N(0, sigma^2 H_t H_t^T). With the ALD dictionary
(K ~ A K~ A^T, Eq. 2.1.15) the posterior of V(x) is (Eqs. 2.1.17-2.1.18)

    mean  k~(x)^T q~,   variance  k(x, x) - k~(x)^T C~ k~(x),
    q~ = H~^T (H~ K~ H~^T + Sigma)^-1 R,   C~ = H~^T (H~ K~ H~^T + Sigma)^-1 H~,   H~ = H A.

Episodes use the H of Eq. 2.2.37: the discount is 0 on the transition into the
absorbing state, so H is square (block diagonal, one block per completed episode).

How it is computed. With Sigma = sigma^2 H H^T the matrix identities of App. A.2 give

    q~ = (G K~ + sigma^2 I)^-1 b,   C~ = (G K~ + sigma^2 I)^-1 G,
    G = sum over episodes of A_e^T Pi_e A_e,   b = sum over episodes of A_e^T Pi_e y_e,

where y_e are the discounted returns-to-go of the episode's states and Pi_e the
projection onto the row space of its H block: the identity for a completed episode,
I - m m^T / m^T m for one still running or cut by a time limit (m_i = gamma^(T-i) spans
the null space of its (T-1) x T block). We keep W = (G + sigma^2 K~^-1)^-1 by
Sherman-Morrison updates (one per visited point) and grow it with the same partitioned
formula as Eq. 2.2.20; then q~ = K~^-1 W b. Every step costs O(|D|^2). The rewards enter
b through the eligibility trace z = sum_i gamma^(t-i) alpha_i.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from arena.rl.kernels import Dictionary, Kernel, as_point


@dataclass
class GPTDConfig:
    nu: float = 0.1  # ALD accuracy threshold (Eq. 2.1.12)
    sigma2: float = 1.0  # noise variance sigma^2 (the thesis' "prior variance noise")
    gamma: float = 0.99


def sherman_morrison(W: np.ndarray, u: np.ndarray, sign: float = 1.0) -> np.ndarray:
    """(W^-1 + sign u u^T)^-1 from W (App. A.2)."""
    Wu = W @ u
    return W - sign * np.outer(Wu, Wu) / (1.0 + sign * (u @ Wu))


class GPTD:
    """The online posterior; feed it ``start``, ``transition`` and ``end_truncated``."""

    def __init__(self, kernel: Kernel, config: GPTDConfig = GPTDConfig()):
        self.config = config
        self.dictionary = Dictionary(kernel, config.nu)
        self.W = np.zeros((0, 0))
        self.b = np.zeros(0)
        self.in_episode = False
        self.z: np.ndarray  # the running episode's traces (Alg. 2.1), set by ``start``
        self.u: np.ndarray
        self._q: np.ndarray | None = None

    # -- the posterior ---------------------------------------------------------------
    def _episode_correction(self) -> tuple[np.ndarray, np.ndarray]:
        """W' and b' with the running episode's projection I - m m^T / m^T m applied."""
        if not self.in_episode:
            return self.W, self.b
        Wu = self.W @ self.u
        W = self.W + np.outer(Wu, Wu) / (self.c - self.u @ Wu)
        return W, self.b - self.u * self.mty / self.c

    @property
    def q(self) -> np.ndarray:
        """q~_t of Eq. 2.1.18 (|D| coefficients of the posterior mean)."""
        if self._q is None:
            W, b = self._episode_correction()
            self._q = self.dictionary.K_inv @ (W @ b)
        return self._q

    @property
    def C(self) -> np.ndarray:
        """C~_t of Eq. 2.1.18 (O(|D|^3): for inspection and tests)."""
        W, _ = self._episode_correction()
        K_inv = self.dictionary.K_inv
        return K_inv - self.config.sigma2 * K_inv @ W @ K_inv

    def value(self, x) -> float:
        """The posterior mean V^(x) = k~(x)^T q~ (Eq. 2.1.17)."""
        return float(self.dictionary.k(as_point(x)) @ self.q) if self.dictionary.size else 0.0

    def values(self, X: np.ndarray) -> np.ndarray:
        return np.array([self.value(x) for x in X])

    def variance(self, x) -> float:
        """p_t(x) = k(x, x) - k~^T C~ k~ (Eq. 2.1.17), computed in O(|D|^2)."""
        x = as_point(x)
        k = self.dictionary.k(x)
        a = self.dictionary.K_inv @ k
        W, _ = self._episode_correction()
        return float(self.dictionary.kernel.diag(x) - k @ a + self.config.sigma2 * a @ W @ a)

    # -- the updates -----------------------------------------------------------------
    def _visit(self, x: np.ndarray) -> np.ndarray:
        """ALD test of x (Alg. 2.1, lines 4-6), growing W, b and the traces; returns alpha."""
        d = self.dictionary
        a_old, delta, added = d.observe(x)
        if added:
            n = d.size - 1
            W = np.empty((n + 1, n + 1))
            Wa = self.W @ a_old
            W[:n, :n], W[:n, n], W[n, :n] = self.W, Wa, Wa
            W[n, n] = delta / self.config.sigma2 + a_old @ Wa
            self.W = W
            self.b = np.append(self.b, 0.0)
            if self.in_episode:
                self.z, self.u = np.append(self.z, 0.0), np.append(self.u, 0.0)
            alpha = np.zeros(n + 1)
            alpha[n] = 1.0
        else:
            alpha = a_old
        self.W = sherman_morrison(self.W, alpha)  # G += alpha alpha^T
        self._q = None
        return alpha

    def start(self, x) -> None:
        """The first point of an episode (closing a running one as cut short)."""
        if self.in_episode:
            self.end_truncated()
        alpha = self._visit(as_point(x))
        self.z, self.u, self.c, self.mty = alpha.copy(), alpha.copy(), 1.0, 0.0
        self.in_episode = True

    def transition(self, reward: float, x_next=None, terminated: bool = False) -> None:
        """Reward of the last transition and its next point (None when absorbing)."""
        if not self.in_episode:
            raise RuntimeError("call start(x) before the first transition of an episode")
        g = self.config.gamma
        self.b = self.b + reward * self.z  # y_i += gamma^(t-i) r for every earlier state
        self.mty += reward * self.c
        self._q = None
        if terminated:  # Eq. 2.2.37: the block is now square, Pi = I
            self.in_episode = False
            return
        alpha = self._visit(as_point(x_next))
        self.z = g * self.z + alpha
        self.u = g * self.u + alpha
        self.c = g * g * self.c + 1.0
        self.mty = g * self.mty

    def end_truncated(self) -> None:
        """Close the running episode without an absorbing state: keep its projection for good."""
        if not self.in_episode:
            return
        Wu = self.W @ self.u
        self.W = self.W + np.outer(Wu, Wu) / (self.c - self.u @ Wu)
        self.b = self.b - self.u * self.mty / self.c
        self.in_episode = False
        self._q = None
