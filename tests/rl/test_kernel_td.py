"""ALD, GPTD, the fast RVM and RVMTD against their batch closed forms."""

import numpy as np
import pytest

from arena.rl.core import run_episode
from arena.rl.domains import BoyanChain
from arena.rl.gptd import GPTD, GPTDConfig
from arena.rl.kernel_agents import KernelEvaluation, KernelSarsa
from arena.rl.kernels import DeltaKernel, Dictionary, GaussianKernel, StateActionKernel, action_kernel, sa_point
from arena.rl.rvm import RVMConfig, fast_rvm
from arena.rl.rvmtd import RVMTD, RVMTDConfig


def random_episodes(rng, n_episodes, dim, max_len, truncate_every=3):
    """Random-walk trajectories; every ``truncate_every``-th episode is cut, the last one still runs."""
    out = []
    for e in range(n_episodes):
        T = int(rng.integers(2, max_len))
        xs = np.cumsum(rng.normal(0, 0.3, (T, dim)), axis=0) + rng.uniform(-2, 2, dim)
        out.append((xs, rng.normal(size=T), e % truncate_every != 1 and e != n_episodes - 1))
    return out


def feed(engine, episodes):
    for i, (xs, rs, terminated) in enumerate(episodes):
        engine.start(xs[0])
        for t in range(len(xs) - 1):
            engine.transition(rs[t], xs[t + 1])
        if terminated:
            engine.transition(rs[-1], None, True)
        elif i < len(episodes) - 1:
            engine.end_truncated()


def batch_alphas(kernel, nu, episodes):
    """alpha_i of every visited point (Eq. 2.1.11, e_new when added) and whether it was added."""
    d, out = Dictionary(kernel, nu), []
    for xs, _, _ in episodes:
        ep = []
        for x in xs:
            a, _, added = d.observe(x)
            ep.append((np.eye(d.size)[-1] if added else a, added))
        out.append(ep)
    pad = lambda a: np.pad(a, (0, d.size - len(a)))
    return d, [[(pad(a), added) for a, added in ep] for ep in out]


def test_ald_keeps_every_seen_point_within_nu():
    rng = np.random.default_rng(0)
    d = Dictionary(GaussianKernel([0.08, 0.0008]), nu=0.1)
    X = rng.uniform([-1.2, -0.07], [0.5, 0.07], size=(3000, 2))
    for x in X:
        d.observe(x)
    residuals = np.array([d.residual(x) for x in X])
    assert residuals.max() <= 0.1 and 10 < d.size < 300
    assert d.K_inv @ d.K == pytest.approx(np.eye(d.size), abs=1e-8)  # Eq. 2.2.15 kept K~^-1 exact
    assert d.residual(d.points[3]) == pytest.approx(0.0, abs=1e-10)


def test_the_empty_dictionary_spans_nothing():
    d = Dictionary(GaussianKernel([0.5]), nu=0.1)
    assert d.points.size == 0 and d.residual([0.3]) == 1.0  # |phi(x)|^2 = k(x, x) = 1 (Eq. 2.1.12)


def test_gptd_recursion_equals_the_batch_posterior():
    rng, gamma, sigma2, nu = np.random.default_rng(1), 0.9, 0.5, 0.05
    kernel = GaussianKernel([0.3])
    episodes = random_episodes(rng, 7, 1, 15)
    gptd = GPTD(kernel, GPTDConfig(nu=nu, sigma2=sigma2, gamma=gamma))
    feed(gptd, episodes)
    d, alphas = batch_alphas(kernel, nu, episodes)
    A = np.array([a for ep in alphas for a, _ in ep])
    rows, R, offset = [], [], 0
    for xs, rs, terminated in episodes:  # the episodic H of Eq. 2.2.37
        T = len(xs)
        for i in range(T - 1):
            h = np.zeros(len(A))
            h[offset + i], h[offset + i + 1] = 1.0, -gamma
            rows.append(h), R.append(rs[i])
        if terminated:
            h = np.zeros(len(A))
            h[offset + T - 1] = 1.0
            rows.append(h), R.append(rs[-1])
        offset += T
    H, R = np.array(rows), np.array(R)
    Ht = H @ A
    M = np.linalg.inv(Ht @ d.K @ Ht.T + sigma2 * H @ H.T)  # Eq. 2.1.18
    assert gptd.dictionary.size == d.size > 5
    assert gptd.q == pytest.approx(Ht.T @ M @ R, abs=1e-9)
    assert gptd.C == pytest.approx(Ht.T @ M @ Ht, abs=1e-9)
    x = np.array([0.3])
    k = d.k(x)
    assert gptd.variance(x) == pytest.approx(1.0 - k @ (Ht.T @ M @ Ht) @ k, abs=1e-9)  # Eq. 2.1.17


def test_rvmtd_recursion_equals_the_batch_quantities_over_a_long_trajectory():
    rng, gamma, nu = np.random.default_rng(2), 0.95, 0.05
    kernel = GaussianKernel([0.5, 0.5])
    episodes = random_episodes(rng, 40, 2, 80)
    model = RVMTD(kernel, RVMTDConfig(nu=nu, gamma=gamma, fit_every=10**9))
    feed(model, episodes)
    d, alphas = batch_alphas(kernel, nu, episodes)
    rows, R = [], []
    for (xs, rs, terminated), ep in zip(episodes, alphas):
        if ep[0][1]:
            rows.append(ep[0][0]), R.append(0.0)  # Alg. 2.2's P_1 = 1: a unit row for a new start point
        for i in range(len(xs) - 1):
            rows.append(ep[i][0] - gamma * ep[i + 1][0]), R.append(rs[i])  # h~ (Eqs. 2.2.10, 2.2.17)
        if terminated:
            rows.append(ep[-1][0]), R.append(rs[-1])  # Eq. 2.2.37
    Ht, R = np.array(rows), np.array(R)
    P = np.linalg.inv(Ht.T @ Ht)
    assert len(R) > 1500 and d.size > 100  # a long trajectory with dictionary growth
    assert np.abs(model.P - P).max() <= 1e-8 * np.abs(P).max()
    assert model.v == pytest.approx(Ht.T @ R, abs=1e-8)
    assert model.dictionary.K_inv == pytest.approx(np.linalg.inv(d.K), abs=1e-6)


def test_fast_rvm_recovers_a_line_exactly():
    x = np.linspace(0, 10, 21)
    fit = fast_rvm(np.column_stack([x, np.ones_like(x)]), x + 5)
    assert fit.converged and fit.weights == pytest.approx([1.0, 5.0], abs=1e-6)


@pytest.mark.parametrize("seed", range(3))
def test_fast_rvm_on_noisy_sinc(seed):
    rng = np.random.default_rng(seed)
    X = np.linspace(-10, 10, 101)
    y = np.sinc(X / np.pi) + rng.normal(0, 0.1, 101)
    basis = lambda Z: np.exp(-0.5 * (Z[:, None] - X[None, :]) ** 2 / 2.0**2)
    fit = fast_rvm(basis(X), y)
    X_test = np.linspace(-10, 10, 1001)
    mean, var = fit.predict(basis(X_test))
    assert fit.converged and len(fit.active) <= 12
    assert np.mean((mean - np.sinc(X_test / np.pi)) ** 2) < 0.01
    assert 1 / np.sqrt(fit.beta) == pytest.approx(0.1, rel=0.25)  # the noise level is recovered
    assert np.all(var >= 1 / fit.beta)  # Eq. 2.2.32


def test_fast_rvm_fixed_point_conditions():
    """At convergence every active xi_i = s_i^2 / (q_i^2 - s_i), every pruned q_i^2 <= s_i (Eqs. 2.2.34-2.2.36)."""
    rng = np.random.default_rng(5)
    X = np.sort(rng.uniform(-5, 5, 60))
    Phi = np.exp(-0.5 * (X[:, None] - X[None, :]) ** 2)
    y = np.sin(X) + rng.normal(0, 0.2, 60)
    fit = fast_rvm(Phi, y, RVMConfig(tol=1e-9, max_iterations=5000))
    act = fit.active
    C = np.eye(60) / fit.beta + Phi[:, act] @ np.diag(1 / fit.xi[act]) @ Phi[:, act].T  # Eq. 2.2.26
    Ci = np.linalg.inv(C)
    S, Q = np.einsum("ij,jk,ki->i", Phi.T, Ci, Phi), Phi.T @ Ci @ y
    xi = fit.xi
    s, q = S.copy(), Q.copy()
    s[act], q[act] = xi[act] * S[act] / (xi[act] - S[act]), xi[act] * Q[act] / (xi[act] - S[act])
    assert xi[act] == pytest.approx(s[act] ** 2 / (q[act] ** 2 - s[act]), rel=1e-4)
    pruned = np.setdiff1d(np.arange(60), act)
    assert np.all(q[pruned] ** 2 - s[pruned] <= 1e-6 * s[pruned])


def test_gptd_evaluates_boyans_chain():
    agent = KernelEvaluation(GPTD(DeltaKernel(), GPTDConfig(nu=0.1, sigma2=0.1, gamma=1.0)), n_actions=2, seed=0)
    for _ in range(300):
        run_episode(BoyanChain(13), agent)
    values = np.array([agent.value(s) for s in range(1, 13)])
    assert np.sqrt(np.mean((values + 2.0 * np.arange(1, 13)) ** 2)) < 1.0


def test_rvmtd_and_gptd_control_find_the_optimal_chain_policy():
    kernel = StateActionKernel(DeltaKernel(), action_kernel(2))
    engines = [GPTD(kernel, GPTDConfig(nu=0.1, sigma2=0.1, gamma=1.0)), RVMTD(kernel, RVMTDConfig(nu=0.1, gamma=1.0))]
    for engine in engines:
        agent = KernelSarsa(engine, 2, epsilon=0.2, seed=0)
        for _ in range(150):
            run_episode(BoyanChain(13), agent)
        assert run_episode(BoyanChain(13), agent, learn=False).total_reward == -18.0
        assert engine.dictionary.size == 2 * 12  # every (state, action) pair, no more
    assert engines[1].predictive(sa_point(12, 1))[1] > 0
