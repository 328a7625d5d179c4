"""Feature maps: the definitions of Sec. 1.2.2 on small hand-checked cases."""

import math

import numpy as np
import pytest

from rl.features import OneHot, RBFGrid, StateAction, StateAggregation, TileCoding, pendulum_features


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
