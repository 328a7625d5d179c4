"""The fast RVM's optimised linear algebra computes what the direct transcription of
Eqs. 2.2.28-2.2.36 computes: a slow reference, kept here, and RVMTD control on mountain car."""

import numpy as np
import pytest

from arena.rl.core import run_episode
from arena.rl.domains import THESIS, MountainCar
from arena.rl.kernel_agents import KernelSarsa
from arena.rl.kernels import GaussianKernel, StateActionKernel, action_kernel
from arena.rl.rvm import RVMConfig, _posterior, fast_rvm
from arena.rl.rvmtd import RVMTD, RVMTDConfig


def reference_rvm(Phi, y, config, xi0=None, beta0=None):
    """Tipping & Faul's iteration written straight from the equations, every matrix formed
    explicitly: Sigma = (beta Phi^T Phi + Xi)^-1 by a general inverse (Eq. 2.2.29), mu (Eq. 2.2.28),
    S_i = beta phi_i^T phi_i - beta^2 phi_i^T Phi_a Sigma Phi_a^T phi_i and Q_i likewise (App. A.2 applied
    to C^-1), s_i, q_i (Eq. 2.2.34), the optimum xi_i (Eqs. 2.2.35-2.2.36), the likelihood change of
    Eq. 2.2.33 for each candidate, and beta by Eq. 2.2.31. Returns (xi, mu, beta, iterations)."""
    N, M = Phi.shape
    var_y = max(float(np.var(y)), 1e-12)
    beta_cap = config.beta_max / var_y
    beta = min(beta0 if beta0 is not None else 1.0 / (0.01 * var_y), beta_cap)
    xi = np.full(M, np.inf) if xi0 is None else np.array(xi0, float)
    norms = np.maximum(np.sum(Phi * Phi, axis=0), 1e-300)
    if not np.isfinite(xi).any():
        proj = Phi.T @ y
        i = int(np.argmax(proj**2 / norms))
        xi[i] = norms[i] / max(proj[i] ** 2 / norms[i] - 1.0 / beta, 1e-12 * norms[i])

    def posterior(act):
        Pa = Phi[:, act]
        Sigma = np.linalg.inv(beta * Pa.T @ Pa + np.diag(xi[act]))
        return Sigma, beta * Sigma @ Pa.T @ y

    def ell(x, s_i, q_i):  # Eq. 2.2.33; x = inf is the pruned basis function's 0
        return 0.0 if np.isinf(x) else 0.5 * (np.log(x) - np.log(x + s_i) + q_i**2 / (x + s_i))

    for it in range(1, config.max_iterations + 1):
        act = np.flatnonzero(np.isfinite(xi))
        Sigma, mu = posterior(act)
        Pa = Phi[:, act]
        S, Q, s, q = np.empty(M), np.empty(M), np.empty(M), np.empty(M)
        for i in range(M):
            u = Pa.T @ Phi[:, i]
            S[i] = beta * norms[i] - beta**2 * u @ Sigma @ u
            Q[i] = beta * Phi[:, i] @ y - beta**2 * u @ Sigma @ (Pa.T @ y)
            if np.isfinite(xi[i]):
                s[i], q[i] = xi[i] * S[i] / (xi[i] - S[i]), xi[i] * Q[i] / (xi[i] - S[i])
            else:
                s[i], q[i] = S[i], Q[i]
        theta = q * q - s
        xi_new = np.where(theta > 0, s * s / np.where(theta > 0, theta, 1.0), np.inf)
        gain = np.full(M, -np.inf)
        for i in range(M):
            if np.isfinite(xi[i]) and theta[i] <= 0 and len(act) == 1:
                continue  # the last basis function is never deleted
            if np.isinf(xi[i]) and theta[i] <= 0:
                continue
            gain[i] = ell(xi_new[i], s[i], q[i]) - ell(xi[i], s[i], q[i])
        re = np.isfinite(xi) & (theta > 0)
        structural = ((np.isinf(xi) & (theta > 0)) | (np.isfinite(xi) & (theta <= 0))) & (gain > config.min_gain)
        small = np.all(np.abs(np.log(xi_new[re] / xi[re])) < config.tol) if re.any() else True
        if not structural.any() and small:
            break
        j = int(np.argmax(gain))
        if gain[j] == -np.inf:
            break
        if config.update_beta:
            resid = y - Pa @ mu
            gamma_sum = float(np.sum(1.0 - xi[act] * np.diag(Sigma)))
            beta = min(max(N - gamma_sum, 1e-12) / max(resid @ resid, 1e-300), beta_cap)
        xi[j] = xi_new[j]
    act = np.flatnonzero(np.isfinite(xi))
    return xi, posterior(act)[1], beta, it


def test_posterior_is_the_inverse_of_eq_2_2_29():
    rng = np.random.default_rng(4)
    Phi, y = rng.normal(size=(30, 8)), rng.normal(size=30)
    xi, beta = rng.uniform(0.1, 3.0, 8), 2.5
    Sigma, mu = _posterior(Phi.T @ Phi, Phi.T @ y, xi, beta)
    expected = np.linalg.inv(beta * Phi.T @ Phi + np.diag(xi))
    assert Sigma == pytest.approx(expected, rel=1e-10, abs=1e-12) and np.array_equal(Sigma, Sigma.T)
    assert mu == pytest.approx(beta * expected @ Phi.T @ y, rel=1e-10)


def test_fast_rvm_matches_the_reference_on_random_regressions():
    rng = np.random.default_rng(5)
    for _ in range(4):
        x = rng.uniform(-3, 3, 40)
        Phi = np.exp(-0.5 * (x[:, None] - x[None, :]) ** 2)
        y = np.sinc(x) + rng.normal(0, 0.1, 40)
        fit = fast_rvm(Phi, y, RVMConfig(max_iterations=200))
        xi, mu, beta, iterations = reference_rvm(Phi, y, RVMConfig(max_iterations=200))
        assert fit.iterations == iterations and np.array_equal(np.isfinite(fit.xi), np.isfinite(xi))
        assert fit.xi[fit.active] == pytest.approx(xi[fit.active], rel=1e-5)  # round-off over 200 re-estimations
        assert fit.mu == pytest.approx(mu, rel=1e-5, abs=1e-9) and fit.beta == pytest.approx(beta, rel=1e-5)


def test_rvmtd_on_mountain_car_refits_as_the_reference_does():
    """Sec. 2.3's mountain-car control (state kernel widths 0.08, 0.0008; nu = 0.1; gamma = 0.99), seed 0:
    at every warm-started re-fit (each 5 transitions) the fast RVM and the reference agree."""
    engine = RVMTD(
        StateActionKernel(GaussianKernel([0.08, 0.0008]), action_kernel(3)),
        RVMTDConfig(nu=0.1, gamma=0.99, fit_every=10**9),
    )
    agent = KernelSarsa(engine, 3, epsilon=0.1, seed=0)
    config, refits, steps = engine.config.rvm, 0, 0

    class Refitting:  # the agent, with RVMTD's every-5-transitions re-fit checked against the reference
        act, greedy = agent.act, agent.greedy

        def observe(self, t):
            nonlocal refits, steps
            agent.observe(t)
            steps += 1
            if steps % 5:
                return
            n, fit = engine.dictionary.size, engine.fit
            xi0 = None if fit is None else np.concatenate([fit.xi, np.full(n - len(fit.xi), np.inf)])
            xi, mu, beta, iterations = reference_rvm(
                engine.dictionary.K, engine.y, config, xi0, None if fit is None else fit.beta
            )
            new = engine.refit()
            assert new.iterations == iterations and np.array_equal(np.isfinite(new.xi), np.isfinite(xi))
            assert new.xi[new.active] == pytest.approx(xi[new.active], rel=1e-5)
            assert new.mu == pytest.approx(mu, rel=1e-5, abs=1e-8) and new.beta == pytest.approx(beta, rel=1e-5)
            refits += 1

    result = run_episode(MountainCar(THESIS), Refitting(), seed=0, max_steps=200)
    assert result.steps == 200 and refits == 40 and engine.dictionary.size > 20
    K = engine.dictionary.K  # the Gram matrix grown by borders is K~^T K~
    assert engine._grown_gram() == pytest.approx(K.T @ K, rel=1e-12, abs=1e-12)


def test_fast_rvm_checks_the_shape_of_a_given_gram_matrix():
    Phi = np.eye(3)
    with pytest.raises(ValueError, match=r"gram must be Phi\^T Phi, shape \(3, 3\), got \(2, 2\)"):
        fast_rvm(Phi, np.ones(3), gram=np.eye(2))
