"""The tactic ensemble (thesis Sec. 6.3.3): RL-PacMan tables trained with different tactics,
and UCB1 choosing one tactic per life.

Each member is RL-PacMan (:class:`TacticPacman`) whose 10 features are read with a
:class:`~bots.pacman.state.Tactic` (thesis, survival, greedy, hunter: bots/pacman/state.py),
trained with the same two phases as the plain agent. The ensemble is a bandit over the
members: at the start of each life :meth:`TacticEnsemble.start_life` picks the member with
the largest UCB1 value ``mean + c * sqrt(ln n / n_k)`` (an untried member first, in
order), and :meth:`TacticEnsemble.end_life` rewards it with the life's score divided by
``score_scale`` (clipped to 1), so the bandit's rewards lie in [0, 1]. The counts and sums
persist across games and in the ensemble's file, so it keeps learning from game to game.

As an agent of the contract (bots/pacman/contract.py) the ensemble finds the lives in what
it observes: a life begins at the first move after the last one ended, and ends with a
tick that kills her or with the end of the episode (a game over, a cleared level of a
single-life episode, a time limit); its score is the points scored from its first move on.

Files are versioned ``.npz`` (``format`` "rl-pacman-ensemble", version 1): the tactics'
names, their Q-tables (k x 2048 x 4), the bandit's counts and reward sums, ``c`` and
``score_scale``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from arena.bots import modelfile
from arena.bots.modelfile import ModelFileError
from arena.bots.pacman.agent import N_ACTIONS, RLPacman, RLPacmanConfig
from arena.bots.pacman.contract import Decision, Observation, Outcome
from arena.bots.pacman.mcts import ucb1
from arena.bots.pacman.state import N_STATES, THESIS, Tactic, View, features, tactic_named
from arena.server.pacman_protocol import DEATH

ENSEMBLE_FORMAT, ENSEMBLE_VERSION = "rl-pacman-ensemble", 1
DEFAULT_TACTICS = ("thesis", "survival", "greedy", "hunter")


class TacticPacman(RLPacman):
    """RL-PacMan whose state is read with ``tactic`` (learning and playing as RL-PacMan)."""

    def __init__(
        self,
        tactic: Tactic = THESIS,
        config: RLPacmanConfig = RLPacmanConfig(),
        seed: int | None = 0,
        q: np.ndarray | None = None,
        episodes: int = 0,
        learning: bool = False,
    ):
        super().__init__(config, seed=seed, q=q, episodes=episodes, learning=learning)
        self.tactic = tactic
        self.name = f"rl-pacman-{tactic.name}"

    def state_index(self, view: View) -> int:  # type: ignore[override]
        return features(view, self.tactic).row


class TacticEnsemble:
    """Members by tactic and a UCB1 bandit over them, one choice per life (an agent of the
    contract: ``act`` plays the current life's member greedily, ``observe`` ends lives)."""

    name = "ensemble"

    def __init__(
        self,
        members: Sequence[TacticPacman],
        c: float = 2**0.5,
        score_scale: float = 5000.0,
        counts: np.ndarray | None = None,
        sums: np.ndarray | None = None,
    ):
        if not members:
            raise ValueError("a tactic ensemble needs at least one member")
        if score_scale <= 0:
            raise ValueError(f"score_scale {score_scale}: must be positive")
        self.members = list(members)
        self.c, self.score_scale = float(c), float(score_scale)
        k = len(self.members)
        self.counts = np.zeros(k, np.int64) if counts is None else np.asarray(counts, np.int64).copy()
        self.sums = np.zeros(k) if sums is None else np.asarray(sums, float).copy()
        if self.counts.shape != (k,) or self.sums.shape != (k,):
            raise ValueError(f"counts and sums need one value per member ({k})")
        self.current: int | None = None
        self._life_start = self._score = 0  # the score at the life's first move, and the latest

    @property
    def tactics(self) -> list[str]:
        return [m.tactic.name for m in self.members]

    def choose(self) -> int:
        """The member UCB1 picks: an untried one first (in order), else the largest UCB1 value."""
        untried = np.flatnonzero(self.counts == 0)
        if len(untried):
            return int(untried[0])
        n = int(self.counts.sum())
        values = [ucb1(s / c, n, int(c), self.c) for s, c in zip(self.sums, self.counts)]
        return int(np.argmax(values))

    def start_life(self) -> str:
        """Pick the tactic for the life that begins; its name."""
        self.current = self.choose()
        return self.tactics[self.current]

    def end_life(self, score: float) -> None:
        """The life that ends scored ``score`` points: the current member's reward."""
        if self.current is None:
            raise RuntimeError("end_life() without start_life()")
        self.counts[self.current] += 1
        self.sums[self.current] += min(1.0, max(0.0, score / self.score_scale))
        self.current = None

    def level_started(self, level: int) -> None:
        """A life left open by an episode that ended unseen ends with the score last observed."""
        self._end_life()

    def act(self, observation: Observation) -> Decision:
        """The current life's member's greedy move (a life starts when none is in progress)."""
        if self.current is None:
            self.start_life()
            self._life_start = observation.score
        self._score = observation.score
        current = self.current
        assert current is not None  # start_life() chose it
        return Decision(self.members[current].greedy(observation.view), self.tactics[current])

    def observe(self, outcome: Outcome) -> None:
        """A tick that kills her, or the episode's last, ends the life with its score."""
        self._score = outcome.observation.score
        if outcome.events & DEATH or outcome.done:
            self._end_life()

    def _end_life(self) -> None:
        if self.current is not None:
            self.end_life(self._score - self._life_start)

    # -- files ---------------------------------------------------------------------

    def save(self, path: str | Path) -> None:
        modelfile.write(
            path,
            ENSEMBLE_FORMAT,
            ENSEMBLE_VERSION,
            {
                "tactics": np.array(self.tactics),
                "q": np.stack([m.q for m in self.members]),
                "counts": self.counts,
                "sums": self.sums,
                "c": np.float64(self.c),
                "score_scale": np.float64(self.score_scale),
            },
        )

    @classmethod
    def load(cls, path: str | Path, seed: int | None = 0) -> TacticEnsemble:
        """A saved ensemble; a bad file raises :class:`ModelFileError` naming the file and the problem."""
        entries = modelfile.read(path, ENSEMBLE_FORMAT, ENSEMBLE_VERSION)
        names = modelfile.entry(entries, "tactics", (-1,), path, "U")
        k = len(names)
        q = modelfile.entry(entries, "q", (k, N_STATES, N_ACTIONS), path)
        counts = modelfile.entry(entries, "counts", (k,), path, "i")
        sums = modelfile.entry(entries, "sums", (k,), path)
        try:
            tactics = [tactic_named(str(n)) for n in names]
        except ValueError as e:
            raise ModelFileError(f"{path}: entry 'tactics': {e}") from None
        members = [TacticPacman(t, seed=seed, q=q[i].copy()) for i, t in enumerate(tactics)]
        return cls(
            members,
            float(modelfile.entry(entries, "c", (), path)),
            float(modelfile.entry(entries, "score_scale", (), path)),
            counts,
            sums,
        )


def shipped_ensemble() -> Path:
    """The ensemble trained on pink that ships with the package (``arena train rl-pacman-ensemble``)."""
    return Path(__file__).parent / "models" / "rl-pacman-ensemble.npz"


__all__ = ["DEFAULT_TACTICS", "TacticEnsemble", "TacticPacman", "shipped_ensemble"]
