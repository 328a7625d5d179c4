"""TD(lambda), SARSA(lambda), Q-learning and Watkins' Q(lambda) against closed forms."""

import numpy as np
import pytest

from arena.rl.core import Transition, run_episode
from arena.rl.domains import BoyanChain, random_mdp, spike_features
from arena.rl.dp import policy_iteration, q_from_v
from arena.rl.features import OneHot, StateAction, Table
from arena.rl.td import QLearning, SarsaLambda, TDConfig, TDLambda, WatkinsQLambda, decay_trace, td_error

TRUE_13 = -2.0 * np.arange(13)


def rmse(agent, n):
    return float(np.sqrt(np.mean([(agent.value(s) + 2.0 * s) ** 2 for s in range(1, n)])))


def test_trace_kinds_by_hand():
    e = np.array([0.0, 1.0])
    phi = np.array([0.0, 1.0])  # revisit the second feature with gamma lambda = 0.5
    assert decay_trace(e, phi, 0.5, "accumulating").tolist() == [0.0, 1.5]
    assert decay_trace(e, phi, 0.5, "replacing").tolist() == [0.0, 1.0]
    assert decay_trace(np.array([0.8, 0.0]), phi, 0.5, "replacing").tolist() == [0.4, 1.0]
    assert td_error(-3.0, -10.0, -8.0, 0.9, False) == pytest.approx(-3.0 - 7.2 + 10.0)
    assert td_error(-3.0, -10.0, -8.0, 0.9, True) == 7.0


def test_one_td0_update_by_hand():
    td = TDLambda(OneHot(13), TDConfig(alpha=0.5, gamma=1.0))
    td.w[10] = -4.0
    td.observe(Transition(12, 1, -3.0, 10))  # delta = -3 + (-4) - 0
    assert td.w[12] == -3.5 and td.e[12] == 1.0


@pytest.mark.parametrize("trace", ["accumulating", "replacing"])
@pytest.mark.parametrize("lam", [0.0, 0.5, 1.0])
def test_tabular_td_lambda_converges_to_minus_two_s(trace, lam):
    td = TDLambda(OneHot(13), TDConfig(alpha=0.1, lam=lam, gamma=1.0, trace=trace, alpha_decay=100), seed=1)
    chain = BoyanChain(13)
    chain.reset(seed=1)
    for _ in range(2000):
        run_episode(chain, td)
    assert rmse(td, 13) < 0.3


@pytest.mark.parametrize("lam", [0.5, 1.0])
def test_linear_td_lambda_with_spike_features(lam):
    td = TDLambda(Table(spike_features(13, 4)), TDConfig(alpha=0.02, lam=lam, gamma=1.0, alpha_decay=100), seed=2)
    for _ in range(2000):
        run_episode(BoyanChain(13), td)
    assert rmse(td, 13) < 0.3


def test_td_on_the_98_state_chain():
    td = TDLambda(OneHot(98), TDConfig(alpha=0.1, lam=1.0, gamma=1.0, alpha_decay=50), seed=3)
    for _ in range(600):
        run_episode(BoyanChain(98), td)
    assert td.value(97) == pytest.approx(-194, abs=3)
    assert rmse(td, 98) < 1.5


@pytest.mark.parametrize("cls", [SarsaLambda, QLearning, WatkinsQLambda])
def test_control_finds_the_optimal_chain_policy(cls):
    agent = cls(StateAction(OneHot(13), 2), TDConfig(alpha=0.2, lam=0.5, gamma=1.0, epsilon=0.2), seed=0)
    for _ in range(300):
        run_episode(BoyanChain(13), agent)
    assert run_episode(BoyanChain(13), agent, learn=False).total_reward == -18.0  # jump two states each time


@pytest.mark.parametrize("cls", [QLearning, WatkinsQLambda])
def test_q_learning_converges_to_q_star_on_a_random_mdp(cls):
    mdp = random_mdp(4, 2, gamma=0.8, seed=4)
    mdp.max_steps = 50
    V_star, _, _ = policy_iteration(mdp)
    Q_star = q_from_v(mdp, V_star)
    agent = cls(StateAction(OneHot(4), 2), TDConfig(alpha=0.2, lam=0.3, gamma=0.8, epsilon=1.0, alpha_decay=20), seed=5)
    mdp.reset(seed=6)
    for _ in range(600):
        run_episode(mdp, agent)
    Q = np.array([agent.q_values(s) for s in range(4)])
    assert np.abs(Q - Q_star).max() < 0.15
