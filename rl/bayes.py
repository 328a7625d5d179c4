"""Conjugate Bayesian multivariate linear regression (thesis Sec. 4.2.1 and Sec. 5.2.3).

The model of Eqs. 4.2.1-4.2.3 (and 5.2.2): an output y in R^m (the next state) is linear in
the k-dimensional input x = phi(s) with correlated Gaussian noise,

    y = A x + e,   e ~ N(0, V),

with the design matrix A (m x k) and the noise covariance V (m x m) unknown. In the
notation of the brief y = W^T phi + e, e ~ N(0, Sigma): A = W^T and V = Sigma; the thesis'
symbols are kept here because the thesis uses W for the inverse-Wishart scale. The
conjugate prior is matrix-normal on A given V and inverse-Wishart on V (Eqs. 4.2.4-4.2.7):

    p(A | V) ~ exp(-1/2 tr[(A - M)^T V^-1 (A - M) C])     row covariance V, column covariance C^-1
    p(V)     ~ |V|^-(n + m + 1)/2 exp(-1/2 tr(V^-1 W))     inverse-Wishart with scale W, n degrees

so C (k x k) is a precision on the input side (the thesis calls it the prior output
covariance, but in Eq. 4.2.6 it multiplies the k x k matrix (A - M)^T V^-1 (A - M)). Eq. 4.2.7 as printed omits the
|V|^-(m + 1)/2 factor of the inverse-Wishart density; the standard density (the one
scipy.stats.invwishart uses) is meant and used. After observations X (k x N), Y (m x N)
the posterior has the same form with (DeGroot 1970, Sec. 11.10; Minka, "Bayesian linear
regression", 2000):

    C' = C + X X^T
    M' = (M C + Y X^T) C'^-1
    n' = n + N
    W' = W + (Y - M' X)(Y - M' X)^T + (M' - M) C (M' - M)^T

which equals W + Y Y^T + M C M^T - M' C' M'^T, but as a sum of positive semi-definite
terms it cannot lose definiteness to cancellation. Numerics: information form; C is
accumulated, M' is solved through the Cholesky factor of C' (never an explicit inverse),
W' is updated by the PSD sum above.

The predictive distribution of y at x (Sec. 5.2.3's marginal) is multivariate Student-t
with nu = n - m + 1 degrees of freedom, location M x and scale matrix
W (1 + x^T C^-1 x) / nu; note 1 + x^T C^-1 x = 1 / z with the thesis' z = 1 - x^T (C + x x^T)^-1 x.
(The thesis writes Student(M, W / z, 1 + n), leaving the scale unnormalised and counting
the degrees of freedom differently; the form here is derived from the model above, since
y | V ~ N(M x, V / z) and V ~ inverse-Wishart(W, n), and the tests check it against Monte
Carlo and against the closed-form evidence.)

Posterior sampling (Sec. 4.2.3, Sec. 5.2.4): V from the inverse-Wishart by the Bartlett
decomposition of V^-1 ~ Wishart(W^-1, n), then A from the matrix-normal given V.

    >>> rng = np.random.default_rng(0)
    >>> A_true = np.array([[1.0, 0.5], [-0.5, 2.0]])      # y = A_true [s, 1]^T + noise
    >>> s = rng.uniform(-1, 1, size=500)
    >>> X = np.vstack([s, np.ones_like(s)])
    >>> Y = A_true @ X + 0.1 * rng.standard_normal((2, 500))
    >>> model = LinearGaussianPrior(n_inputs=2, n_outputs=2).model().update(X, Y)
    >>> bool(np.allclose(model.M, A_true, atol=0.05))
    True
    >>> A, V = model.sample(rng)
    >>> A.shape, V.shape
    ((2, 2), (2, 2))
    >>> round(float(model.predictive(np.array([0.0, 1.0])).mean[1]), 1)
    2.0
"""

from __future__ import annotations

from dataclasses import dataclass
from math import lgamma, log, pi

import numpy as np
from scipy.linalg import cho_solve, solve_triangular


@dataclass(frozen=True)
class LinearGaussianPrior:
    """Isotropic hyper-parameters (M, C, W, n) of Eqs. 4.2.4-4.2.7, the same for every action/context.

    M = 0 (m x k); C = ``precision`` I_k; W = ``scale`` I_m; n = ``dof`` or, when None, m + 2,
    the smallest integer with a finite prior mean of V (E[V] = W / (n - m - 1)). The default
    precision 1e-3 is the LBRL value of the authors' code (docs/rl.md, section 5); the
    default scale 1e-3 makes the prior noise small next to any observed residual.
    """

    n_inputs: int
    n_outputs: int
    precision: float = 1e-3
    scale: float = 1e-3
    dof: float | None = None

    def __post_init__(self) -> None:
        if self.n_inputs < 1 or self.n_outputs < 1:
            raise ValueError(
                f"LinearGaussianPrior: n_inputs and n_outputs must be >= 1, got {self.n_inputs}, {self.n_outputs}"
            )
        if self.precision <= 0 or self.scale <= 0:
            raise ValueError(
                f"LinearGaussianPrior: precision and scale must be > 0, got {self.precision}, {self.scale}"
            )
        if self.dof is not None and self.dof <= self.n_outputs - 1:
            raise ValueError(
                f"LinearGaussianPrior: dof must exceed n_outputs - 1 = {self.n_outputs - 1}, got {self.dof}"
            )

    def model(self) -> BayesianLinearRegression:
        """The prior as a ``BayesianLinearRegression`` ready for updates."""
        k, m = self.n_inputs, self.n_outputs
        n = float(m + 2 if self.dof is None else self.dof)
        return BayesianLinearRegression(np.zeros((m, k)), self.precision * np.eye(k), self.scale * np.eye(m), n)


@dataclass(frozen=True, eq=False)
class StudentT:
    """Multivariate Student-t with location ``mean``, scale matrix ``scale`` and ``dof`` degrees of freedom."""

    mean: np.ndarray
    scale: np.ndarray
    dof: float
    scale_cholesky: np.ndarray | None = None  # the lower Cholesky factor of ``scale``, when known

    @property
    def covariance(self) -> np.ndarray:
        """scale * dof / (dof - 2), finite only for dof > 2."""
        if self.dof <= 2:
            raise ValueError(f"StudentT: the covariance needs dof > 2, got {self.dof}")
        return self.scale * self.dof / (self.dof - 2)

    def logpdf(self, y: np.ndarray) -> float:
        """log Gamma((nu+m)/2) - log Gamma(nu/2) - m/2 log(nu pi) - 1/2 log|S| - (nu+m)/2 log(1 + d^T S^-1 d / nu)."""
        y = np.asarray(y, float)
        m, nu = len(self.mean), self.dof
        if y.shape != (m,):
            raise ValueError(f"StudentT.logpdf: y must have shape ({m},), got {y.shape}")
        L = np.linalg.cholesky(self.scale) if self.scale_cholesky is None else self.scale_cholesky
        u = solve_triangular(L, y - self.mean, lower=True, check_finite=False)
        log_det = 2.0 * float(np.log(np.diag(L)).sum())
        return (
            lgamma((nu + m) / 2)
            - lgamma(nu / 2)
            - m / 2 * log(nu * pi)
            - log_det / 2
            - (nu + m) / 2 * log(1.0 + float(u @ u) / nu)
        )


class BayesianLinearRegression:
    """The matrix-normal / inverse-Wishart posterior (M, C, W, n) of y = A x + e, e ~ N(0, V).

    Immutable: ``update`` returns the posterior after the observations.
    """

    def __init__(
        self, M: np.ndarray, C: np.ndarray, W: np.ndarray, n: float, _chol_C: np.ndarray | None = None
    ) -> None:
        self.M = np.array(M, float)
        self.C = np.array(C, float)
        self.W = np.array(W, float)
        self.n = float(n)
        m, k = self.M.shape if self.M.ndim == 2 else (0, 0)
        if self.M.ndim != 2 or self.C.shape != (k, k) or self.W.shape != (m, m):
            raise ValueError(
                f"BayesianLinearRegression: need M (m x k), C (k x k), W (m x m); "
                f"got {self.M.shape}, {self.C.shape}, {self.W.shape}"
            )
        if self.n <= m - 1:
            raise ValueError(f"BayesianLinearRegression: n must exceed m - 1 = {m - 1}, got {self.n}")
        try:
            self._chol_C = np.linalg.cholesky(self.C) if _chol_C is None else _chol_C
            self._chol_W = np.linalg.cholesky(self.W)
        except np.linalg.LinAlgError:
            raise ValueError("BayesianLinearRegression: C and W must be symmetric positive definite") from None

    @property
    def n_inputs(self) -> int:
        """k, the dimension of x = phi(s)."""
        return self.M.shape[1]

    @property
    def n_outputs(self) -> int:
        """m, the dimension of y."""
        return self.M.shape[0]

    def update(self, X: np.ndarray, Y: np.ndarray) -> BayesianLinearRegression:
        """The posterior after inputs X (k x N, or one k-vector) and outputs Y (m x N, or one m-vector)."""
        X, Y = np.asarray(X, float), np.asarray(Y, float)
        if X.ndim == 1:
            X = X[:, None]
        if Y.ndim == 1:
            Y = Y[:, None]
        k, m = self.n_inputs, self.n_outputs
        if X.shape[0] != k or Y.shape[0] != m or X.shape[1] != Y.shape[1]:
            raise ValueError(
                f"BayesianLinearRegression.update: need X ({k} x N) and Y ({m} x N), got {X.shape} and {Y.shape}"
            )
        if not (np.isfinite(X).all() and np.isfinite(Y).all()):
            raise ValueError("BayesianLinearRegression.update: X and Y must be finite")
        C_post = self.C + X @ X.T
        chol = np.linalg.cholesky(C_post)
        M_post = cho_solve((chol, True), (self.M @ self.C + Y @ X.T).T, check_finite=False).T
        R, D = Y - M_post @ X, M_post - self.M
        W_post = self.W + R @ R.T + D @ self.C @ D.T
        return BayesianLinearRegression(M_post, C_post, (W_post + W_post.T) / 2, self.n + X.shape[1], chol)

    def expected_covariance(self) -> np.ndarray:
        """E[V] = W / (n - m - 1), the inverse-Wishart mean (needs n > m + 1)."""
        excess = self.n - self.n_outputs - 1
        if excess <= 0:
            raise ValueError(f"BayesianLinearRegression: E[V] needs n > m + 1, got n = {self.n}")
        return self.W / excess

    def predictive(self, x: np.ndarray) -> StudentT:
        """p(y | x) with A and V integrated out: Student-t(M x, W (1 + x^T C^-1 x) / nu, nu = n - m + 1)."""
        x = np.asarray(x, float)
        if x.shape != (self.n_inputs,):
            raise ValueError(
                f"BayesianLinearRegression.predictive: x must have shape ({self.n_inputs},), got {x.shape}"
            )
        u = solve_triangular(self._chol_C, x, lower=True, check_finite=False)
        nu = self.n - self.n_outputs + 1
        factor = (1.0 + float(u @ u)) / nu
        return StudentT(self.M @ x, self.W * factor, nu, self._chol_W * np.sqrt(factor))

    def sample_covariance(self, rng: np.random.Generator) -> np.ndarray:
        """V ~ inverse-Wishart(W, n) by the Bartlett decomposition.

        V^-1 ~ Wishart(W^-1, n): with W^-1 = L L^T and the lower-triangular B with
        B_ii = sqrt(chi^2_{n - i + 1}) (i = 1..m) and B_ij ~ N(0, 1) below the diagonal,
        V^-1 = (L B)(L B)^T, so V = T^-T T^-1 with T = L B.
        """
        m = self.n_outputs
        W_inv = cho_solve((self._chol_W, True), np.eye(m))
        L = np.linalg.cholesky((W_inv + W_inv.T) / 2)
        B = np.tril(rng.standard_normal((m, m)), -1)
        B[np.diag_indices(m)] = np.sqrt(rng.chisquare(self.n - np.arange(m)))
        T_inv = solve_triangular(L @ B, np.eye(m), lower=True)
        V = T_inv.T @ T_inv
        return (V + V.T) / 2

    def sample_design(self, V: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """A ~ matrix-normal(M, V, C^-1) given V: A = M + chol(V) Z chol(C)^-1, Z standard normal (m x k)."""
        Z = rng.standard_normal(self.M.shape)
        return self.M + np.linalg.cholesky(V) @ solve_triangular(self._chol_C, Z.T, lower=True, trans="T").T

    def sample(self, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """One model (A, V) from the posterior: V from Eq. 4.2.5, then A from Eq. 4.2.4 given V."""
        V = self.sample_covariance(rng)
        return self.sample_design(V, rng), V
