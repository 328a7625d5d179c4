"""Online EM clustering and the cluster model of chapter 3."""

import math

import numpy as np
import pytest

from arena.rl.core import Transition, run_episode, uniform_policy
from arena.rl.domains import BoyanChain, PuddleWorld
from arena.rl.features import RBFGrid
from arena.rl.lstd import lstd
from arena.rl.online_em import ClusterModel, OnlineEMAgent, OnlineEMConfig, OnlineMixture


def two_clusters(config=OnlineEMConfig(step_size=0.1, nu=0.01)):
    mix = OnlineMixture(1, 2, config)
    mix.add(np.array([0.0]), 0, np.array([[1.0]]))
    mix.add(np.array([2.0]), 1, np.array([[0.5]]))
    return mix


def test_e_step_and_m_step_by_hand():
    mix = two_clusters()
    assert mix.u.tolist() == pytest.approx([0.9, 0.1])  # the new cluster gets lambda
    assert mix.rho == pytest.approx(np.array([[0.9, 0.1], [0.1, 0.9]]))
    s, a = np.array([1.0]), 0
    # z_j ~ u_j N(1 | mu_j, Sigma_j) rho_ja (Eq. 3.1.7)
    p0 = 0.9 * math.exp(-0.5 * 1.0) / math.sqrt(2 * math.pi * 1.0) * 0.9
    p1 = 0.1 * math.exp(-0.5 * 1.0 / 0.5) / math.sqrt(2 * math.pi * 0.5) * 0.1
    z = np.array([p0, p1]) / (p0 + p1)
    assert mix.responsibilities(s, a) == pytest.approx(z)
    assert mix.kernel(s, a) == pytest.approx([math.exp(-0.5) * 0.9, math.exp(-1.0) * 0.1])  # Eq. 3.1.9
    winner = mix.observe(s, a)
    assert winner == 0 and mix.size == 2
    lam = 0.1
    assert mix.u == pytest.approx(0.9 * np.array([0.9, 0.1]) + lam * z)  # Eq. 3.1.10
    mu = np.array([0.0 + lam * z[0] * 1.0, 2.0 + lam * z[1] * (1.0 - 2.0)])
    assert mix.mu.ravel() == pytest.approx(mu)  # Eq. 3.1.11
    cov = np.array([1.0 + lam * z[0] * ((1 - mu[0]) ** 2 - 1.0), 0.5 + lam * z[1] * ((1 - mu[1]) ** 2 - 0.5)])
    assert mix.cov.ravel() == pytest.approx(cov)  # Eq. 3.1.12
    counts = np.array([[0.9 + z[0], 0.1], [0.1 + z[1], 0.9]])
    assert mix.rho == pytest.approx(counts / counts.sum(axis=1, keepdims=True))  # Eq. 3.1.13


def test_a_cluster_is_created_below_the_threshold():
    mix = two_clusters(OnlineEMConfig(step_size=0.1, nu=0.7, xi=0.8))
    mix.observe(np.array([0.1]), 0)  # k = exp(-0.005) 0.9 > 0.7: no new cluster
    assert mix.size == 2
    mix.observe(np.array([0.05]), 1)  # right place, other action: k ~ 0.1 < 0.7
    assert mix.size == 3
    assert mix.rho[2, 1] > 0.8  # xi = 0.8 on a (pseudo-count 1), then one M-step adds z to it
    mix.observe(np.array([5.0]), 1)
    assert mix.size == 4
    assert mix.mu[3, 0] == pytest.approx(5.0)
    assert mix.cov[3, 0, 0] <= 0.5 / 2 + 1e-9  # Sigma_new = Sigma_j* / 2, then the M-step shrinks it


def test_segment_statistics_by_hand():
    model = ClusterModel(gamma=0.5)
    # winners 0, 0, 1, 0 then absorbing; rewards 1, 2, 3, 4
    for j, r, term in [(0, 1.0, False), (0, 2.0, False), (1, 3.0, False), (0, 4.0, True)]:
        model.observe(j, r, 2, term, False)
    assert model.n.tolist() == [[0, 1, 1], [1, 0, 0]]
    assert model.t_bar[0, 1] == 2 and model.R_bar[0, 1] == 1.0 + 0.5 * 2.0  # discounted segment return
    assert model.R_bar[1, 0] == 3.0 and model.R_bar[0, 2] == 4.0
    H, R, seen = model.linear_system()
    assert H == pytest.approx(np.array([[1.0, -0.5 * 0.5**2], [-1.0 * 0.5, 1.0]]))  # Eq. 3.2.3
    assert R == pytest.approx([0.5 * 2.0 + 0.5 * 4.0, 3.0])  # Eq. 3.2.2


@pytest.mark.parametrize(
    "domain, dim, n_actions, kwargs",
    [
        (BoyanChain(13), 1, 2, dict(gamma=1.0, min_var=0.01)),
        (PuddleWorld(), 2, 4, dict(gamma=0.999, initial_var=0.01, min_var=0.0025, solve_every=50, max_clusters=150)),
    ],
)
def test_model_statistics_are_consistent(domain, dim, n_actions, kwargs):
    agent = OnlineEMAgent(dim, n_actions, OnlineEMConfig(epsilon=0.3, **kwargs), seed=0)
    winners, segments = [], 0
    original = agent.mixture.observe

    def spy(s, a):
        winners.append(original(s, a))
        return winners[-1]

    agent.mixture.observe = spy
    for episode in range(12):
        start = len(winners)
        result = run_episode(domain, agent, seed=episode, max_steps=100)
        ep = winners[start:]
        segments += sum(a != b for a, b in zip(ep, ep[1:])) + int(result.terminated)
    model = agent.model
    assert model.n.sum() == segments  # every completed segment counted once
    assert model.visits == pytest.approx(model.n.sum(axis=1))
    P = model.transition_probabilities()
    visited = model.visits > 0
    assert P[visited].sum(axis=1) == pytest.approx(1.0) and np.all(P[~visited] == 0)
    assert np.all(model.t_bar[model.n > 0] >= 1) and np.all(np.diag(model.n[:, :-1]) == 0)
    assert agent.mixture.u.sum() == pytest.approx(1.0)
    assert agent.mixture.rho.sum(axis=1) == pytest.approx(1.0)


def test_solution_satisfies_the_cluster_bellman_equations():
    agent = OnlineEMAgent(
        1, 2, OnlineEMConfig(gamma=1.0, min_var=0.01, reg=1e-12), policy=uniform_policy(2, seed=1), seed=1
    )
    for _ in range(100):
        run_episode(BoyanChain(13), agent)
    H, R, seen = agent.model.linear_system()
    Phi = agent.mixture.design()
    q = Phi.T @ agent.w  # Eq. 3.2.5
    assert np.abs(H[seen] @ q - R[seen]).max() < 1e-6  # Eq. 3.2.4 holds where there is data


def test_policy_evaluation_on_boyans_chain():
    agent = OnlineEMAgent(
        1, 2, OnlineEMConfig(gamma=1.0, min_var=0.01, reg=1e-8), policy=uniform_policy(2, seed=0), seed=0
    )
    for _ in range(300):
        run_episode(BoyanChain(13), agent)
    V = np.array([agent.value(s) for s in range(1, 13)])
    assert 12 <= agent.mixture.size <= 16  # about one cluster per state
    assert np.sqrt(np.mean((V + 2.0 * np.arange(1, 13)) ** 2)) < 1.0


def test_control_on_boyans_chain():
    agent = OnlineEMAgent(1, 2, OnlineEMConfig(gamma=1.0, epsilon=0.2, min_var=0.01, reg=1e-8), seed=0)
    for _ in range(200):
        run_episode(BoyanChain(13), agent)
    assert run_episode(BoyanChain(13), agent, learn=False).total_reward == -18.0


def chain_transitions(n_states: int, episodes: int, seed: int) -> list[Transition]:
    """The transitions of ``episodes`` episodes of the uniform policy (input action 0: evaluation)."""
    chain, policy, transitions = BoyanChain(n_states), uniform_policy(2, seed=seed), []
    for episode in range(episodes):
        s, terminated = chain.reset(seed=episode), False
        while not terminated:
            step = chain.step(policy(s))
            transitions.append(Transition(s, 0, step.reward, step.state, step.terminated, step.truncated))
            s, terminated = step.state, step.terminated
    return transitions


def certainty_equivalent_values(transitions: list[Transition], n_states: int) -> np.ndarray:
    """V of the empirical chain: P(s'|s) and R(s) from the counts, then (I - P) V = R (gamma = 1)."""
    counts, rewards, visits = np.zeros((n_states, n_states)), np.zeros(n_states), np.zeros(n_states)
    for t in transitions:
        visits[t.state] += 1
        rewards[t.state] += t.reward
        if not t.terminated:
            counts[t.state, t.next_state] += 1
    live = np.arange(1, n_states)  # every non-terminal state is visited on the chain
    P = counts[np.ix_(live, live)] / visits[live, None]
    return np.linalg.solve(np.eye(len(live)) - P, rewards[live] / visits[live])


@pytest.mark.parametrize("winner", ["posterior", "kernel"])
def test_one_cluster_per_state_is_the_empirical_chain_and_lstd(winner):
    """With clusters narrower than the state spacing every state gets its own cluster, each
    transition is a segment, and Eqs. 3.2.1-3.2.4 become the empirical (certainty-equivalent)
    chain. LSTD with N width-1 RBFs (a full-rank basis on the N states) gives that same
    solution, so on this chain online EM can equal LSTD but not beat it (Fig. 3.2's claim)."""
    n = 13
    transitions = chain_transitions(n, 30, seed=3)
    config = OnlineEMConfig(gamma=1.0, initial_var=0.1, min_var=0.01, reg=1e-10, solve_every=10**9, winner=winner)
    agent = OnlineEMAgent(1, 2, config, policy=uniform_policy(2, seed=3))
    for t in transitions:
        agent.observe(t)
    agent.solve()
    assert agent.mixture.size == n - 1
    assert np.sort(agent.mixture.mu.ravel()) == pytest.approx(np.arange(1, n), abs=1e-3)
    expected = certainty_equivalent_values(transitions, n)
    assert np.abs(expected + 2.0 * np.arange(1, n)).max() > 0.1  # 30 episodes: not yet the true values
    assert [agent.value(s) for s in range(1, n)] == pytest.approx(expected, abs=1e-3)
    rbf = RBFGrid(np.arange(n)[:, None], 1.0)
    w = lstd(transitions, rbf, 1.0)
    assert [rbf(s) @ w for s in range(1, n)] == pytest.approx(expected, abs=1e-6)
