"""arena.rl.gprl (thesis Sec. 5.3's GP-RL): the sparse GP's mean against closed forms, the pendulum."""

import math

import numpy as np
import pytest

from arena.rl.core import Transition, rollout_transitions, run_episode, uniform_policy
from arena.rl.domains.pendulum import InvertedPendulum
from arena.rl.gprl import GPDynamics, GPMeanMDP, GPRLAgent, GPRLConfig, SparseGP
from arena.rl.lbrl import PENDULUM_BOX, pendulum_outcome, pendulum_value_features

VAR = np.array([0.5, 0.8])  # kernel variances per input dimension
NOISE = np.array([0.01, 0.04])  # noise variance per output


def gauss(X, Y, var=VAR):
    """The Gaussian kernel matrix k(x_i, y_k) = exp(-1/2 sum_d (x_id - y_kd)^2 / v_d), directly."""
    X, Y = np.asarray(X, float), np.asarray(Y, float)
    return np.exp(-0.5 * ((X[:, None, :] - Y[None, :, :]) ** 2 / var).sum(-1))


def toy(n, seed):
    rng = np.random.default_rng(seed)
    X = rng.uniform(-3, 3, (n, 2))
    Y = np.column_stack([np.sin(X[:, 0]), np.cos(X[:, 1])]) + 0.1 * rng.standard_normal((n, 2))
    return X, Y


def fitted(X, Y, nu):
    gp = SparseGP(VAR, NOISE, nu)
    for x, y in zip(X, Y):
        gp.update(x, y)
    return gp


def test_with_every_point_in_the_dictionary_the_mean_is_the_exact_gp_mean():
    X, Y = toy(40, 0)
    gp = fitted(X, Y, nu=1e-12)
    assert gp.size == 40
    Xs = np.random.default_rng(1).uniform(-3, 3, (25, 2))
    K, Ks = gauss(X, X), gauss(Xs, X)
    for j in range(2):  # k*(K + s_j^2 I)^-1 y_j
        np.testing.assert_allclose(
            gp.mean(Xs)[:, j], Ks @ np.linalg.solve(K + NOISE[j] * np.eye(40), Y[:, j]), atol=1e-9
        )


def test_when_the_dictionary_comes_first_the_mean_is_the_subset_of_regressors_mean():
    # well separated points all join the dictionary; then points near them never do, so every
    # ALD coefficient is taken on the final dictionary and the mean is exactly SoR's
    centres = np.array([[i, j] for i in (-2.0, 0.0, 2.0) for j in (-2.0, 0.0, 2.0)])
    X, Y = toy(150, 2)
    X = np.vstack([centres, centres[np.arange(150) % 9] + 0.15 * np.clip(X / 3, -1, 1)])
    Y = np.vstack([np.zeros((9, 2)), Y])
    gp = fitted(X, Y, nu=0.2)
    assert gp.size == 9 and np.allclose(gp.dictionary.points, centres)
    Xs = np.random.default_rng(3).uniform(-3, 3, (25, 2))
    KXD, KD, KsD = gauss(X, centres), gauss(centres, centres), gauss(Xs, centres)
    for j in range(2):  # k~*(K_DX K_XD + s_j^2 K~)^-1 K_DX y_j
        sor = KsD @ np.linalg.solve(KXD.T @ KXD + NOISE[j] * KD, KXD.T @ Y[:, j])
        np.testing.assert_allclose(gp.mean(Xs)[:, j], sor, atol=1e-9)


def test_online_updates_equal_the_batch_projected_solution_in_any_order():
    # the batch form: A's row i is K~_i^-1 k~_i(x_i) on the dictionary D_i of its time (e_i when
    # x_i joined), and m_j(x) = k~(x)^T K~^-1 (A^T A + s_j^2 K~^-1)^-1 A^T y_j
    X, Y = toy(300, 4)
    gp = fitted(X, Y, nu=0.05)
    D = gp.dictionary.points
    m = len(D)
    assert 10 < m < 300
    member = {tuple(d): i for i, d in enumerate(D)}
    A, joined = np.zeros((300, m)), 0
    for i, x in enumerate(X):
        if joined < m and tuple(x) == tuple(D[joined]):
            A[i, joined], joined = 1.0, joined + 1
        else:
            A[i, :joined] = np.linalg.solve(gauss(D[:joined], D[:joined]), gauss(D[:joined], [x])[:, 0])
    assert joined == m and len(member) == m
    KD_inv = np.linalg.inv(gauss(D, D))
    Xs = np.random.default_rng(5).uniform(-3, 3, (25, 2))
    for j in range(2):
        W = np.linalg.inv(A.T @ A + NOISE[j] * KD_inv)
        np.testing.assert_allclose(gp.W[j], W, atol=1e-8)  # the recursive W_j after 300 updates
        np.testing.assert_allclose(gp.mean(Xs)[:, j], gauss(Xs, D) @ KD_inv @ W @ A.T @ Y[:, j], atol=1e-8)


def test_fits_a_smooth_one_dimensional_dynamics():
    # s' = sin s + N(0, 0.1^2) from 400 uniform states on [-3, 3]: about 65 points per kernel
    # width (sd 0.7), so the posterior sd of the mean is about 0.1 / sqrt(65) = 0.012
    rng = np.random.default_rng(6)
    gp = SparseGP([0.5], [0.01], nu=0.01)
    for s in rng.uniform(-3, 3, 400):
        gp.update([s], [math.sin(s) + 0.1 * rng.standard_normal()])
    grid = np.linspace(-2.5, 2.5, 101)[:, None]
    assert np.abs(gp.mean(grid)[:, 0] - np.sin(grid[:, 0])).max() < 0.05
    assert gp.size < 25  # sparse: a handful of points per unit length


def test_mean_model_adds_the_increment_and_is_frozen_at_planning():
    config = GPRLConfig.pendulum()
    dynamics = GPDynamics(2, 3, config)
    dynamics.observe(Transition(np.array([0.0, 0.0]), 1, 0.0, np.array([0.1, 0.5])))
    mdp = dynamics.mean_mdp()
    S = np.array([[0.0, 0.0], [0.3, -0.2]])
    # one point: m(s) = k(s, 0) (0.1, 0.5) / (1 + s^2) per output, plus s
    k = np.exp(-0.5 * (S**2 / np.array(config.kernel_variances)).sum(1))
    expected = S + k[:, None] * np.array([0.1, 0.5]) / (1 + np.array(config.noise_variances))
    out = mdp.next_states(S, 1, 3, np.random.default_rng(0))
    assert out.shape == (3, 2, 2)
    np.testing.assert_allclose(out[2], expected, atol=1e-12)
    np.testing.assert_allclose(mdp.next_states(S, 0, 1, None)[0], S)  # no data for action 0: s' = s
    dynamics.observe(Transition(np.array([0.0, 0.0]), 1, 0.0, np.array([5.0, 5.0])))
    np.testing.assert_allclose(mdp.next_states(S, 1, 1, None)[0], expected, atol=1e-12)
    assert isinstance(mdp, GPMeanMDP) and mdp.n_actions == 3


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: SparseGP([1.0, -1.0], [0.1], 0.1), "kernel_variances"),
        (lambda: SparseGP([1.0], [0.0], 0.1), "noise_variances"),
        (lambda: SparseGP([1.0], [0.1], -0.1), "nu"),
        (lambda: SparseGP([1.0, 1.0], [0.1], 0.1).update([0.0], [0.0]), r"shape \(2,\)"),
        (lambda: SparseGP([1.0], [0.1], 0.1).update([0.0], [float("nan")]), "finite"),
        (lambda: SparseGP([1.0], [0.1], 0.1).mean(np.zeros((3, 2))), "1 columns"),
        (lambda: GPRLConfig(gamma=0.95), "kernel_variances"),
        (lambda: GPRLConfig.pendulum(noise_variances=(0.1,)), "noise_variances"),
        (lambda: GPRLConfig.pendulum(nu=1.5), "nu"),
        (lambda: GPRLConfig.pendulum(evaluation="td"), "evaluation"),
        (lambda: GPDynamics(3, 3, GPRLConfig.pendulum()), "one variance per state dimension"),
        (
            lambda: GPDynamics(2, 3, GPRLConfig.pendulum()).observe(Transition(np.zeros(2), 3, 0.0, np.zeros(2))),
            r"action must be in 0\.\.2",
        ),
        (
            lambda: GPRLAgent.offline_policy([], 3, pendulum_outcome, pendulum_value_features(), GPRLConfig.pendulum()),
            "at least one transition",
        ),
    ],
)
def test_bad_input_raises_a_clear_value_error(make, match):
    with pytest.raises(ValueError, match=match):
        make()


def pendulum_steps(seed, rollouts, **changes):
    env = InvertedPendulum()
    data = rollout_transitions(env, uniform_policy(3, seed=seed), rollouts, seed=seed, max_steps=40)
    policy = GPRLAgent.offline_policy(
        data,
        3,
        pendulum_outcome,
        pendulum_value_features(),
        GPRLConfig.pendulum(**changes),
        seed=seed,
        box=PENDULUM_BOX,
    )
    return run_episode(env, policy, seed=1000 + seed).steps


def test_offline_gprl_balances_the_pendulum_at_smoke_scale():
    # 10 random rollouts of horizon 40 (about 90 transitions) and a reduced ADP; a random
    # policy falls within about 10 steps, so 3000 steps are the planned policy's
    assert pendulum_steps(0, 10, n_states=1000, api_iterations=10) == 3000


@pytest.mark.slow
def test_offline_gprl_balances_the_pendulum_from_ten_random_rollouts():
    # Sec. 5.3's ADP (3000 states, 25 iterations); measured: 10 of 10 seeds balance (about 3 s each)
    assert sum(pendulum_steps(seed, 10) == 3000 for seed in range(5)) >= 4


@pytest.mark.slow
def test_online_gprl_balances_the_pendulum_within_five_episodes():
    for seed in range(3):
        env = InvertedPendulum()
        agent = GPRLAgent(
            2, 3, pendulum_outcome, pendulum_value_features(), GPRLConfig.pendulum(), seed=seed, box=PENDULUM_BOX
        )
        steps = [run_episode(env, agent, seed=100 * seed + k).steps for k in range(5)]
        assert steps[0] < 3000 and steps[-1] == 3000, (seed, steps)
