"""Tactics on hand-built positions, and the tactic ensemble's two bandits and files (bots/pacman/ensemble.py)."""

import math

import numpy as np
import pytest

from arena.bots.modelfile import ModelFileError
from arena.bots.pacman.contract import Decision
from arena.bots.pacman.ensemble import MoveBandit, TacticEnsemble, TacticPacman
from arena.bots.pacman.forward import Sim
from arena.bots.pacman.graph import EAST, NORTH, WEST
from arena.bots.pacman.state import N_STATES, TACTICS, THESIS, features, tactic_named
from tests.bots.pacman_positions import at, seen, view


def test_survival_sees_a_far_ghost_as_a_threat():
    # a ghost 10 steps east coming west: beyond the thesis' 8 steps, a threat for survival
    v = view((2, 1), [((12, 1), WEST, 0)], pills=[(1, 3)])
    assert features(v).threat == (0, 0, 0, 0)
    assert features(v, TACTICS["survival"]).threat == (0, 0, 0, 1)


def test_greedy_ignores_a_ghost_three_steps_away():
    # the thesis sees a ghost 3 steps east as a threat (she is trapped); greedy keeps to the pill east,
    # and only a ghost within 2 steps threatens it
    v = view((6, 1), [((9, 1), WEST, 0)], pills=[(7, 1), (1, 3)], pac_dir=EAST)
    assert features(v).threat == (0, 0, 0, 1) and features(v).trapped == 1
    assert features(v, TACTICS["greedy"]).vector == (1, 0, 1, 0, EAST, 0, 0, 0, 0, 1)  # s10 reads no tactic
    near = view((6, 1), [((8, 1), WEST, 0)], pills=[(7, 1), (1, 3)], pac_dir=EAST)
    assert features(near, TACTICS["greedy"]).threat == (0, 0, 0, 1)


def test_greedy_takes_the_nearest_pill_even_when_a_ghost_is_first_there():
    # pills 2 steps west and 4 steps east; a ghost (moving away, no threat) 1 step from the west one
    v = view((6, 1), [((3, 1), WEST, 0)], pills=[(4, 1), (10, 1)])
    assert features(v).target == EAST  # the thesis prefers the pill she reaches first
    assert features(v, TACTICS["greedy"]).target == WEST


def test_hunter_chases_an_edible_ghost_at_any_distance():
    v = view((2, 1), [((12, 1), WEST, 30)], pills=[(1, 3)])  # edible, 10 steps east; the pill 4 steps away
    assert features(v).target != EAST
    assert features(v, TACTICS["hunter"]).target == EAST


def test_the_thesis_tactic_is_the_default():
    v = view((6, 1), [((9, 1), WEST, 0)], pills=[(7, 1), (1, 3)], pac_dir=EAST)
    assert features(v, THESIS) == features(v) and tactic_named("thesis") is THESIS
    with pytest.raises(ValueError, match="unknown tactic 'brave'.*survival"):
        tactic_named("brave")


def test_a_tactic_member_reads_its_own_state():
    v = view((6, 1), [((9, 1), WEST, 0)], pills=[(7, 1), (1, 3)], pac_dir=EAST)
    assert TacticPacman(TACTICS["greedy"]).state_index(v) == features(v, TACTICS["greedy"]).row
    assert TacticPacman().state_index(v) == features(v).row


def members(k=3):
    return [TacticPacman(TACTICS[n]) for n in ("thesis", "survival", "greedy", "hunter")[:k]]


def test_ucb1_tries_every_member_then_trades_mean_against_visits():
    ens = TacticEnsemble(members(2), c=math.sqrt(2), score_scale=1000, selection="life")
    assert ens.start_life() == "thesis"
    ens.end_life(500)  # reward 0.5
    assert ens.start_life() == "survival"
    ens.end_life(900)
    assert ens.start_life() == "survival"  # 0.9 + sqrt(2 ln 2) against 0.5 + sqrt(2 ln 2)
    ens.end_life(5000)  # clipped to 1
    assert list(ens.counts) == [1, 2] and list(ens.sums) == pytest.approx([0.5, 1.9])
    # thesis: 0.5 + sqrt(2 ln 3 / 1) = 1.982; survival: 0.95 + sqrt(2 ln 3 / 2) = 1.998
    assert ens.choose() == 1
    ens.counts[1], ens.sums[1] = 3, 2.7  # survival 0.9 + sqrt(2 ln 4 / 3) = 1.861; thesis 0.5 + 1.665 = 2.165
    assert ens.choose() == 0
    with pytest.raises(RuntimeError):
        ens.end_life(10)


def test_ensemble_save_and_load(tmp_path):
    ms = members(3)
    ms[1].q[5] = [1.0, 2.0, 3.0, 4.0]
    ens = TacticEnsemble(ms, c=0.5, score_scale=2000, counts=np.array([3, 1, 2]), sums=np.array([1.5, 0.2, 1.9]))
    ens.save(tmp_path / "e.npz")
    back = TacticEnsemble.load(tmp_path / "e.npz")
    assert back.tactics == ["thesis", "survival", "greedy"] and (back.c, back.score_scale) == (0.5, 2000.0)
    assert list(back.counts) == [3, 1, 2] and list(back.sums) == [1.5, 0.2, 1.9]
    assert all(np.array_equal(a.q, b.q) for a, b in zip(ms, back.members))
    assert back.members[2].tactic is TACTICS["greedy"]
    assert back.choose() == ens.choose()
    np.savez(tmp_path / "bad.npz", format=np.str_("rl-pacman"), version=np.int64(1))
    with pytest.raises(ModelFileError, match="bad.npz"):
        TacticEnsemble.load(tmp_path / "bad.npz")


def test_act_plays_the_current_members_table():
    ms = members(2)
    v = view((6, 1), [((9, 1), WEST, 0)], pills=[(7, 1), (1, 3)], pac_dir=EAST)
    ms[1].q[features(v, TACTICS["survival"]).row] = [5.0, 0.0, 0.0, 0.0]  # survival says north
    ens = TacticEnsemble(ms, counts=np.array([1, 0]), sums=np.array([0.1, 0.0]), selection="life")
    assert ens.act(seen(v)) == Decision(NORTH, "survival") and ens.tactics[ens.current] == "survival"


def always(direction, tactic="thesis"):
    """A member whose table moves ``direction`` in every state."""
    q = np.zeros((N_STATES, 4))
    q[:, direction] = 1.0
    return TacticPacman(TACTICS[tactic], q=q)


def test_the_move_bandit_plays_no_playout_where_the_members_agree():
    v = view((6, 1), [((9, 1), WEST, 0)], pills=[(7, 1), (1, 3)], pac_dir=EAST)
    ens = TacticEnsemble([always(WEST), always(WEST, "greedy")], seed=0)
    state = ens.rng.getstate()
    assert ens.act(seen(v)) == Decision(WEST, "thesis")
    assert ens.rng.getstate() == state and ens.followed.tolist() == [0, 0]  # no future drawn


def test_the_move_bandit_follows_the_member_whose_future_clears_the_maze():
    # no ghost out: the model is certain. East eats the last pill at once (value 1); west walks
    # to the corner (1, 1) in 5 ticks and stays there: 0.5 + 0.2 (1 - 6 / (1 + 30)) = 0.661
    v = view((6, 1), [(None, WEST, 0)] * 4, pills=[(7, 1)], pac_dir=EAST)
    members = [always(WEST), always(EAST, "greedy")]
    ens = TacticEnsemble(members, bandit=MoveBandit(pulls=4, horizon=30, calm_distance=0))
    assert ens.act(seen(v)) == Decision(EAST, "greedy") and ens.followed.tolist() == [0, 1]
    calm = TacticEnsemble(members)  # by default no ghost out is calm: the first member, no playout
    assert calm.act(seen(v)) == Decision(WEST, "thesis") and calm.followed.tolist() == [0, 0]


def test_the_move_bandit_leaves_the_member_that_walks_into_a_ghost():
    # a dangerous ghost on the next tile east: east touches it in every future (value 0); west
    # outruns it for the 4 ticks (she steps first, it at most one tile a tick)
    v = view((6, 1), [((7, 1), WEST, 0)], pills=[(5, 1), (10, 1)], pac_dir=EAST)
    ens = TacticEnsemble([always(EAST), always(WEST, "survival")], bandit=MoveBandit(pulls=6, horizon=4))
    assert ens.act(seen(v)) == Decision(WEST, "survival")
    start = Sim(v)
    assert ens.pull(ens.members[0], start, 1, [at(5, 1), at(10, 1)], 1) == 0.0
    assert ens.pull(ens.members[1], start, 1, [at(5, 1), at(10, 1)], 1) > 0.5


def test_the_move_bandit_is_reproducible_from_its_seed():
    v = view((8, 1), [((12, 1), WEST, 0), ((8, 3), NORTH, 0)], pills=[(5, 1), (10, 3), (1, 3)], pac_dir=EAST)
    tables = [always(d) for d in (WEST, EAST)]
    one, two = TacticEnsemble(tables, seed=7), TacticEnsemble(tables, seed=7)
    assert [one.act(seen(v)) for _ in range(5)] == [two.act(seen(v)) for _ in range(5)]
    assert one.followed.sum() == 5


def test_the_move_bandit_refuses_bad_settings():
    with pytest.raises(ValueError, match="pulls 0"):
        MoveBandit(pulls=0)
    with pytest.raises(ValueError, match="selection 'vote'"):
        TacticEnsemble(members(1), selection="vote")
