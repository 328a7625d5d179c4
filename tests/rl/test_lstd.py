"""LSTD, LSTD-Q, LSPI and online LSPI against closed forms and the pendulum benchmark."""

import numpy as np
import pytest

from arena.rl.core import Transition, rollout_transitions, run_episode, uniform_policy
from arena.rl.domains import BoyanChain, InvertedPendulum, random_mdp, spike_features
from arena.rl.dp import policy_evaluation, policy_iteration, q_from_v
from arena.rl.features import OneHot, StateAction, Table, pendulum_features
from arena.rl.lstd import LSPIConfig, OnlineLSPI, OnlineLSPIConfig, greedy_policy, lspi, lstd, lstdq


def every_transition(chain):
    """One sample of each (s, a) pair: their frequencies are the uniform policy's exactly."""
    out = []
    for s in range(1, chain.n_states):
        for a in range(2):
            s2, r = chain.successor(s, a)
            out.append(Transition(s, a, r, s2, s2 == 0))
    return out


def model_samples(mdp):
    """Every (s, a, s') of a finite MDP with weight P(s'|s, a): LSTD's infinite-data limit."""
    samples, weights = [], []
    n_a, n_s, _ = mdp.P.shape
    for s in range(n_s):
        for a in range(n_a):
            for s2 in np.flatnonzero(mdp.P[a, s]):
                samples.append(Transition(s, a, mdp.R[s, a], int(s2), False))
                weights.append(mdp.P[a, s, s2])
    return samples, np.array(weights)


def test_lstd_with_spike_features_is_exact_on_the_13_state_chain():
    w = lstd(every_transition(BoyanChain(13)), Table(spike_features(13, 4)), gamma=1.0)
    V = spike_features(13, 4) @ w
    assert np.sqrt(np.mean((V + 2.0 * np.arange(13)) ** 2)) < 1e-6
    assert w == pytest.approx([-24, -16, -8, 0], abs=1e-6)


def test_tabular_lstd_is_exact_on_the_98_state_chain():
    w = lstd(every_transition(BoyanChain(98)), OneHot(98), gamma=1.0)
    assert np.abs(w[1:] + 2.0 * np.arange(1, 98)).max() < 1e-6


def test_lstd_from_sampled_episodes_converges():
    chain, errors = BoyanChain(13), []
    for seed in range(3):
        data = rollout_transitions(chain, uniform_policy(2, seed=seed), 1000, seed=seed)
        V = spike_features(13, 4) @ lstd(data, Table(spike_features(13, 4)), gamma=1.0)
        errors.append(np.sqrt(np.mean((V + 2.0 * np.arange(13)) ** 2)))
    assert max(errors) < 0.2  # sampling error ~ 1 / sqrt(8000 transitions)


def test_lstdq_with_tabular_features_and_the_model_is_q_pi():
    mdp = random_mdp(5, 3, gamma=0.9, seed=1)
    policy = np.array([0, 2, 1, 1, 0])
    samples, weights = model_samples(mdp)
    w = lstdq(samples, StateAction(OneHot(5), 3), lambda s: int(policy[s]), gamma=0.9, weights=weights)
    Q_pi = q_from_v(mdp, policy_evaluation(mdp, policy))
    assert w.reshape(3, 5).T == pytest.approx(Q_pi, abs=1e-9)


def test_lspi_with_tabular_features_is_policy_iteration():
    mdp = random_mdp(6, 3, gamma=0.9, seed=2)
    samples, weights = model_samples(mdp)
    # repeat each sample in proportion to its probability (two decimals) so that plain LSPI sees the model
    counts = np.round(weights * 100).astype(int)
    data = [t for t, c in zip(samples, counts) for _ in range(c)]
    exact = mdp.P.copy()
    rounded = np.zeros_like(exact)
    for t, c in zip(samples, counts):
        rounded[t.action, t.state, t.next_state] = c
    rounded /= rounded.sum(axis=2, keepdims=True)
    mdp.P = rounded
    V_star, policy_star, _ = policy_iteration(mdp)
    result = lspi(data, StateAction(OneHot(6), 3), LSPIConfig(gamma=0.9, tol=1e-9))
    assert result.converged
    Q = result.w.reshape(3, 6).T
    assert Q.argmax(axis=1).tolist() == policy_star.tolist()
    assert Q.max(axis=1) == pytest.approx(V_star, abs=1e-8)


def test_lspi_gives_absorbing_next_states_no_value():
    """phi(s') = 0 at an absorbing s' (Eq. 1.4.5), even when the features of s' are not zero.

    Two live states 0 <-> 1: action 0 moves to the other state with reward 0.5, action 1
    falls into the absorbing state 2 with reward -1 (the pendulum's shape). With gamma 0.9,
    Q*(s, 0) = 0.5 / (1 - 0.9) = 5 and Q*(s, 1) = -1. State 2's feature row is [1, 1], as
    a constant feature would be at a fallen pendulum: bootstrapping from it would give
    Q(s, 1) = -1 + 0.9 (5 + 5) = 8 > 5, and a policy that falls at once.
    """
    features = StateAction(Table(np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])), 2)
    data = [
        Transition(0, 0, 0.5, 1),
        Transition(1, 0, 0.5, 0),
        Transition(0, 1, -1.0, 2, terminated=True),
        Transition(1, 1, -1.0, 2, terminated=True),
    ]
    result = lspi(data, features, LSPIConfig(gamma=0.9, tol=1e-10))
    assert result.converged
    assert result.w.reshape(2, 2).T == pytest.approx(np.array([[5.0, -1.0], [5.0, -1.0]]), abs=1e-9)
    assert [greedy_policy(features, result.w)(s) for s in (0, 1)] == [0, 0]


def test_lspi_balances_the_pendulum_after_random_episodes():
    features = pendulum_features()
    data = rollout_transitions(InvertedPendulum(), uniform_policy(3, seed=0), 1000, seed=0)
    result = lspi(data, features, LSPIConfig(gamma=0.95))
    policy = greedy_policy(features, result.w)
    for start in [(0.0, 0.0), (0.1, -0.1)]:
        assert run_episode(InvertedPendulum(), policy, seed=1, start=start).steps == 3000


@pytest.mark.slow
def test_lspi_pendulum_success_rate_over_seeds():
    features, balanced = pendulum_features(), 0
    for seed in range(10):
        data = rollout_transitions(InvertedPendulum(), uniform_policy(3, seed=seed), 1000, seed=seed)
        policy = greedy_policy(features, lspi(data, features, LSPIConfig(gamma=0.95, max_iterations=30)).w)
        balanced += run_episode(InvertedPendulum(), policy, seed=100 + seed).steps == 3000
    assert balanced >= 8


def test_online_lspi_ridge_bias_vanishes_with_more_samples():
    """Online LSPI's ridge is a constant beta I (Busoniu et al.), so w -> Q* as samples grow.

    The two-state MDP of ``test_lspi_gives_absorbing_next_states_no_value`` (Q*(s, 0) = 5,
    Q*(s, 1) = -1, gamma 0.9), each (s, a) observed 1000 times: A grows like the sample
    count while the ridge 1e-3 I does not, so w is within 1e-3 of Q*. A ridge of 1e-3
    per sample would stay a fixed fraction of A and bias Q(s, 0) by about 0.2.
    """
    features = StateAction(Table(np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])), 2)
    agent = OnlineLSPI(features, OnlineLSPIConfig(gamma=0.9, improve_every=4, reg=1e-3), seed=0)
    cycle = [
        Transition(0, 0, 0.5, 1),
        Transition(1, 0, 0.5, 0),
        Transition(0, 1, -1.0, 2, terminated=True),
        Transition(1, 1, -1.0, 2, terminated=True),
    ]
    for _ in range(1000):
        for t in cycle:
            agent.observe(t)
    assert agent.w.reshape(2, 2).T == pytest.approx(np.array([[5.0, -1.0], [5.0, -1.0]]), abs=1e-3)


def test_online_lspi_learns_the_chain():
    returns = []
    for seed in range(5):
        agent = OnlineLSPI(
            StateAction(OneHot(13), 2), OnlineLSPIConfig(gamma=1.0, epsilon_decay=0.99, improve_every=5), seed=seed
        )
        for _ in range(300):
            run_episode(BoyanChain(13), agent)
        returns.append(run_episode(BoyanChain(13), agent, learn=False).total_reward)
    assert agent.epsilon == pytest.approx(0.99**300)  # epsilon_t = epsilon_d^t over episodes
    # optimal: -18 (jump two states); the uniform policy gets -24 on average
    assert returns.count(-18.0) >= 4 and min(returns) > -24
