"""RL-PacMan's training with N games at once (arena/pacman/batch_training.py, ``--envs N``)."""

from dataclasses import astuple

import numpy as np
import pytest

from arena.bots.pacman.agent import RLPacman, RLPacmanConfig
from arena.cli import main
from arena.pacman.batch_training import train_batched
from arena.pacman.episodes import train
from arena.sim.pacman import bundled_mazes

PINK = bundled_mazes("arcade")[0]


def test_without_learning_the_batched_phases_play_the_sequential_episodes():
    """alpha = 0 keeps Q0, so both trainings follow the same greedy policy: the same seeds must
    give the same episodes (steps, score, completion, win, level), only in the order they end."""
    still = RLPacmanConfig(alpha=0.0)
    sequential = train(RLPacman(still, learning=True), PINK, 5, 12, seed=3)
    batched = train_batched(RLPacman(still, learning=True), PINK, 5, 12, envs=4, seed=3)
    for ours, theirs in zip(batched, sequential):
        assert sorted(ours, key=astuple) == sorted(theirs, key=astuple)
    assert all(e.won and e.steps == 257 for e in batched[0])  # phase 1 clears pink in 257 steps (docs/pacman.md)
    assert len({e.steps for e in batched[1]}) > 5  # phase 2's games differ: the ghosts have their seeds


def test_batched_training_learns_one_table_the_same_way_for_a_seed():
    told = []
    runs = []
    for _ in range(2):
        agent = RLPacman(seed=0, learning=True)
        before = agent.q.copy()
        phases = train_batched(agent, PINK, 6, 6, envs=4, seed=0, progress=lambda *a: told.append(a[:3]))
        runs.append(agent.q)
        assert agent.episodes == 12 and [len(p) for p in phases] == [6, 6] and (agent.q != before).any()
    assert np.array_equal(runs[0], runs[1])
    assert told[:6] == [(1, k, 6) for k in range(1, 7)] and told[6:12] == [(2, k, 6) for k in range(1, 7)]


def test_too_many_learners_for_the_step_size_are_refused():
    with pytest.raises(ValueError, match="at most 100"):
        train_batched(RLPacman(seed=0, learning=True), PINK, 1, 1, envs=101)
    with pytest.raises(ValueError, match="not learning"):
        train_batched(RLPacman(seed=0), PINK, 1, 1, envs=2)


def test_train_command_with_envs(tmp_path, capsys):
    out = tmp_path / "q.npz"
    args = ["train", "rl-pacman", "--episodes-phase1", "3", "--episodes-phase2", "4", "--envs", "3", "-o", str(out)]
    assert main(args) == 0
    assert RLPacman.load(out).episodes == 7
    assert "3 games at once" in capsys.readouterr().out
    assert main([*args[:-4], "--envs", "0", "-o", str(out)]) == 1
    assert "at least 1" in capsys.readouterr().err
