"""Feature maps: the definitions of Sec. 1.2.2 on small hand-checked cases."""

import math

import numpy as np
import pytest

from arena.rl.core import Transition
from arena.rl.domains import BoyanChain
from arena.rl.features import OneHot, RBFGrid, StateAction, StateAggregation, TileCoding, pendulum_features
from arena.rl.lstd import lstd


def test_state_aggregation_cells():
    agg = StateAggregation([0.0, 0.0], [1.0, 1.0], [4, 2])
    assert agg.dim == 8
    assert agg.index([0.1, 0.1]) == 0 and agg.index([0.3, 0.1]) == 1 and agg.index([0.1, 0.9]) == 4
    assert agg.index([1.0, 1.0]) == 7  # the upper boundary belongs to the last cell
    assert agg([0.6, 0.6]).sum() == 1.0


def test_tile_coding_one_tile_per_tiling_and_generalisation():
    tc = TileCoding([-1.2, -0.07], [0.5, 0.07], [8, 8], n_tilings=8)
    rng = np.random.default_rng(0)
    for s in rng.uniform([-1.2, -0.07], [0.5, 0.07], size=(200, 2)):
        phi = tc(s)
        assert phi.sum() == 8 and len(set(tc.active(s) // tc.per_tiling)) == 8
    a, b = np.array([0.0, 0.0]), np.array([0.01, 0.0])  # close states share most tiles
    assert (tc(a) @ tc(b)) >= 6
    far = np.array([-1.0, 0.06])
    assert tc(a) @ tc(far) == 0


def test_rbf_values_eq_1_2_7():
    rbf = RBFGrid(np.array([[0.0, 0.0], [1.0, 2.0]]), sigma=[1.0, 2.0], constant=True)
    phi = rbf(np.array([1.0, 0.0]))
    assert phi == pytest.approx([1.0, math.exp(-0.5), math.exp(-0.5)])


def test_state_action_blocks_and_pendulum_basis():
    sa = StateAction(OneHot(3), 2)
    assert sa(1, 1).tolist() == [0, 0, 0, 0, 1, 0]
    w = np.arange(6.0)
    assert sa.q_values(2, w).tolist() == [2.0, 5.0]
    assert sa.all_actions(2) @ w == pytest.approx(sa.q_values(2, w))
    phi = pendulum_features()
    assert phi.dim == 30
    upright = phi(np.zeros(2), 1)
    assert upright[10] == 1.0 and upright[10 + 5] == 1.0  # constant, and the centre RBF (0, 0)
    assert upright[:10].sum() == 0 and upright[20:].sum() == 0
    # sigma^2 = 1 (Lagoudakis & Parr): the centre RBF at (pi/4, 1) is exp(-(pi^2/16 + 1) / 2)
    tilted = phi(np.array([math.pi / 4, 1.0]), 0)
    assert tilted[5] == pytest.approx(math.exp(-(math.pi**2 / 16 + 1) / 2), rel=1e-12)
    assert tilted[9] == pytest.approx(1.0)  # the RBF centred at (pi/4, 1) itself (theta-major grid)


def test_rbf_takes_the_integer_states_of_boyans_chain():
    """Boyan's chain yields Python ints; a scalar, a numpy integer, a 0-d or 1-d integer array all work."""
    rbf = RBFGrid.grid([(0.0, 12.0)], [4], sigma=2.0, constant=True)  # centres 0, 4, 8, 12
    expected = [1.0] + [math.exp(-((5 - c) ** 2) / 8.0) for c in (0, 4, 8, 12)]
    for state in (5, np.int64(5), np.array(5), np.array([5]), np.array([5], dtype=np.int32), 5.0):
        assert rbf(state) == pytest.approx(expected, rel=1e-12)
    chain = BoyanChain(13)
    state = chain.reset()
    assert isinstance(state, int) and rbf(state)[-1] == 1.0  # the start state 12 is the last centre
    assert isinstance(chain.step(0).state, int)


def test_lstd_with_one_rbf_per_state_is_exact_on_boyans_chain():
    """12 Gaussians centred on the non-terminal states 1..12 span every function on them (the Gram
    matrix of a Gaussian kernel is positive definite), so the TD fixed point is V(s) = -2 s exactly."""
    chain = BoyanChain(13)
    rbf = RBFGrid(np.arange(1.0, 13.0)[:, None], sigma=1.0)
    transitions = []
    for s in range(1, 13):
        for a in range(2):
            s2, r = chain.successor(s, a)
            transitions.append(Transition(s, a, r, s2, s2 == 0))
    w = lstd(transitions, rbf, gamma=1.0)
    V = np.array([rbf(s) @ w for s in range(1, 13)])
    assert V == pytest.approx(-2.0 * np.arange(1, 13), abs=1e-6)


def test_rbf_rejects_a_state_of_the_wrong_dimension():
    one_d = RBFGrid.grid([(0.0, 12.0)], [4], sigma=2.0)
    with pytest.raises(ValueError, match=r"1 dimension\(s\).*scalar or shape \(1,\).*shape \(2,\)"):
        one_d(np.array([3, 4]))
    with pytest.raises(ValueError, match=r"shape \(1, 1\)"):
        one_d(np.array([[3]]))
    two_d = RBFGrid(np.array([[0.0, 0.0], [1.0, 2.0]]), sigma=1.0)
    with pytest.raises(ValueError, match=r"2 dimension\(s\).*shape \(2,\); got 3 of shape \(\)"):
        two_d(3)
    with pytest.raises(ValueError, match=r"shape \(1,\)"):
        two_d(np.array([3]))  # would have broadcast silently against both coordinates
    with pytest.raises(TypeError, match="number"):
        one_d("3")
