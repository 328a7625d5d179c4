"""AngryBER's Bayesian ensemble: 35 linear regressors, UCB target selection, online learning
(thesis Secs. 7.3.4 and 7.3.6, Eqs. 7.3.3-7.3.15, Algorithm 7.2 steps 5 and 8).

A shot's score t at a target with features x is modelled as t = w^T phi(x) + eps with
eps ~ N(0, 1/beta) (Eq. 7.3.1) and the prior w ~ N(0, alpha^-1 I) (Eq. 7.3.4); one
regressor per (target class, bird) pair, all sharing one :class:`GaussianBasis`. ``by_trajectory``
(off by default, beyond the thesis, docs/agents.md section 10) splits each pair by the
trajectory, low or high, into 70 arms.

**Hyperparameters** (the thesis gives no values; ours follow from the score scale of our
levels, docs/level-format.md section 5: a pig 5000, a destroyed block 500; a shot earns from 0 to about
30,000, plus 10,000 per unused bird on the shot that wins the level):

- ``BETA = 1 / 5000^2``: the noise standard deviation is one pig. Two shots at the
  same node with the same bird differ mostly by whether a pig falls (the physics is
  chaotic), so a pig's score is the typical spread of a shot's score around its mean.
- ``ALPHA = 1 / 10000^2``: a weight's prior standard deviation is 10,000, the score of
  two pigs. The basis values sum to 1 (1 at a centre far from the others), so the
  prior lets one shot's value range over the whole typical scale of shot scores, yet
  stays proper. The posterior mean depends only on alpha / beta = 0.25: the prior
  weighs as a quarter of one observation at a basis centre, so one shot at a fresh
  node moves its prediction to 80 % of the score seen (learning is fast, as a 3-minute
  level needs).
- ``C = 3000`` (Eq. 7.3.10, the thesis' value): on the same score scale, the
  exploration bonus of an arm played 30 times in 1000 plays is about 2000.

**Numerics.** A regressor keeps the posterior in information form: the precision
A_n = Sigma_n^-1 and the vector b_n = A_n mu_n. Eqs. 7.3.14-7.3.15 become the exact
rank-one sums A_{n+1} = A_n + beta phi phi^T and b_{n+1} = b_n + beta t phi, so after n
updates A_n = alpha I + beta Phi_n^T Phi_n and b_n = beta Phi_n^T t_n exactly as in the
batch Eq. 7.3.6, with no accumulated drift however many shots are learned. mu_n is
then solved from a Cholesky factor of A_n (0.2 ms for M = 150); the same factor gives
the predictive variance (Eq. 7.3.8) without forming Sigma. A Sherman-Morrison update of
Sigma would be O(M^2) instead of O(M^3), but subtracting rank-one terms from Sigma
loses symmetry and positive definiteness over thousands of updates, and the cost here
is far below a decision's budget.

**UCB** (Eq. 7.3.10): value = mu_k^T phi(x) + C sqrt(2 ln N / n_k) with N the total plays
and n_k those of the candidate's regressor. An unplayed regressor (n_k = 0) has an
infinite bonus: it is played first (the UCB1 convention of playing every arm once).
Before any play (N = 0) every arm is unplayed. Ties go to the larger predicted mean,
then to the earlier candidate (an unplayed regressor predicts 0, so among unplayed arms
the earlier candidate wins).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np
from scipy.linalg import cho_solve, solve_triangular

from arena.bots import modelfile
from arena.bots.angryber.basis import GaussianBasis

TARGET_CLASSES = ("ice", "wood", "stone", "rolling_stone", "rolling_wood", "pig", "tnt")
BIRDS = ("red", "blue", "yellow", "black", "white")
TRAJECTORIES = ("low", "high")  # the arms of an ensemble split by trajectory (docs/agents.md, section 10)
ALPHA = 1.0 / 10_000**2  # prior precision of a weight (score^-2)
BETA = 1.0 / 5_000**2  # noise precision of a shot's score (score^-2)
C_UCB = 3000.0  # the thesis' exploration constant (score units)
FORMAT = "arena-angryber-model"
VERSION = 1

# (target class, bird, feature vector x), and the trajectory ("low" without) after x for an ensemble split by it
Candidate = tuple[str, str, np.ndarray] | tuple[str, str, np.ndarray, str]


def batch_posterior(Phi: np.ndarray, t: np.ndarray, alpha: float, beta: float) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 7.3.6 as written: Sigma = (beta Phi^T Phi + alpha I)^-1, mu = beta Sigma Phi^T t."""
    Phi = np.atleast_2d(np.asarray(Phi, dtype=float))
    Sigma = np.linalg.inv(beta * Phi.T @ Phi + alpha * np.eye(Phi.shape[1]))
    return beta * Sigma @ Phi.T @ np.asarray(t, dtype=float), Sigma


class BayesianRegressor:
    """One Bayesian linear regressor over M basis values, learned one shot at a time.

    With alpha = 1, beta = 2 and one score 3 at phi = (1): Sigma = 1 / (1 + 2) and
    mu = 2 * 3 / 3 = 2 (Eq. 7.3.6); the predictive variance is 1/2 + 1/3 (Eq. 7.3.8).

    >>> reg = BayesianRegressor(1, alpha=1.0, beta=2.0)
    >>> reg.update(np.array([1.0]), 3.0)
    >>> reg.n, round(float(reg.mu[0]), 12), round(float(reg.variance(np.array([1.0]))), 12)
    (1, 2.0, 0.833333333333)
    """

    def __init__(self, M: int, alpha: float = ALPHA, beta: float = BETA) -> None:
        if not (alpha > 0 and beta > 0 and np.isfinite(alpha) and np.isfinite(beta)):
            raise ValueError(f"BayesianRegressor: alpha and beta must be finite and positive, got {alpha}, {beta}")
        if M < 1:
            raise ValueError(f"BayesianRegressor: M must be at least 1, got {M}")
        self.alpha, self.beta = float(alpha), float(beta)
        self.n = 0  # observations learned (the arm's plays n_k)
        self.precision = alpha * np.eye(M)  # A_n = Sigma_n^-1
        self._info = np.zeros(M)  # b_n = A_n mu_n
        self.mu = np.zeros(M)
        self._chol = np.sqrt(alpha) * np.eye(M)  # lower Cholesky factor of A_n

    @classmethod
    def from_state(cls, precision: np.ndarray, mu: np.ndarray, n: int, alpha: float, beta: float) -> BayesianRegressor:
        """A regressor with a stored posterior (symmetric precision A_n, mean mu_n, n
        observations); ValueError when A_n is not positive definite."""
        M = len(mu)
        reg = cls(M, alpha, beta)
        precision = np.array(precision, dtype=float)
        if precision.shape != (M, M) or n < 0:
            raise ValueError(f"precision of shape {precision.shape} for {M} weights, n = {n}")
        try:
            reg._chol = np.linalg.cholesky(precision)
        except np.linalg.LinAlgError:
            raise ValueError("precision is not positive definite") from None
        reg.precision, reg.mu, reg.n = precision, np.array(mu, dtype=float), int(n)
        reg._info = precision @ reg.mu
        return reg

    @property
    def M(self) -> int:
        return len(self.mu)

    @property
    def covariance(self) -> np.ndarray:
        """Sigma_n, the posterior covariance of the weights."""
        return cho_solve((self._chol, True), np.eye(self.M), check_finite=False)

    def update(self, phi: np.ndarray, t: float) -> None:
        """Learn one observation: the score ``t`` at basis values ``phi`` (Eqs. 7.3.14-7.3.15)."""
        phi = np.asarray(phi, dtype=float)
        if phi.shape != (self.M,) or not np.all(np.isfinite(phi)):
            raise ValueError(f"update: phi must be {self.M} finite basis values, got shape {phi.shape}")
        if not np.isfinite(t):
            raise ValueError(f"update: the score must be finite, got {t!r}")
        self.precision += self.beta * np.outer(phi, phi)
        self._info += self.beta * float(t) * phi
        self._chol = np.linalg.cholesky(self.precision)
        self.mu = cho_solve((self._chol, True), self._info, check_finite=False)
        self.n += 1

    def mean(self, phi: np.ndarray) -> np.ndarray:
        """The predicted score mu_n^T phi (Eq. 7.3.9) at one (M) or many (n x M) basis vectors."""
        return np.asarray(phi, dtype=float) @ self.mu

    def variance(self, phi: np.ndarray) -> np.ndarray:
        """The predictive variance 1/beta + phi^T Sigma_n phi (Eq. 7.3.8), one or many."""
        phi = np.asarray(phi, dtype=float)
        z = solve_triangular(self._chol, np.atleast_2d(phi).T, lower=True, check_finite=False)
        out = 1.0 / self.beta + np.sum(z * z, axis=0)
        return out[0] if phi.ndim == 1 else out


def ranking(value: np.ndarray, mean: np.ndarray) -> np.ndarray:
    """Candidate indices from the largest UCB value down; ties: the larger mean, then the earlier."""
    return np.lexsort((np.arange(len(value)), -mean, -value))


def _check_key(target_class: str, bird: str) -> None:
    if target_class not in TARGET_CLASSES:
        raise ValueError(f"unknown target class {target_class!r} (expected one of {', '.join(TARGET_CLASSES)})")
    if bird not in BIRDS:
        raise ValueError(f"unknown bird {bird!r} (expected one of {', '.join(BIRDS)})")


class Ensemble:
    """The 35 regressors, one per (target class, bird), over one shared basis; UCB and learning.

    ``variant`` names the feature set the basis was fitted on (e.g. "angryber2"), so a
    loaded model can be checked against the agent that uses it.
    """

    def __init__(
        self,
        basis: GaussianBasis,
        *,
        variant: str = "",
        alpha: float = ALPHA,
        beta: float = BETA,
        C: float = C_UCB,
        by_trajectory: bool = False,
    ) -> None:
        if not (C >= 0 and np.isfinite(C)):
            raise ValueError(f"Ensemble: C must be finite and non-negative, got {C!r}")
        self.basis, self.variant, self.alpha, self.beta, self.C = basis, variant, float(alpha), float(beta), float(C)
        self.by_trajectory = by_trajectory  # one regressor per (target class, bird, trajectory): 70 arms
        self.regressors = {key: BayesianRegressor(basis.M, alpha, beta) for key in self._keys()}

    @property
    def N(self) -> int:
        """Total plays so far: the sum of every regressor's plays."""
        return sum(r.n for r in self.regressors.values())

    def regressor(self, target_class: str, bird: str, trajectory: str = "low") -> BayesianRegressor:
        """The regressor of one (target class, bird) pair (and ``trajectory``, when split by it)."""
        _check_key(target_class, bird)
        if trajectory not in TRAJECTORIES:
            raise ValueError(f"unknown trajectory {trajectory!r} (expected one of {', '.join(TRAJECTORIES)})")
        return self.regressors[(target_class, bird, trajectory) if self.by_trajectory else (target_class, bird)]

    def _evaluate(self, candidates: Sequence[Candidate]) -> tuple[list[BayesianRegressor], np.ndarray]:
        if len(candidates) == 0:
            raise ValueError("no candidates to evaluate")
        regs = [self.regressor(*c[:2], *c[3:]) for c in candidates]
        try:
            X = np.array([np.asarray(c[2], dtype=float) for c in candidates])
        except ValueError:
            X = np.empty(0)
        if X.ndim != 2:
            raise ValueError(f"candidates' feature vectors must all have length {self.basis.D}")
        return regs, self.basis.phi(X)

    def predict(self, candidates: Sequence[Candidate]) -> tuple[np.ndarray, np.ndarray]:
        """Each candidate's predicted score and predictive variance (Eqs. 7.3.7-7.3.9)."""
        mean, variance, _, _ = self.assess(candidates)
        return mean, variance

    def ucb(self, candidates: Sequence[Candidate]) -> np.ndarray:
        """Eq. 7.3.10's value of each candidate (inf for an unplayed regressor)."""
        return self._ucb(*self._evaluate(candidates))[0]

    def choose(self, candidates: Sequence[Candidate]) -> int:
        """The index of the candidate Eq. 7.3.10 picks (ties: larger mean, then earlier)."""
        value, mean = self._ucb(*self._evaluate(candidates))
        return int(ranking(value, mean)[0])

    def assess(self, candidates: Sequence[Candidate]) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
        """Everything a decision needs from one evaluation of the basis: each candidate's
        predicted score, predictive variance and UCB value, and the index :meth:`choose` picks."""
        regs, Phi = self._evaluate(candidates)
        value, mean = self._ucb(regs, Phi)
        variance = np.array([r.variance(p) for r, p in zip(regs, Phi)])
        return mean, variance, value, int(ranking(value, mean)[0])

    def _ucb(self, regs: list[BayesianRegressor], Phi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        mean = np.einsum("nm,nm->n", Phi, np.array([r.mu for r in regs]))
        plays = np.array([r.n for r in regs], dtype=float)
        bonus = np.full(len(regs), np.inf)
        played = plays > 0
        if played.any():  # then N >= 1
            bonus[played] = self.C * np.sqrt(2.0 * math.log(self.N) / plays[played])
        return mean + bonus, mean

    def update(self, target_class: str, bird: str, x: np.ndarray, score: float, trajectory: str = "low") -> None:
        """Online learning after a shot at a target with features ``x`` that earned ``score``
        (Eqs. 7.3.14-7.3.15): the pair's regressor learns it; its n and N grow by one."""
        self.regressor(target_class, bird, trajectory).update(self.basis.phi(np.asarray(x, dtype=float)), score)

    def save(self, path: str | Path) -> None:
        """Write the whole learned state (basis, every regressor, N, C, alpha, beta, variant)
        to one compressed .npz; a precision matrix is symmetric, so only its upper triangle
        (row by row) is stored: 35 x 11,325 numbers for M = 150, about 3 MB."""
        regs = [self.regressors[k] for k in self._keys()]
        modelfile.write(
            path,
            FORMAT,
            VERSION,
            {
                **self.basis.to_arrays(),
                "variant": np.str_(self.variant),
                "alpha": np.float64(self.alpha),
                "beta": np.float64(self.beta),
                "C": np.float64(self.C),
                "N": np.int64(self.N),
                "target_classes": np.array(TARGET_CLASSES),
                "birds": np.array(BIRDS),
                "trajectories": np.array(TRAJECTORIES if self.by_trajectory else ("",)),
                "precision_upper": np.array([r.precision[np.triu_indices(self.basis.M)] for r in regs]),
                "mu": np.array([r.mu for r in regs]),
                "n": np.array([r.n for r in regs], dtype=np.int64),
            },
        )

    @classmethod
    def load(cls, path: str | Path) -> Ensemble:
        """Read a state written by :meth:`save`; a wrong or corrupt file raises ModelFileError."""
        entries = modelfile.read(path, FORMAT, VERSION)
        basis = GaussianBasis.from_arrays(entries, path)
        ways = tuple(str(s) for s in entries["trajectories"]) if "trajectories" in entries else ("",)
        if ways not in (("",), TRAJECTORIES):
            raise modelfile.ModelFileError(f"{path}: trajectories {ways} are neither none nor {TRAJECTORIES}")
        by_trajectory = ways == TRAJECTORIES
        K, M = len(TARGET_CLASSES) * len(BIRDS) * len(ways), basis.M
        for name, order in (("target_classes", TARGET_CLASSES), ("birds", BIRDS)):
            stored = tuple(str(s) for s in modelfile.entry(entries, name, (-1,), path, kind="U"))
            if stored != order:
                raise modelfile.ModelFileError(f"{path}: {name} {stored} differ from this agent's {order}")
        scalar = {name: modelfile.entry(entries, name, (), path) for name in ("alpha", "beta", "C")}
        variant = str(modelfile.entry(entries, "variant", (), path, kind="U"))
        upper = np.triu_indices(M)
        packed = modelfile.entry(entries, "precision_upper", (K, len(upper[0])), path)
        precision = np.zeros((K, M, M))
        precision[:, upper[0], upper[1]] = packed
        precision[:, upper[1], upper[0]] = packed
        mu = modelfile.entry(entries, "mu", (K, M), path)
        n = modelfile.entry(entries, "n", (K,), path, kind="i")
        N = int(modelfile.entry(entries, "N", (), path, kind="i"))
        if np.any(n < 0) or N != int(n.sum()):
            raise modelfile.ModelFileError(f"{path}: plays n (sum {int(n.sum())}) and N = {N} disagree")
        try:
            model = cls(
                basis,
                variant=variant,
                alpha=float(scalar["alpha"]),
                beta=float(scalar["beta"]),
                C=float(scalar["C"]),
                by_trajectory=by_trajectory,
            )
            for k, key in enumerate(model._keys()):
                try:
                    model.regressors[key] = BayesianRegressor.from_state(
                        precision[k], mu[k], int(n[k]), model.alpha, model.beta
                    )
                except ValueError as exc:
                    raise ValueError(f"regressor {key}: {exc}") from None
        except ValueError as exc:
            raise modelfile.ModelFileError(f"{path}: {exc}") from None
        return model

    def _keys(self) -> Iterable[tuple[str, ...]]:
        """Every arm's key, in the file's order: (target class, bird), and the trajectory when
        the ensemble is split by it."""
        if self.by_trajectory:
            return ((c, b, w) for c in TARGET_CLASSES for b in BIRDS for w in TRAJECTORIES)
        return ((c, b) for c in TARGET_CLASSES for b in BIRDS)
