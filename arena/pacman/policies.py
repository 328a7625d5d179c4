"""The search and ensemble agents on the engine (issue 12, beyond the thesis): policies for
the thesis' Tables 6.3 / 6.4 and the ensemble's training.

- :func:`mcts_policy`: :class:`bots.pacman.mcts.MCTSPacman` as a :data:`~arena.pacman.episodes.Policy`.
- :func:`ensemble_policy`: :class:`bots.pacman.ensemble.TacticEnsemble`; the policy sees the
  engine's lives and score, so it ends a life (the bandit's reward: the life's score) when
  she has lost one or when a new game begins, and starts the next.
- :func:`train_ensemble`: each tactic's table with RL-PacMan's two phases (Sec. 6.4).
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from arena.pacman.episodes import GameView, Policy, train
from arena.bots.pacman.ensemble import TacticEnsemble, TacticPacman
from arena.bots.pacman.mcts import MCTSConfig, MCTSPacman
from arena.bots.pacman.state import tactic_named
from arena.sim.pacman import Maze
from arena.sim.pacman.engine import Game


def mcts_policy(config: MCTSConfig, seed: int = 0, table: np.ndarray | None = None) -> Policy:
    """The MCTS agent's policy (``table``: RL-PacMan's Q-table, for ``config.act == "table"``)."""
    agent, view = MCTSPacman(config, seed, table), GameView()
    return lambda game: agent.greedy(view(game))


class EnsemblePolicy:
    """The ensemble as a :data:`Policy` that tells the bandit where lives begin and end."""

    def __init__(self, ensemble: TacticEnsemble):
        self.ensemble = ensemble
        self.view = GameView()
        self.game: Game | None = None
        self.lives = 0
        self.life_start = 0
        self.choices: list[str] = []

    def finish(self) -> None:
        """End the life in progress (the last one of a game that is over) with its score."""
        if self.game is not None and self.ensemble.current is not None:
            self.ensemble.end_life(self.game.score - self.life_start)
        self.game = None

    def _begin(self, game: Game) -> None:
        self.lives, self.life_start = game.lives, game.score
        self.choices.append(self.ensemble.start_life())

    def __call__(self, game: Game) -> int:
        if game is not self.game:
            self.finish()
            self.game = game
            self._begin(game)
        elif game.lives < self.lives:  # caught: the life's score, then the next life
            self.ensemble.end_life(game.score - self.life_start)
            self._begin(game)
        else:
            self.lives = game.lives  # an extra life
        return self.ensemble.greedy(self.view(game))


def train_ensemble(tactics: Sequence[str], maze: Maze, episodes_phase1: int, episodes_phase2: int, seed: int = 0,
                   progress: Callable[[str, int, int, int, list], None] | None = None) -> TacticEnsemble:
    """One RL-PacMan table per tactic, each with both training phases on ``maze`` (same seeds)."""
    members = []
    for name in tactics:
        agent = TacticPacman(tactic_named(name), seed=seed)
        train(agent, maze, episodes_phase1, episodes_phase2, seed,
              (lambda phase, k, n, eps, name=name: progress(name, phase, k, n, eps)) if progress else None)
        members.append(agent)
    return TacticEnsemble(members)


__all__ = ["EnsemblePolicy", "mcts_policy", "train_ensemble"]
