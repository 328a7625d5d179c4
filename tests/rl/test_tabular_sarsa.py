"""Tabular SARSA(lambda) with replacing traces (thesis Eqs. 6.3.2-6.3.5) against a hand computation."""

import numpy as np
import pytest

from arena.rl.core import Transition
from arena.rl.td import TabularSarsaLambda, TDConfig


def three_state_episode(trace):
    """States 0, 1 and the absorbing 2; alpha 0.5, gamma 0.9, lambda 0.5, greedy (epsilon 0)."""
    config = TDConfig(alpha=0.5, gamma=0.9, lam=0.5, epsilon=0.0, trace=trace)
    agent = TabularSarsaLambda(3, 2, config, seed=0, q=[[1.0, 0.0], [2.0, 0.0], [0.0, 0.0]])
    agent.observe(Transition(0, 0, 1.0, 1))  # a' = argmax Q(1, .) = 0
    assert agent.act(1) == 0
    agent.observe(Transition(1, 0, 0.0, 0))
    assert agent.act(0) == 0  # greedy would be 0; we take action 1 below (as after exploration)
    agent.observe(Transition(0, 1, -1.0, 2, terminated=True))
    return agent


def test_replacing_traces_by_hand():
    # step 1: delta = 1 + 0.9 * 2 - 1 = 1.8;  Q(0,0) = 1 + 0.5 * 1.8 = 1.9;  e(0,0) -> 0.45
    # step 2: delta = 0 + 0.9 * 1.9 - 2 = -0.29;  Q(1,0) = 2 - 0.145 = 1.855;
    #         Q(0,0) = 1.9 - 0.5 * 0.29 * 0.45 = 1.83475;  e(1,0) -> 0.45, e(0,0) -> 0.2025
    # step 3: s = 0 again with a = 1: e(0,1) = 1 and e(0,0) = 0 (Eq. 6.3.5); delta = -1 - 0 = -1;
    #         Q(0,1) = -0.5;  Q(1,0) = 1.855 - 0.5 * 0.45 = 1.63;  Q(0,0) stays 1.83475
    agent = three_state_episode("replacing")
    assert agent.q == pytest.approx(np.array([[1.83475, -0.5], [1.63, 0.0], [0.0, 0.0]]))
    assert not agent.e.any() and agent.episodes == 1


def test_accumulating_traces_keep_the_other_action():
    # as above, but in step 3 e(0,0) = 0.2025 stays: Q(0,0) = 1.83475 - 0.5 * 0.2025 = 1.7335
    agent = three_state_episode("accumulating")
    assert agent.q == pytest.approx(np.array([[1.7335, -0.5], [1.63, 0.0], [0.0, 0.0]]))


def test_shape_and_trace_errors():
    with pytest.raises(ValueError, match="shape"):
        TabularSarsaLambda(3, 2, q=np.zeros((2, 2)))
    with pytest.raises(ValueError, match="trace"):
        TabularSarsaLambda(3, 2, TDConfig(trace="dutch"))
