"""The tactic ensemble's training (beyond the thesis): each tactic's table with
RL-PacMan's two phases (Sec. 6.4).

The search and ensemble agents themselves (bots/pacman/mcts.py, bots/pacman/ensemble.py)
are agents of the contract, so the thesis' Tables 6.3 / 6.4 (arena/pacman/episodes.py) and the
socket play them as they are.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import partial

from arena.bots.pacman.ensemble import TacticEnsemble, TacticPacman
from arena.bots.pacman.state import tactic_named
from arena.pacman.episodes import train
from arena.sim.pacman import Maze


def train_ensemble(
    tactics: Sequence[str],
    maze: Maze,
    episodes_phase1: int,
    episodes_phase2: int,
    seed: int = 0,
    progress: Callable[[str, int, int, int, list], None] | None = None,
) -> TacticEnsemble:
    """One RL-PacMan table per tactic, each with both training phases on ``maze`` (same seeds)."""
    members = []
    for name in tactics:
        agent = TacticPacman(tactic_named(name), seed=seed, learning=True)
        train(agent, maze, episodes_phase1, episodes_phase2, seed, partial(progress, name) if progress else None)
        members.append(agent)
    return TacticEnsemble(members)


__all__ = ["train_ensemble"]
