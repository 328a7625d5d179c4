"""Value and policy iteration against linear algebra on small random MDPs."""

import itertools

import numpy as np
import pytest

from arena.rl.domains import BoyanChain, random_mdp
from arena.rl.dp import policy_evaluation, policy_iteration, q_from_v, value_iteration


def brute_force_optimum(mdp):
    """max over all |A|^|S| deterministic policies of V^pi = (I - gamma P_pi)^-1 R_pi."""
    n_s, n_a = mdp.R.shape
    best = np.full(n_s, -np.inf)
    for policy in itertools.product(range(n_a), repeat=n_s):
        P = mdp.P[list(policy), np.arange(n_s)]
        R = mdp.R[np.arange(n_s), list(policy)]
        best = np.maximum(best, np.linalg.solve(np.eye(n_s) - mdp.gamma * P, R))
    return best


@pytest.mark.parametrize("seed", range(5))
def test_policy_iteration_finds_the_brute_force_optimum(seed):
    mdp = random_mdp(5, 3, gamma=0.9, seed=seed, branching=3 if seed % 2 else None)
    V, policy, _ = policy_iteration(mdp)
    assert V == pytest.approx(brute_force_optimum(mdp), abs=1e-10)
    assert V == pytest.approx(q_from_v(mdp, V).max(axis=1), abs=1e-10)  # Bellman optimality


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("epsilon", [1e-1, 1e-3, 1e-8])
def test_value_iteration_respects_the_epsilon_bound(seed, epsilon):
    mdp = random_mdp(8, 3, gamma=0.95, seed=100 + seed)
    V_star, _, _ = policy_iteration(mdp)
    result = value_iteration(mdp, epsilon)
    loss = np.abs(policy_evaluation(mdp, result.policy) - V_star).max()
    assert result.loss_bound == pytest.approx(2 * epsilon * 0.95 / 0.05)
    assert loss < result.loss_bound
    assert np.abs(result.V - V_star).max() < epsilon * 0.95 / 0.05  # ||V_k+1 - V*|| <= gamma/(1-gamma) eps
    if epsilon == 1e-8:
        assert result.V == pytest.approx(V_star, abs=1e-6)


def test_policy_evaluation_of_a_stochastic_policy_equals_the_closed_form():
    mdp = random_mdp(6, 2, gamma=0.8, seed=7)
    pi = np.random.default_rng(0).dirichlet([1, 1], size=6)
    P = np.einsum("sa,ast->st", pi, mdp.P)
    R = (pi * mdp.R).sum(axis=1)
    assert policy_evaluation(mdp, pi) == pytest.approx(np.linalg.solve(np.eye(6) - 0.8 * P, R))


def test_dp_on_boyan_chain_with_terminal_state_and_gamma_one():
    mdp = BoyanChain(13).to_mdp()
    V, policy, _ = policy_iteration(mdp)
    # optimal: jump two states (reward -3 for two states) as long as possible
    expected = np.array([0, -2, -3, -5, -6, -8, -9, -11, -12, -14, -15, -17, -18.0])
    assert V == pytest.approx(expected)
    assert value_iteration(mdp, 1e-9).V == pytest.approx(expected)
    assert policy_evaluation(mdp, np.full((13, 2), 0.5)) == pytest.approx(-2.0 * np.arange(13))
