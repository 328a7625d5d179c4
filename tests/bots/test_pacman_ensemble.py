"""Tactics on hand-built positions, and the tactic ensemble's UCB1 and files (bots/pacman/ensemble.py)."""

import math

import numpy as np
import pytest

from arena.bots.modelfile import ModelFileError
from arena.bots.pacman.contract import Decision
from arena.bots.pacman.ensemble import TacticEnsemble, TacticPacman
from arena.bots.pacman.graph import EAST, NORTH, WEST
from arena.bots.pacman.state import TACTICS, THESIS, features, tactic_named
from tests.bots.pacman_positions import seen, view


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
    ens = TacticEnsemble(members(2), c=math.sqrt(2), score_scale=1000)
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
    ens = TacticEnsemble(ms, counts=np.array([1, 0]), sums=np.array([0.1, 0.0]))
    assert ens.act(seen(v)) == Decision(NORTH, "survival") and ens.tactics[ens.current] == "survival"
