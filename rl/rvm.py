"""Sparse Bayesian regression: Tipping & Faul's fast marginal-likelihood RVM (thesis Sec. 2.2.2).

The model y = Phi w + e, e ~ N(0, beta^-1 I), w_i ~ N(0, xi_i^-1) (Eqs. 2.2.22-2.2.25).
The algorithm starts with every basis function pruned (xi_i = inf) and at each
iteration adds, re-estimates or deletes the one basis function whose change raises the
marginal likelihood (Eq. 2.2.26) the most. With the sparsity and quality factors

    S_i = phi_i^T C^-1 phi_i,  Q_i = phi_i^T C^-1 y,  C = beta^-1 I + Phi Xi^-1 Phi^T,
    s_i = xi_i S_i / (xi_i - S_i),  q_i = xi_i Q_i / (xi_i - S_i)          (Eq. 2.2.34)

the likelihood term of xi_i (Eq. 2.2.33) is maximal at xi_i = s_i^2 / (q_i^2 - s_i) when
q_i^2 > s_i (Eq. 2.2.35) and at xi_i = inf otherwise (Eq. 2.2.36). C^-1 is never
formed: S and Q come from the posterior of the active set through the matrix
inversion lemma (App. A.2). The posterior is Eqs. 2.2.28-2.2.29, beta follows Eq.
2.2.31, and predictions Eq. 2.2.32.

Cost: beta is re-estimated at every iteration (Eq. 2.2.31), and a new beta changes every
entry of Sigma = (beta Phi^T Phi + Xi)^-1 (Eq. 2.2.29) and so every S_i, Q_i. Each
iteration therefore factorises Sigma afresh and forms S and Q for all M candidates:
O(|A|^3 + M |A|^2) for an active set A (Tipping & Faul's O(M |A|) rank-one updates of
Sigma, S, Q hold only while beta stays fixed).

    >>> x = np.linspace(0, 10, 21)
    >>> fit = fast_rvm(np.column_stack([x, np.ones_like(x)]), x + 5)
    >>> np.round(fit.weights, 6).tolist()
    [1.0, 5.0]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg.lapack import dpotrf, dpotri


@dataclass
class RVMResult:
    active: np.ndarray  # indices of the relevance vectors
    xi: np.ndarray  # precision of every weight (inf when pruned)
    mu: np.ndarray  # posterior mean of the active weights (Eq. 2.2.28)
    Sigma: np.ndarray  # posterior covariance of the active weights (Eq. 2.2.29)
    beta: float  # noise precision
    iterations: int
    converged: bool

    @property
    def weights(self) -> np.ndarray:
        """The full weight vector, zero for pruned basis functions."""
        w = np.zeros(len(self.xi))
        w[self.active] = self.mu
        return w

    def predict(self, phi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Predictive mean and variance at rows of basis values ``phi`` (Eq. 2.2.32)."""
        p = np.atleast_2d(phi)[:, self.active]
        return p @ self.mu, 1.0 / self.beta + np.einsum("ij,jk,ik->i", p, self.Sigma, p)


@dataclass
class RVMConfig:
    max_iterations: int = 1000
    tol: float = 1e-6  # converged when no add/delete helps and every |delta log xi| < tol
    update_beta: bool = True
    beta_max: float = 1e12  # cap on beta * var(y): noiseless targets stay finite
    min_gain: float = 1e-12  # smallest likelihood gain worth an add or delete


def _posterior(PhiTPhi_aa: np.ndarray, PhiTy_a: np.ndarray, xi_a: np.ndarray, beta: float):
    """Sigma = (beta Phi^T Phi + Xi)^-1, mu = beta Sigma Phi^T y (Eqs. 2.2.28-2.2.29).

    The inverse comes from the Cholesky factor (LAPACK potrf / potri, called directly: at
    the sizes of an ALD dictionary the wrappers' checks cost more than the arithmetic).
    """
    A = beta * PhiTPhi_aa
    A.flat[:: len(xi_a) + 1] += xi_a
    factor, info = dpotrf(A, lower=True, clean=True, overwrite_a=True)  # clean: zero upper triangle
    if info == 0:
        Sigma, info = dpotri(factor, lower=True, overwrite_c=True)
    if info != 0:
        raise np.linalg.LinAlgError(f"fast_rvm: beta Phi^T Phi + Xi is not positive definite (LAPACK info {info})")
    Sigma = Sigma + Sigma.T  # potri fills the lower triangle; the upper one is zero
    Sigma.flat[:: len(xi_a) + 1] *= 0.5
    return Sigma, beta * Sigma @ PhiTy_a


def fast_rvm(
    Phi: np.ndarray,
    y: np.ndarray,
    config: RVMConfig = RVMConfig(),
    *,
    xi0: np.ndarray | None = None,
    beta0: float | None = None,
    gram: np.ndarray | None = None,
) -> RVMResult:
    """Fit the sparse Bayesian model; ``xi0`` / ``beta0`` warm-start from an earlier fit.

    ``gram`` is Phi^T Phi when the caller keeps it (O(N M^2) to form, and a repeated fit on a
    slowly growing basis, as RVMTD's, can grow it by its border instead).
    """
    Phi, y = np.asarray(Phi, float), np.asarray(y, float)
    N, M = Phi.shape
    PhiTPhi = Phi.T @ Phi if gram is None else np.asarray(gram, float)
    if PhiTPhi.shape != (M, M):
        raise ValueError(f"fast_rvm: gram must be Phi^T Phi, shape {(M, M)}, got {PhiTPhi.shape}")
    PhiTy = Phi.T @ y
    diag = np.maximum(np.diag(PhiTPhi).copy(), 1e-300)
    var_y = max(float(np.var(y)), 1e-12)
    beta_cap = config.beta_max / var_y
    beta = min(beta0 if beta0 is not None else 1.0 / (0.01 * var_y), beta_cap)  # noise std 0.1 std(y)
    xi = np.full(M, np.inf) if xi0 is None else np.array(xi0, float)
    if not np.isfinite(xi).any():  # start from the best aligned basis function
        i = int(np.argmax(PhiTy**2 / diag))
        quality = PhiTy[i] ** 2 / diag[i]
        xi[i] = diag[i] / max(quality - 1.0 / beta, 1e-12 * diag[i])
    converged = False
    for it in range(1, config.max_iterations + 1):  # noqa: B007 (it: the iterations done, returned)
        in_model = np.isfinite(xi)
        act = np.flatnonzero(in_model)
        B = PhiTPhi[:, act]
        Sigma, mu = _posterior(B[act], PhiTy[act], xi[act], beta)
        S = beta * diag - beta**2 * np.einsum("ij,ij->i", B @ Sigma, B)  # diag(B Sigma B^T) by BLAS
        Q = beta * PhiTy - beta * (B @ mu)
        # for the active set, the same quantities without cancellation (from Sigma^-1 = Xi + beta Phi^T Phi):
        # S_i = xi_i - xi_i^2 Sigma_ii, Q_i = xi_i mu_i, s_i = 1 / Sigma_ii - xi_i, q_i = mu_i / Sigma_ii
        xa, d = xi[act], np.diag(Sigma)
        S[act], Q[act] = xa - xa * xa * d, xa * mu
        s, q = S.copy(), Q.copy()
        s[act], q[act] = 1.0 / d - xa, mu / d
        theta = q * q - s
        positive = theta > 0
        xi_new = np.full(M, np.inf)
        xi_new[positive] = s[positive] * s[positive] / theta[positive]
        gain = np.full(M, -np.inf)
        re = np.flatnonzero(in_model & positive)
        d_inv = 1.0 / xi_new[re] - 1.0 / xi[re]
        gain[re] = 0.5 * (Q[re] ** 2 * d_inv / (S[re] * d_inv + 1.0) - np.log1p(S[re] * d_inv))
        delete = np.flatnonzero(in_model & ~positive) if len(act) > 1 else act[:0]
        gain[delete] = 0.5 * (Q[delete] ** 2 / (S[delete] - xi[delete]) - np.log1p(-S[delete] / xi[delete]))
        add = np.flatnonzero(~in_model & positive)
        gain[add] = 0.5 * ((Q[add] ** 2 - S[add]) / S[add] + np.log(S[add] / Q[add] ** 2))
        gain[~np.isfinite(gain)] = -np.inf
        structural = (gain[add] > config.min_gain).any() or (gain[delete] > config.min_gain).any()
        small_steps = bool(np.all(np.abs(np.log(xi_new[re] / xi[re])) < config.tol))
        if not structural and small_steps:
            converged = True
            break
        j = int(np.argmax(gain))
        if gain[j] == -np.inf:
            converged = True
            break
        if config.update_beta:  # Eq. 2.2.31 from this iteration's posterior
            resid = y - Phi[:, act] @ mu
            gamma_sum = float(np.sum(1.0 - xa * d))  # sum of gamma_i = 1 - xi_i Sigma_ii
            beta = min(max(N - gamma_sum, 1e-12) / max(resid @ resid, 1e-300), beta_cap)
        xi[j] = xi_new[j]  # inf for a deletion: theta_j <= 0 (Eq. 2.2.36)
    if not converged:  # xi and beta changed after the last posterior
        act = np.flatnonzero(np.isfinite(xi))
        Sigma, mu = _posterior(PhiTPhi[np.ix_(act, act)], PhiTy[act], xi[act], beta)
    return RVMResult(act, xi, mu, Sigma, beta, it, converged)
